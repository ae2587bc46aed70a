//! `candela compare SCENE`: the raster frame against its traced reference.

use std::path::PathBuf;

use candela_engine::frame::TraceOptions;
use candela_systems::Error;
use candela_systems::compare::{CompareConfig, run_compare};

use crate::options::{BackendArg, CompareIntegrator};

#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    scene: PathBuf,
    /// Samples per pixel of the traced reference.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..))]
    spp: u32,
    /// `direct` is the raster pass's counterpart; `path` adds indirect light.
    #[arg(long, value_enum, default_value_t = CompareIntegrator::Direct)]
    integrator: CompareIntegrator,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Where the passes run: cpu, wgpu, or auto (a hardware GPU if found, else the CPU).
    /// Default: the scene's `backend:` setting.
    #[arg(long, value_enum)]
    backend: Option<BackendArg>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: CompareArgs) -> Result<(), Error> {
    let config = CompareConfig {
        scene: args.scene,
        trace: TraceOptions {
            spp: args.spp,
            integrator: args.integrator.into(),
            seed: args.seed,
            ..TraceOptions::default()
        },
        out: args.out.clone(),
        threads: args.threads,
        backend: args.backend.map(Into::into),
    };
    let r = run_compare(&config)?;
    let m = &r.metrics;
    println!(
        "{}: mean FLIP {:.4} (p95 {:.4}, max {:.4}), RMSE {:.5}, relMSE {:.5}, PSNR {:.2} dB, SSIM {:.4}; raster {:.1} ms, traced {:.0} ms ({} spp {}); wrote {}",
        r.scene,
        m.flip_mean,
        m.flip_p95,
        m.flip_max,
        m.rmse,
        m.rel_mse,
        m.psnr,
        m.ssim,
        r.raster_ms,
        r.traced_ms,
        r.spp,
        r.integrator,
        args.out.join("report.html").display()
    );
    Ok(())
}
