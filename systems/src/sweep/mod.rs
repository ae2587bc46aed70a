//! `candela sweep`: what accuracy costs in time. Every combination of the given knobs is
//! rendered and timed (median of warm runs), and its error measured against a reference — a
//! given EXR, or a traced render at high spp made once and cached in the output folder.
//!
//! Outputs: `sweep.csv` (knobs, ms, RMSE, relMSE, FLIP), `sweep.png` and `sweep.svg` (mean FLIP
//! against time, log-log, a series per setting of all but the first knob, the Pareto front
//! drawn over them) and `sweep.md` (the table and the cheapest setting for each error budget).

pub mod knob;
mod plot;
mod summary;

use std::path::{Path, PathBuf};

use bevy_ecs::world::World;
use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::{AntiAliasing, Camera, EnvironmentLight, Integrator, Tonemap};
use candela_engine::image::{Film, Metrics, compare_displayed, read_image, write_exr};
use candela_engine::material::Material;
use candela_engine::texture::TextureFilter;

use crate::error::{Error, Result};

pub use self::knob::{KNOBS, Knob, KnobValue, Renderer, parse_knob};
pub use self::summary::pareto_front;
use crate::shadow::ShadowLights;
use crate::trace::trace_frame;
use candela_engine::frame::RenderMode;
use candela_engine::frame::TraceOptions;
use candela_engine::frame::{BvhBuild, PassId};
use candela_engine::shadow::ShadowMaps;

#[derive(Clone, Debug)]
pub struct SweepConfig {
    pub scene: PathBuf,
    pub knobs: Vec<Knob>,
    /// A reference image (linear EXR); otherwise one is traced and cached in `out`.
    pub reference: Option<PathBuf>,
    pub reference_spp: u32,
    /// Default: path for trace sweeps, direct for raster sweeps (the raster pass's counterpart).
    pub reference_integrator: Option<Integrator>,
    /// Timed runs per setting (after one warm-up run); the median is reported.
    pub runs: usize,
    pub width: Option<u32>,
    pub height: Option<u32>,
    pub threads: usize,
    /// Where the passes run (`None`: the scene's `backend:` setting).
    pub backend: Option<candela_engine::backend::BackendChoice>,
    pub out: PathBuf,
}

/// One rendered combination.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepPoint {
    /// (knob, value) in knob order.
    pub setting: Vec<(String, String)>,
    pub ms: f64,
    pub metrics: Metrics,
}

#[derive(Clone, Debug)]
pub struct SweepResult {
    pub renderer: Renderer,
    pub points: Vec<SweepPoint>,
    pub reference_note: String,
}

/// Every combination of the knobs' values, first knob varying slowest.
fn combinations(knobs: &[Knob]) -> Vec<Vec<(String, KnobValue)>> {
    knobs.iter().fold(vec![Vec::new()], |acc, knob| {
        acc.iter()
            .flat_map(|prefix| {
                knob.values.iter().map(move |v| {
                    let mut c = prefix.clone();
                    c.push(v.clone());
                    c
                })
            })
            .collect()
    })
}

/// Which renderer the knobs sweep; mixing trace and raster knobs is refused.
fn renderer_of(knobs: &[Knob]) -> Result<Renderer> {
    let of = |r: Renderer| knobs.iter().filter(|k| k.renderer() == r).map(|k| k.name).collect::<Vec<_>>();
    match (of(Renderer::Trace).as_slice(), of(Renderer::Raster).as_slice()) {
        ([], _) => Ok(Renderer::Raster),
        (_, []) => Ok(Renderer::Trace),
        (t, r) => Err(Error::Invalid(format!(
            "knobs {} sweep the tracer and {} the rasterizer; sweep one renderer at a time",
            t.join(", "),
            r.join(", ")
        ))),
    }
}

fn load(config: &SweepConfig) -> Result<crate::SceneCamera> {
    let crate::SceneCamera { mut engine, camera } =
        crate::engine_and_first_camera(&config.scene, config.threads, config.backend)?;
    let mut c = engine.world_mut().get_mut::<Camera>(camera).expect("camera");
    if let Some(w) = config.width {
        c.width = w;
    }
    if let Some(h) = config.height {
        c.height = h;
    }
    Ok(crate::SceneCamera { engine, camera })
}

/// Every texture of the scene read through `filter`; how many materials have textures.
fn set_texture_filter(world: &mut World, filter: TextureFilter) -> usize {
    candela_engine::material::set_texture_filter(&mut world.resource_mut::<Assets<Material>>(), filter)
}

/// What the sweep measures against, and a note on where it came from.
struct Reference {
    film: Film,
    note: String,
}

/// The reference: the given file, or a cached traced render (re-traced when the scene, size or
/// options differ from the cache's record).
fn reference(config: &SweepConfig, renderer: Renderer) -> Result<Reference> {
    if let Some(path) = &config.reference {
        return Ok(Reference { film: read_image(path)?, note: format!("`{}`", path.display()) });
    }
    let integrator = config.reference_integrator.unwrap_or(match renderer {
        Renderer::Raster => Integrator::Direct,
        _ => Integrator::Path,
    });
    let crate::SceneCamera { mut engine, camera } = load(config)?;
    // The pixel integral of the textures, not a filtered image of them (which the renders
    // would be measured against blurred twice): every lookup a point lookup on level 0.
    let textured = set_texture_filter(engine.world_mut(), TextureFilter::Nearest) > 0;
    let (w, h) = {
        let c = engine.world().get::<Camera>(camera).expect("camera");
        (c.width, c.height)
    };
    let key = format!(
        "{} {w}x{h} {integrator:?} {} spp{} (modified {:?})",
        config.scene.display(),
        config.reference_spp,
        if textured { ", textures by point lookups" } else { "" },
        std::fs::metadata(&config.scene).and_then(|m| m.modified()).ok()
    );
    let (exr, record) = (config.out.join("reference.exr"), config.out.join("reference.txt"));
    let points = if textured { ", textures by point lookups" } else { "" };
    let note = format!("traced `{integrator:?}` at {} spp{points}, cached in `reference.exr`", config.reference_spp)
        .to_lowercase();
    if std::fs::read_to_string(&record).ok().as_deref() == Some(key.as_str())
        && let Ok(film) = read_image(&exr)
    {
        return Ok(Reference { film, note });
    }
    let options = TraceOptions { spp: config.reference_spp, integrator, seed: 0x5eed, ..TraceOptions::default() };
    let film = trace_frame(&mut engine, camera, options)?.film;
    write_exr(&film, &exr)?;
    std::fs::write(&record, &key).map_err(Error::io(&record))?;
    Ok(Reference { film, note })
}

/// One combination rendered: its film, median ms, and how the camera displays it.
struct Rendered {
    film: Film,
    ms: f64,
    exposure: f32,
    tonemap: Tonemap,
}

/// The `ibl_res` and `ibl_samples` knobs, set on every environment map: an error naming the
/// scene if it has none. (The map is prepared in the warm-up frame, so the time measured is a
/// frame's; the preparation's own cost is `candela bench`'s.)
fn set_image_based(engine: &mut Engine, config: &SweepConfig, setting: &[(String, KnobValue)]) -> Result<()> {
    let (mut resolution, mut samples) = (None, None);
    for (_, v) in setting {
        match *v {
            KnobValue::IblRes(r) => resolution = Some(r),
            KnobValue::IblSamples(n) => samples = Some(n),
            _ => {}
        }
    }
    if resolution.is_none() && samples.is_none() {
        return Ok(());
    }
    let world = engine.world_mut();
    let mut query = world.query::<&mut EnvironmentLight>();
    let mut maps = 0;
    for mut light in query.iter_mut(world) {
        if light.map.is_some() {
            let s = &mut light.image_based;
            s.resolution = resolution.unwrap_or(s.resolution);
            s.samples = samples.unwrap_or(s.samples);
            maps += 1;
        }
    }
    if maps == 0 {
        return Err(Error::Invalid(format!("{}: image-based knobs, but no environment map", config.scene.display())));
    }
    Ok(())
}

fn render_setting(config: &SweepConfig, renderer: Renderer, setting: &[(String, KnobValue)]) -> Result<Rendered> {
    let crate::SceneCamera { mut engine, camera } = load(config)?;
    for (_, v) in setting {
        if let KnobValue::Backend(choice) = *v {
            crate::use_backend(&mut engine, Some(choice), config.threads)?;
        }
    }
    let (exposure, tonemap) = {
        let c = engine.world().get::<Camera>(camera).expect("camera");
        (c.exposure, c.tonemap)
    };
    for (_, v) in setting {
        if let KnobValue::TextureFilter(filter) = *v
            && set_texture_filter(engine.world_mut(), filter) == 0
        {
            return Err(Error::Invalid(format!(
                "{}: a texture_filter knob, but no material has a texture",
                config.scene.display()
            )));
        }
    }
    let runs = config.runs.max(1);
    if renderer == Renderer::Trace {
        let mut options = TraceOptions::default();
        let mut bvh = BvhBuild::Sah;
        for (_, v) in setting {
            match *v {
                KnobValue::Spp(n) => options.spp = n,
                KnobValue::Integrator(i) => options.integrator = i,
                KnobValue::Sampler(s) => options.sampler = s,
                KnobValue::MaxDepth(d) => options.max_depth = d,
                KnobValue::Bvh(b) => bvh = b,
                _ => {}
            }
        }
        bevy_ecs::change_detection::DetectChangesMut::set_if_neq(
            &mut engine.world_mut().resource_mut::<BvhBuild>(),
            bvh,
        );
        // Warm-up: builds the BVHs. Each timed run has its own seed, so its film starts afresh
        // and the last one holds exactly `spp` samples.
        trace_frame(&mut engine, camera, TraceOptions { spp: 1, ..options })?;
        let mut times = Vec::new();
        let mut film = None;
        for run in 0..runs {
            let traced =
                trace_frame(&mut engine, camera, TraceOptions { seed: options.seed + 1 + run as u64, ..options })?;
            times.push(traced.trace_ms);
            film = Some(traced.film);
        }
        let film = film.expect("runs ≥ 1");
        return Ok(Rendered { film, ms: crate::bench::median(&mut times), exposure, tonemap });
    }
    let (mut resolution, mut filter, mut taa_frames) = (None, None, 16);
    {
        let mut c = engine.world_mut().get_mut::<Camera>(camera).expect("camera");
        for (_, v) in setting {
            match *v {
                KnobValue::Msaa(m) => c.msaa = m,
                KnobValue::Aa(a) => c.aa = a,
                KnobValue::TaaFrames(n) => taa_frames = n,
                KnobValue::ShadowRes(r) => resolution = Some(r),
                KnobValue::ShadowFilter(f) => filter = Some(f),
                _ => {}
            }
        }
    }
    if resolution.is_some() || filter.is_some() {
        let lights = ShadowLights::find(engine.world_mut());
        if lights.0.is_empty() {
            return Err(Error::Invalid(format!(
                "{}: shadow knobs, but no light has shadows: true",
                config.scene.display()
            )));
        }
        lights.apply(engine.world_mut(), Some((resolution, filter)));
    }
    set_image_based(&mut engine, config, setting)?;
    let taa = matches!(engine.world().get::<Camera>(camera).expect("camera").aa, AntiAliasing::Taa { .. });
    engine.world_mut().insert_resource(RenderMode::default());
    // Time every frame's shadow maps, as in a scene whose lights or casters move.
    engine.world_mut().resource_mut::<ShadowMaps>().reuse = false;
    let frames = if taa { taa_frames as usize } else { 1 + runs };
    let mut times = Vec::new();
    for frame in 0..frames {
        let report = engine.run_frame();
        Error::from_report(&report)?;
        // TAA: every frame counts (each one is the same work); otherwise frame 0 warms up.
        if taa || frame > 0 {
            times.push(report.ms_of(&PassId::RASTER_FRAME));
        }
    }
    let film = engine.frame(camera).ok_or(Error::PassDidNotRun(PassId::Raster))?.clone();
    Ok(Rendered { film, ms: crate::bench::median(&mut times), exposure, tonemap })
}

/// Runs the sweep and writes its files. `progress` is told after each combination.
pub fn run_sweep(config: &SweepConfig, mut progress: impl FnMut(usize, usize)) -> Result<SweepResult> {
    if config.knobs.is_empty() {
        return Err(Error::Invalid("give at least one --knob NAME=V1,V2,…".into()));
    }
    let renderer = renderer_of(&config.knobs)?;
    std::fs::create_dir_all(&config.out).map_err(Error::io(&config.out))?;
    let Reference { film: reference, note: reference_note } = reference(config, renderer)?;
    let combos = combinations(&config.knobs);
    let mut points = Vec::with_capacity(combos.len());
    for (i, setting) in combos.iter().enumerate() {
        let Rendered { film, ms, exposure, tonemap } = render_setting(config, renderer, setting)?;
        if (film.width(), film.height()) != (reference.width(), reference.height()) {
            return Err(Error::Invalid(format!(
                "the reference is {}×{} but the render is {}×{}",
                reference.width(),
                reference.height(),
                film.width(),
                film.height()
            )));
        }
        let metrics = compare_displayed(&reference, &film, exposure, tonemap);
        points.push(SweepPoint {
            setting: setting
                .iter()
                .map(|(v, _)| v.clone())
                .zip(&config.knobs)
                .map(|(v, k)| (k.name.to_string(), v))
                .collect(),
            ms,
            metrics,
        });
        progress(i + 1, combos.len());
    }
    let result = SweepResult { renderer, points, reference_note };
    write_outputs(config, &result)?;
    Ok(result)
}

fn write_outputs(config: &SweepConfig, result: &SweepResult) -> Result<()> {
    let write = |name: &str, text: String| {
        let path = config.out.join(name);
        std::fs::write(&path, text).map_err(Error::io(&path))
    };
    write("sweep.csv", summary::csv(&result.points))?;
    write("sweep.md", summary::markdown(&config.scene, result))?;
    plot::plots(&result.points, &config.scene, &config.out)
}

/// `out`'s files, for callers that list them.
pub fn output_files(out: &Path) -> [PathBuf; 4] {
    ["sweep.csv", "sweep.md", "sweep.png", "sweep.svg"].map(|f| out.join(f))
}
