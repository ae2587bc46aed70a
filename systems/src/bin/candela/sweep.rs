//! `candela sweep SCENE --knob …`: accuracy against time over quality knobs.

use std::path::PathBuf;

use candela_engine::scene::MAX_RESOLUTION;
use candela_systems::Error;
use candela_systems::sweep::{SweepConfig, output_files, pareto_front, parse_knob, run_sweep};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::options::{BackendArg, CompareIntegrator};

#[derive(clap::Args, Debug)]
pub struct SweepArgs {
    scene: PathBuf,
    /// NAME=V1,V2,… (repeatable). Trace knobs: spp, integrator, sampler, max_depth, bvh;
    /// raster knobs: msaa, aa, taa_frames, shadow_res, shadow_filter; either: texture_filter,
    /// backend.
    #[arg(long = "knob", required = true)]
    knobs: Vec<String>,
    /// A linear EXR to measure against; default: a traced render, made once and cached in --out.
    #[arg(long)]
    reference: Option<PathBuf>,
    #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..))]
    reference_spp: u32,
    /// Default: path for trace sweeps, direct for raster sweeps.
    #[arg(long, value_enum)]
    reference_integrator: Option<CompareIntegrator>,
    /// Timed runs per setting, after a warm-up run; the median is reported.
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Override the camera's width in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    width: Option<u32>,
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    height: Option<u32>,
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Where the passes run: cpu, wgpu, or auto (a hardware GPU if found, else the CPU).
    /// Default: the scene's `backend:` setting. The `backend` knob sweeps it instead.
    #[arg(long, value_enum)]
    backend: Option<BackendArg>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: SweepArgs) -> Result<(), Error> {
    let knobs = args.knobs.iter().map(|k| parse_knob(k)).collect::<Result<Vec<_>, _>>()?;
    let total: usize = knobs.iter().map(|k| k.values.len()).product();
    let config = SweepConfig {
        scene: args.scene,
        knobs,
        reference: args.reference,
        reference_spp: args.reference_spp,
        reference_integrator: args.reference_integrator.map(Into::into),
        runs: args.runs,
        width: args.width,
        height: args.height,
        threads: args.threads,
        backend: args.backend.map(Into::into),
        out: args.out.clone(),
    };
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} settings, {elapsed} ({eta} left)")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("sweep");
    let result = run_sweep(&config, |done, _| bar.set_position(done as u64));
    bar.finish_and_clear();
    let result = result?;
    let front = pareto_front(&result.points);
    println!(
        "swept {} settings ({} on the Pareto front); wrote {}",
        result.points.len(),
        front.len(),
        output_files(&args.out).map(|p| p.display().to_string()).join(", ")
    );
    Ok(())
}
