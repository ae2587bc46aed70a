//! `candela bench load|raster|rays|shadows|trace`: the fixed benchmark workloads, as text or JSON.

use std::path::PathBuf;

use candela_engine::backend::BackendChoice;
use candela_engine::components::{ShadowFilter, ShadowSettings};
use candela_engine::scene::MAX_RESOLUTION;
use candela_systems::Error;
use candela_systems::bench::{
    LoadBench, RasterBench, RaysBench, ShadowBench, ShadowBenchResult, TraceBench, run_load_bench, run_raster_bench,
    run_rays_bench, run_shadow_bench, run_trace_bench,
};
use candela_systems::names::SHADOW_FILTERS;
use clap::Subcommand;

use crate::options::{BackendArg, from_table};

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Load time (file to a world ready to render) and peak memory of a glTF file, a scene, or
    /// a PLY/OBJ mesh.
    Load {
        file: PathBuf,
        /// Loads this many times and reports the median and the fastest.
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
        runs: u32,
        #[arg(long)]
        json: bool,
    },
    /// Rasterize a mesh with the fixed benchmark camera and light, or a scene (`.ron`, or a glTF
    /// file) as it
    /// describes itself (see `candela_systems::bench`).
    Raster {
        mesh: PathBuf,
        /// With a scene: remove its textures first (the untextured baseline).
        #[arg(long)]
        untextured: bool,
        #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
        res: u32,
        #[arg(long, default_value = "1", value_parser = ["1", "2", "4", "8", "16"])]
        msaa: String,
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Where the passes run: cpu, wgpu, or auto (a hardware GPU if found, else the CPU).
        #[arg(long, value_enum)]
        backend: Option<BackendArg>,
        #[arg(long, default_value_t = 20)]
        frames: usize,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Ray throughput of the tracer on a mesh: primary, incoherent and shadow rays.
    Rays {
        mesh: PathBuf,
        #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
        res: u32,
        #[arg(long, default_value_t = 0)]
        threads: usize,
        #[arg(long)]
        json: bool,
        /// Times the BVH build and each ray set this many times and reports the fastest run
        /// (the least disturbed on a shared machine).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
        runs: u32,
        /// Also write the mesh and the three ray sets as binaries into this folder, to time
        /// another ray tracer on the same rays (docs/embree/embree_rays.c).
        #[arg(long)]
        export: Option<PathBuf>,
    },
    /// Shadow quality against time: each resolution × filter on every shadowed light of a
    /// scene, timed and compared with the traced direct-lighting reference (a Markdown table).
    Shadows {
        scene: PathBuf,
        /// Samples per pixel of the traced reference.
        #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..))]
        spp: u32,
        /// Shadow-map resolutions, comma-separated (256…8192).
        #[arg(long, value_delimiter = ',', default_value = "256,512,1024,2048,4096",
              value_parser = clap::value_parser!(u32).range(
                  *ShadowSettings::RESOLUTIONS.start() as i64..=*ShadowSettings::RESOLUTIONS.end() as i64))]
        res: Vec<u32>,
        /// Filters, comma-separated: hard, pcf (16 taps, radius 1.5 texels), pcss (16 taps).
        #[arg(long, value_delimiter = ',', default_value = "hard,pcf,pcss", value_parser = from_table(&SHADOW_FILTERS))]
        filters: Vec<ShadowFilter>,
        /// Timed frames per setting (median reported), after one warm-up frame.
        #[arg(long, default_value_t = 3)]
        runs: usize,
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Where the passes run: cpu, wgpu, or auto (a hardware GPU if found, else the CPU).
        #[arg(long, value_enum)]
        backend: Option<BackendArg>,
        #[arg(long)]
        json: bool,
    },
    /// Path-traced samples per second on a scene.
    Trace {
        scene: PathBuf,
        /// Remove the scene's textures first (the untextured baseline).
        #[arg(long)]
        untextured: bool,
        #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..))]
        spp: u32,
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Where the passes run: cpu, wgpu, or auto (a hardware GPU if found, else the CPU).
        #[arg(long, value_enum)]
        backend: Option<BackendArg>,
        /// Traces the timed frame this many times and reports the fastest (the least disturbed
        /// on a shared machine).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
        runs: u32,
        #[arg(long)]
        json: bool,
    },
}

pub fn run(command: BenchCommand) -> Result<(), Error> {
    match command {
    BenchCommand::Load { file, runs, json } => run_load_bench(&LoadBench { file, runs: runs as usize }).map(|r| {
        if json {
            println!("{}", serde_json::to_string(&r).expect("serialises"));
        } else {
            let peak = r.peak_mib.map_or("unknown".into(), |m| format!("{m:.1} MiB"));
            println!(
                "{}: {} triangles, load {:.1} ms median ({:.1} fastest of {}), peak memory {peak}",
                r.file, r.triangles, r.ms_median, r.ms_min, r.runs
            );
        }
    }),
    BenchCommand::Raster { mesh, untextured, res, msaa, threads, backend, frames, json } => {
        let backend = backend.map_or(BackendChoice::Cpu, BackendChoice::from);
        let msaa = msaa.parse().expect("clap checked");
        bench_raster(RasterBench { mesh, res, msaa, threads, backend, frames, untextured }, json)
    }
    BenchCommand::Rays { mesh, res, threads, json, runs, export } => {
        run_rays_bench(&RaysBench { mesh, res, threads, runs: runs as usize, export }).map(|r| {
            if json {
                println!("{}", serde_json::to_string(&r).expect("serialises"));
            } else {
                println!(
                    "{}: {} triangles, {} thread(s): BVH build {:.0} ms; primary {:.2} M rays/s ({:.1}% hit), incoherent {:.2} M rays/s ({:.1}% hit), shadow {:.2} M rays/s ({:.1}% occluded)",
                    r.mesh, r.triangles, r.threads, r.build_ms, r.primary_mrays, r.primary_hit_pct, r.incoherent_mrays, r.incoherent_hit_pct, r.shadow_mrays, r.shadow_occluded_pct
                );
            }
        })
    }
    BenchCommand::Shadows { scene, spp, res, filters, runs, threads, backend, json } => {
        let backend = backend.map(BackendChoice::from);
        run_shadow_bench(&ShadowBench { scene, spp, resolutions: res, filters, runs, threads, backend })
            .map(|r| print_shadow_bench(&r, json))
    }
    BenchCommand::Trace { scene, untextured, spp, threads, backend, runs, json } => {
        let backend = backend.map(BackendChoice::from);
        run_trace_bench(&TraceBench { scene, spp, threads, backend, runs: runs as usize, untextured }).map(|r| {
            if json {
                println!("{}", serde_json::to_string(&r).expect("serialises"));
            } else {
                println!(
                    "{}: {}×{} at {} spp on {} ({} CPU thread(s)): {:.0} ms, {:.3} M samples/s (prepare {:.1} ms{})",
                    r.scene,
                    r.width,
                    r.height,
                    r.spp,
                    r.backend,
                    r.threads,
                    r.trace_ms,
                    r.samples_per_s / 1e6,
                    r.prepare_ms,
                    if r.runs > 1 { format!("; fastest of {} runs", r.runs) } else { String::new() }
                );
            }
        })
    }
    }
}

fn print_shadow_bench(r: &ShadowBenchResult, json: bool) {
    if json {
        println!("{}", serde_json::to_string(r).expect("serialises"));
        return;
    }
    println!(
        "{} ({}×{}, {} thread(s)); reference: traced direct lighting, {} spp\n",
        r.scene, r.width, r.height, r.threads, r.reference_spp
    );
    println!("| resolution | filter | shadow ms | raster ms | frame ms | mean FLIP | RMSE |");
    println!("|---:|---|---:|---:|---:|---:|---:|");
    for row in std::iter::once(&r.unshadowed).chain(&r.rows) {
        let res = if row.resolution == 0 { "—".to_string() } else { row.resolution.to_string() };
        println!(
            "| {res} | {} | {:.1} | {:.1} | {:.1} | {:.4} | {:.4} |",
            row.filter, row.shadow_ms, row.raster_ms, row.frame_ms, row.flip, row.rmse
        );
    }
}

fn bench_raster(config: RasterBench, json: bool) -> Result<(), Error> {
    let r = run_raster_bench(&config)?;
    if json {
        println!("{}", serde_json::to_string(&r).expect("serialises"));
    } else {
        println!(
            "{}: {} triangles at {}×{} msaa {} on {} thread(s): {:.1} ms median ({:.1}–{:.1}), {:.1} Mtris/s",
            r.mesh,
            r.triangles,
            r.res,
            r.height,
            r.msaa,
            r.threads,
            r.frame_ms_median,
            r.frame_ms_min,
            r.frame_ms_max,
            r.mtris_per_s
        );
    }
    Ok(())
}
