//! What `candela render` does, as a library call: load a scene, apply the overrides, choose the
//! camera, run N frames writing the chosen films, and summarise. The CLI adds only progress
//! bars and Ctrl-C; tests and other programs get the same renders without the binary.
//!
//! ```text
//! let job = RenderJob { out: Some("out/frame_{:04}.exr".into()), frames: 8, ..RenderJob::new("scenes/cornell_box.ron") };
//! let outcome = job.start()?.run(|_report| {})?;
//! eprintln!("{}", outcome.summary());
//! ```

use std::path::{Path, PathBuf};

use bevy_ecs::entity::Entity;
use candela_engine::Engine;
use candela_engine::backend::BackendChoice;
use candela_engine::components::{AntiAliasing, Camera, Integrator};
use candela_engine::frame::{FrameReport, PassId, RenderMode, Seed, TraceOptions};
use candela_engine::image::TraceFilm;
use candela_engine::sampling::SamplerKind;
use glam::Vec3;

use crate::error::{Error, Result};
use crate::output::{FilmSource, OutputErrors, OutputTarget, OutputTargets, has_frame_placeholder};
use crate::trace::TraceControl;

/// Which frames a render draws and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RenderKind {
    /// The rasterized frame.
    #[default]
    Raster,
    /// The path-traced frame.
    Trace,
    /// Both: the traced image goes beside the raster one, with `.traced` before the extension.
    Both,
}

/// A render as `candela render` takes it. `None` overrides leave the scene's value.
#[derive(Clone, Debug)]
pub struct RenderJob {
    pub scene: PathBuf,
    /// Output file, .png or .exr; with `frames > 1` a pattern such as `out/frame_{:04}.png`.
    /// Default: the scene's name with .png, in the current directory.
    pub out: Option<String>,
    pub kind: RenderKind,
    pub frames: u64,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub msaa: Option<u32>,
    pub aa: Option<AntiAliasing>,
    /// Worker threads (0: one per core).
    pub threads: usize,
    /// Where the passes run (`None`: the scene's `backend:` setting).
    pub backend: Option<BackendChoice>,
    pub seed: u64,
    /// Where to write the per-frame reports as JSON.
    pub report: Option<PathBuf>,
    /// The camera by entity name (default: the first).
    pub camera: Option<String>,
    pub spp: u32,
    pub max_depth: i32,
    pub integrator: Integrator,
    pub sampler: SamplerKind,
    /// Also write the variance of the traced mean beside it (`.variance.exr`).
    pub variance: bool,
    /// Bytes the render may use; a larger estimate (`memory::MemoryEstimate`) is refused before
    /// anything is allocated. Default: what the machine has available.
    pub memory_limit: Option<u64>,
}

impl RenderJob {
    /// One raster frame of `scene` with its own settings (the CLI's defaults).
    pub fn new(scene: impl Into<PathBuf>) -> RenderJob {
        RenderJob {
            scene: scene.into(),
            out: None,
            kind: RenderKind::Raster,
            frames: 1,
            width: None,
            height: None,
            msaa: None,
            aa: None,
            threads: 0,
            backend: None,
            seed: 0,
            report: None,
            camera: None,
            spp: 64,
            max_depth: -1,
            integrator: Integrator::Path,
            sampler: SamplerKind::Independent,
            variance: false,
            memory_limit: None,
        }
    }

    /// The output pattern: `out`, or the scene's name (with a frame placeholder for several).
    pub fn out_pattern(&self) -> String {
        self.out.clone().unwrap_or_else(|| {
            let stem = self.scene.file_stem().map_or_else(|| "frame".into(), |s| s.to_string_lossy().into_owned());
            if self.frames > 1 { format!("{stem}_{{:04}}.png") } else { format!("{stem}.png") }
        })
    }

    fn trace_options(&self) -> Option<TraceOptions> {
        (self.kind != RenderKind::Raster).then(|| TraceOptions {
            spp: self.spp,
            max_depth: self.max_depth,
            integrator: self.integrator,
            sampler: self.sampler,
            seed: self.seed,
            ..TraceOptions::default()
        })
    }

    /// Checks the job, loads the scene and wires the engine, ready to run.
    pub fn start(self) -> Result<Render> {
        let out = self.out_pattern();
        if self.frames > 1 && !has_frame_placeholder(&out) {
            return Err(Error::Invalid(format!(
                "--out '{out}' would be overwritten by each of the {} frames; use a pattern such as frame_{{:04}}.png",
                self.frames
            )));
        }
        if self.max_depth == 0 || self.max_depth < -1 {
            return Err(Error::Invalid(format!("--max-depth must be −1 (unbounded) or ≥ 1, got {}", self.max_depth)));
        }
        let mut engine = crate::engine_for_scene_file(&self.scene)?;
        crate::use_backend(&mut engine, self.backend, self.threads)?;
        engine.world_mut().insert_resource(Seed(self.seed));
        let camera = self.choose_camera(&mut engine)?;
        self.override_camera(&mut engine, camera);
        let trace = self.trace_options();
        engine.world_mut().insert_resource(RenderMode { raster: self.kind != RenderKind::Trace, trace });
        if let Some(available) = self.memory_limit.or_else(crate::memory::available_memory) {
            crate::memory::MemoryEstimate::of(engine.world_mut()).check(available)?;
        }
        let targets = self.targets(camera, &out);
        for target in &targets {
            check_writable(&target.pattern)?;
        }
        engine.world_mut().insert_resource(OutputTargets(targets));
        Ok(Render { engine, camera, job: self, out })
    }

    fn choose_camera(&self, engine: &mut Engine) -> Result<Entity> {
        match &self.camera {
            Some(name) => engine
                .entity_by_name(name)
                .filter(|&e| engine.world().get::<Camera>(e).is_some())
                .ok_or_else(|| Error::NoSuchCamera { scene: self.scene.clone(), name: name.clone() }),
            None => engine.cameras().first().copied().ok_or_else(|| Error::NoCamera(self.scene.clone())),
        }
    }

    fn override_camera(&self, engine: &mut Engine, camera: Entity) {
        let mut cam = engine.world_mut().get_mut::<Camera>(camera).expect("a chosen camera exists");
        if let Some(w) = self.width {
            cam.width = w;
        }
        if let Some(h) = self.height {
            cam.height = h;
        }
        if let Some(aa) = self.aa {
            cam.aa = aa;
        }
        if let Some(m) = self.msaa {
            cam.msaa = m;
        }
    }

    /// Which film goes to which file pattern.
    fn targets(&self, camera: Entity, out: &str) -> Vec<OutputTarget> {
        let target = |pattern: String, source| OutputTarget { camera, pattern, source };
        let mut targets = match self.kind {
            RenderKind::Raster => vec![target(out.into(), FilmSource::Raster)],
            RenderKind::Trace => vec![target(out.into(), FilmSource::Traced)],
            RenderKind::Both => {
                vec![target(out.into(), FilmSource::Raster), target(sibling(out, "traced", None), FilmSource::Traced)]
            }
        };
        if self.variance && self.kind != RenderKind::Raster {
            targets.push(target(sibling(out, "variance", Some("exr")), FilmSource::TracedVariance));
        }
        targets
    }
}

/// Refuses, before anything is rendered, an output pattern that cannot become a file: one whose
/// folder lies under a regular file. (Missing folders are created when the image is written.)
/// Failures that only writing can find (a full disk) are handled by the output pass, which keeps
/// the film in a rescue file.
fn check_writable(pattern: &str) -> Result<()> {
    let path = crate::output::frame_path(pattern, 0).map_err(Error::Invalid)?;
    let mut dir = path.parent();
    while let Some(d) = dir.filter(|d| !d.as_os_str().is_empty()) {
        if d.exists() {
            if !d.is_dir() {
                return Err(Error::Invalid(format!(
                    "{}: cannot write there: {} is not a folder",
                    path.display(),
                    d.display()
                )));
            }
            break;
        }
        dir = d.parent();
    }
    Ok(())
}

/// `out` with `.tag` before its extension (or with extension `ext`).
fn sibling(out: &str, tag: &str, ext: Option<&str>) -> String {
    let path = Path::new(out);
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let ext = ext.map(str::to_owned).or_else(|| path.extension().map(|e| e.to_string_lossy().into_owned()));
    path.with_file_name(format!("{stem}.{tag}.{}", ext.unwrap_or_default())).to_string_lossy().into_owned()
}

/// A started render: the wired engine and its camera.
#[derive(Debug)]
pub struct Render {
    engine: Engine,
    camera: Entity,
    job: RenderJob,
    out: String,
}

impl Render {
    /// The tracer's stop flag and sample counter (Ctrl-C and progress).
    pub fn control(&self) -> TraceControl {
        self.engine.world().resource::<TraceControl>().clone()
    }

    /// Camera samples the whole render traces, if it traces.
    pub fn traced_samples(&self) -> Option<u64> {
        let options = self.job.trace_options()?;
        let cam = self.engine.world().get::<Camera>(self.camera).expect("camera exists");
        Some(cam.width as u64 * cam.height as u64 * options.spp as u64 * self.job.frames)
    }

    pub fn job(&self) -> &RenderJob {
        &self.job
    }

    /// Runs every frame, telling `after_frame` of each; stops at the first frame whose output
    /// failed. The report file is written even then (what was computed is kept).
    pub fn run(mut self, mut after_frame: impl FnMut(&FrameReport)) -> Result<RenderOutcome> {
        let mut reports: Vec<FrameReport> = Vec::new();
        let mut failure = None;
        let stop = self.control().stop;
        for _ in 0..self.job.frames {
            // A stop request (Ctrl-C, SIGTERM) ends the render between frames; the frame in
            // flight is finished and written first.
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                break;
            }
            let report = self.engine.run_frame();
            after_frame(&report);
            let passes = Error::from_report(&report);
            reports.push(report);
            if let Err(e) = passes {
                failure = Some(e);
                break;
            }
            let errors = std::mem::take(&mut self.engine.world_mut().resource_mut::<OutputErrors>().0);
            if !errors.is_empty() {
                failure = Some(Error::Output(errors));
                break;
            }
        }
        if let Some(path) = &self.job.report {
            write_reports(path, &reports)?;
        }
        if let Some(error) = failure {
            return Err(error);
        }
        let interrupted = self.control().stop.load(std::sync::atomic::Ordering::Relaxed);
        let world = self.engine.world();
        let cam = world.get::<Camera>(self.camera).expect("camera exists");
        let traced = world.get::<TraceFilm>(self.camera).map(|f| TracedSummary { spp: f.spp, mean: f.mean().mean() });
        Ok(RenderOutcome {
            out: self.out,
            width: cam.width,
            height: cam.height,
            msaa: cam.msaa,
            interrupted,
            traced,
            reports,
        })
    }
}

fn write_reports(path: &Path, reports: &[FrameReport]) -> Result<()> {
    #[derive(serde::Serialize)]
    struct Reports<'a> {
        frames: &'a [FrameReport],
    }
    let json = serde_json::to_string_pretty(&Reports { frames: reports }).expect("reports serialise");
    std::fs::write(path, json).map_err(Error::io(path))
}

/// What a finished render did.
#[derive(Clone, Debug)]
pub struct RenderOutcome {
    /// The output pattern.
    pub out: String,
    pub width: u32,
    pub height: u32,
    pub msaa: u32,
    pub reports: Vec<FrameReport>,
    /// The traced film, if the camera has one.
    pub traced: Option<TracedSummary>,
    /// Stopped early (Ctrl-C): the traced image holds the samples finished so far.
    pub interrupted: bool,
}

#[derive(Clone, Copy, Debug)]
pub struct TracedSummary {
    pub spp: u64,
    pub mean: Vec3,
}

impl RenderOutcome {
    /// A pass's mean milliseconds over the frames it ran in.
    pub fn mean_ms(&self, pass: PassId) -> Option<f64> {
        let ms: Vec<f64> = self.reports.iter().filter_map(|r| r.pass(pass).and_then(|p| p.ms)).collect();
        (!ms.is_empty()).then(|| ms.iter().sum::<f64>() / ms.len() as f64)
    }

    /// The line `candela render` prints.
    /// The last frame's numerical warnings, one line each ("warning: 3 triangles with …").
    pub fn warnings(&self) -> Vec<String> {
        let last = self.reports.last().map_or(&[][..], |r| &r.warnings[..]);
        last.iter().map(|w| format!("warning: {} {} ({} pass)", w.count, w.what, w.pass.name())).collect()
    }

    pub fn summary(&self) -> String {
        let mut line = format!("wrote {}: {}×{}, {} frame(s)", self.out, self.width, self.height, self.reports.len());
        if let Some(ms) = self.mean_ms(PassId::Raster) {
            line += &format!(", msaa {}, raster {ms:.1} ms/frame", self.msaa);
        }
        if let Some(ms) = self.mean_ms(PassId::Trace) {
            let TracedSummary { spp, mean } = self.traced.unwrap_or(TracedSummary { spp: 0, mean: Vec3::ZERO });
            line += &format!(
                ", traced {spp} spp, trace {ms:.0} ms/frame, traced image mean ({:.6}, {:.6}, {:.6})",
                mean.x, mean.y, mean.z
            );
        }
        line
    }
}
