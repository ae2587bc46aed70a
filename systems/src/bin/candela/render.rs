//! `candela render SCENE`: the library's `RenderJob` with progress bars on a terminal and
//! Ctrl-C stopping a traced render after the sample pass in flight.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::Ordering;

use candela_engine::components::{AntiAliasing, Integrator};
use candela_engine::sampling::SamplerKind;
use candela_engine::scene::MAX_RESOLUTION;
use candela_systems::Error;
use candela_systems::names::{ANTI_ALIASING, INTEGRATORS, SAMPLERS};
use candela_systems::render_job::{RenderJob, RenderKind};
use clap::ValueEnum;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::options::{BackendArg, from_table};

#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    pub scene: PathBuf,
    /// Output file, .png or .exr; with --frames > 1 a pattern such as out/frame_{:04}.png.
    /// Default: the scene's name with .png, in the current directory.
    #[arg(long)]
    pub out: Option<String>,
    #[arg(long, value_enum, default_value_t = Mode::Raster)]
    pub mode: Mode,
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub frames: u64,
    /// Override the camera's width in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    pub width: Option<u32>,
    /// Override the camera's height in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    pub height: Option<u32>,
    /// Raster samples per pixel (overrides the camera's).
    #[arg(long, value_parser = ["1", "2", "4", "8", "16"])]
    pub msaa: Option<String>,
    /// Post-process anti-aliasing, overriding the camera's: none, fxaa, or taa (blend 0.1; use
    /// --frames so the history converges).
    #[arg(long, value_parser = from_table(&ANTI_ALIASING))]
    pub aa: Option<AntiAliasing>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Where the passes run: cpu, wgpu, or auto (a hardware GPU if found, else the CPU).
    /// Default: the scene's `backend:` setting.
    #[arg(long, value_enum)]
    pub backend: Option<BackendArg>,
    /// Seed of every random stream (stochastic passes only; raster frames draw none).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Write the per-frame report (passes run or skipped, times, counts) as JSON.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Which camera to render, by entity name (default: the first).
    #[arg(long)]
    pub camera: Option<String>,
    /// Traced samples per pixel per frame (trace and both modes).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    pub spp: u32,
    /// Longest traced path in segments: −1 unbounded, 1 emitters only, 2 direct lighting, …
    #[arg(long, default_value_t = -1, allow_negative_numbers = true)]
    pub max_depth: i32,
    #[arg(long, value_parser = from_table(&INTEGRATORS), default_value = "path")]
    pub integrator: Integrator,
    #[arg(long, value_parser = from_table(&SAMPLERS), default_value = "independent")]
    pub sampler: SamplerKind,
    /// Also write the variance of the traced mean as <out>.variance.exr.
    #[arg(long)]
    pub variance: bool,
    /// Refuse the render, before allocating anything, if its memory estimate passes this many
    /// GiB (default: the memory the machine has available).
    #[arg(long, value_name = "GIB")]
    pub memory_limit: Option<f64>,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The rasterized frame.
    Raster,
    /// The path-traced frame.
    Trace,
    /// Both: the traced image goes to <out> with `.traced` before the extension.
    Both,
}

impl From<Mode> for RenderKind {
    fn from(mode: Mode) -> RenderKind {
        match mode {
            Mode::Raster => RenderKind::Raster,
            Mode::Trace => RenderKind::Trace,
            Mode::Both => RenderKind::Both,
        }
    }
}

impl RenderArgs {
    fn job(self) -> RenderJob {
        RenderJob {
            scene: self.scene,
            out: self.out,
            kind: self.mode.into(),
            frames: self.frames,
            width: self.width,
            height: self.height,
            msaa: self.msaa.map(|m| m.parse().expect("clap checked")),
            aa: self.aa,
            threads: self.threads,
            backend: self.backend.map(Into::into),
            seed: self.seed,
            report: self.report,
            camera: self.camera,
            spp: self.spp,
            max_depth: self.max_depth,
            integrator: self.integrator,
            sampler: self.sampler,
            variance: self.variance,
            memory_limit: self.memory_limit.map(|gib| (gib * (1u64 << 30) as f64) as u64),
        }
    }
}

pub fn run(args: RenderArgs) -> Result<(), Error> {
    let render = args.job().start()?;
    let control = render.control();
    let frames = render.job().frames;
    let traced_samples = render.traced_samples();
    {
        let stop = control.stop.clone();
        // Ctrl-C and SIGTERM only ask: a traced render ends after the sample pass in flight, a
        // multi-frame render after the frame in flight, and each writes what it has.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let terminal = std::io::stderr().is_terminal();
    let frame_bar = if frames > 1 && traced_samples.is_none() && terminal {
        let bar = ProgressBar::with_draw_target(Some(frames), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} frames {per_sec} eta {eta}").expect("valid template"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    // Traced renders: a bar over camera samples with samples/s, fed from the pass's counter.
    let sample_bar = traced_samples.filter(|_| terminal).map(|total| {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {percent}% {per_sec} samples eta {eta}").expect("valid template"),
        );
        let (bar2, counter) = (bar.clone(), control.samples.clone());
        std::thread::spawn(move || {
            while !bar2.is_finished() {
                bar2.set_position(counter.load(Ordering::Relaxed));
                std::thread::sleep(std::time::Duration::from_millis(200));
            }
        });
        bar
    });
    // Not a terminal (a log, a pipe): a plain line as soon as the first samples or frame are
    // done, then at most every 5 s, so a long render is seen to progress (and a script can
    // wait for work to have been done before it signals). The frame bar, hidden there, still
    // counts the frames.
    let plain_progress = (!terminal).then(|| {
        let (frame_bar, samples) = (frame_bar.clone(), control.samples.clone());
        std::thread::spawn(move || plain_progress_lines(traced_samples, frames, &samples, &frame_bar))
    });
    let outcome = render.run(|_| frame_bar.inc(1));
    frame_bar.finish_and_clear();
    if let Some(thread) = plain_progress {
        let _ = thread.join();
    }
    if let Some(bar) = sample_bar {
        bar.finish_and_clear();
    }
    let outcome = outcome?;
    for warning in outcome.warnings() {
        eprintln!("{warning}");
    }
    eprintln!("{}", outcome.summary());
    if outcome.interrupted {
        let what = if traced_samples.is_some() {
            "the image holds the samples finished so far (see the .json sidecar)".to_string()
        } else {
            format!("{} of {frames} frame(s) written", outcome.reports.len())
        };
        return Err(Error::Invalid(format!("interrupted: {what}")));
    }
    Ok(())
}

/// The progress lines of a render whose stderr is not a terminal: `candela: 65536 of 6553600
/// samples` (traced) or `candela: 3 of 100 frames` (raster, counted by `frame_bar`), first as
/// soon as there is any, then every 5 s, until `frame_bar` is finished.
fn plain_progress_lines(
    traced_samples: Option<u64>,
    frames: u64,
    samples: &std::sync::atomic::AtomicU64,
    frame_bar: &ProgressBar,
) {
    const EVERY: std::time::Duration = std::time::Duration::from_secs(5);
    let mut last: Option<(std::time::Instant, u64)> = None;
    while !frame_bar.is_finished() {
        let done = match traced_samples {
            Some(_) => samples.load(Ordering::Relaxed),
            None => frame_bar.position(),
        };
        let due = match last {
            None => done > 0,
            Some((at, before)) => done > before && at.elapsed() >= EVERY,
        };
        if due {
            match traced_samples {
                Some(total) => eprintln!("candela: {done} of {total} samples"),
                None => eprintln!("candela: {done} of {frames} frames"),
            }
            last = Some((std::time::Instant::now(), done));
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}
