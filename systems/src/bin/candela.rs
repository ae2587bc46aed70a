//! The `candela` command line: render | info | compare | sweep | bench.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::AntiAliasing;
use candela_engine::components::Integrator;
use candela_engine::components::{
    Camera, DirectionalLight, Mesh3d, Name, PointLight, ShadowFilter, ShadowSettings, Spin, SpotLight,
};
use candela_engine::frame::RenderMode;
use candela_engine::frame::TraceOptions;
use candela_engine::frame::{FrameReport, PassId, Seed};
use candela_engine::image::TraceFilm;
use candela_engine::mesh::Mesh;
use candela_engine::sampling::SamplerKind;
use candela_engine::scene::MAX_RESOLUTION;
use candela_systems::bench::{
    RasterBench, RaysBench, ShadowBench, ShadowBenchResult, TraceBench, run_raster_bench, run_rays_bench,
    run_shadow_bench, run_trace_bench,
};
use candela_systems::compare::{CompareConfig, run_compare};
use candela_systems::names::{ANTI_ALIASING, INTEGRATORS, SAMPLERS, SHADOW_FILTERS, named, names};
use candela_systems::output::{FilmSource, OutputErrors, OutputTarget, OutputTargets, has_frame_placeholder};
use candela_systems::sweep::{SweepConfig, output_files, pareto_front, parse_knob, run_sweep};
use candela_systems::trace::TraceControl;
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::atomic::Ordering;

#[derive(Parser, Debug)]
#[command(
    name = "candela",
    version,
    about = "Candela: an entity-component renderer whose raster frames answer to a traced reference"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render a scene headless to PNG or EXR.
    Render(RenderArgs),
    /// Print the scene's entities and its frame plan (which passes run, and why not).
    Info { scene: PathBuf },
    /// Compare the raster frame with its traced reference: images, FLIP heatmap, metrics,
    /// and an HTML report, written into --out.
    Compare(CompareArgs),
    /// Sweep quality knobs: render every combination, time it, measure its error against a
    /// reference, and write sweep.csv, sweep.png/.svg (error against time) and sweep.md.
    Sweep(SweepArgs),
    /// Fixed benchmark workloads.
    #[command(subcommand)]
    Bench(BenchCommand),
}

#[derive(clap::Args, Debug)]
struct CompareArgs {
    scene: PathBuf,
    /// Samples per pixel of the traced reference.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..))]
    spp: u32,
    /// `direct` is the raster pass's counterpart; `path` adds indirect light.
    #[arg(long, value_enum, default_value_t = CompareIntegrator::Direct)]
    integrator: CompareIntegrator,
    /// The raster backend (only the CPU one exists so far).
    #[arg(long, default_value = "cpu", value_parser = ["cpu"])]
    backend: String,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

#[derive(clap::Args, Debug)]
struct SweepArgs {
    scene: PathBuf,
    /// NAME=V1,V2,… (repeatable). Trace knobs: spp, integrator, sampler, max_depth, bvh;
    /// raster knobs: msaa, aa, taa_frames, shadow_res, shadow_filter; either: backend.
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
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum CompareIntegrator {
    Direct,
    Path,
}

#[derive(clap::Args, Debug)]
struct RenderArgs {
    scene: PathBuf,
    /// Output file, .png or .exr; with --frames > 1 a pattern such as out/frame_{:04}.png.
    /// Default: the scene's name with .png, in the current directory.
    #[arg(long)]
    out: Option<String>,
    #[arg(long, value_enum, default_value_t = Mode::Raster)]
    mode: Mode,
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    frames: u64,
    /// Override the camera's width in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    width: Option<u32>,
    /// Override the camera's height in pixels.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
    height: Option<u32>,
    /// Raster samples per pixel (overrides the camera's).
    #[arg(long, value_parser = ["1", "2", "4", "8", "16"])]
    msaa: Option<String>,
    /// Post-process anti-aliasing, overriding the camera's: none, fxaa, or taa (blend 0.1; use
    /// --frames so the history converges).
    #[arg(long, value_parser = from_table(&ANTI_ALIASING))]
    aa: Option<AntiAliasing>,
    /// Worker threads (default: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Seed of every random stream (stochastic passes only; raster frames draw none).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write the per-frame report (passes run or skipped, times, counts) as JSON.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Which camera to render, by entity name (default: the first).
    #[arg(long)]
    camera: Option<String>,
    /// Traced samples per pixel per frame (trace and both modes).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..))]
    spp: u32,
    /// Longest traced path in segments: −1 unbounded, 1 emitters only, 2 direct lighting, …
    #[arg(long, default_value_t = -1, allow_negative_numbers = true)]
    max_depth: i32,
    #[arg(long, value_parser = from_table(&INTEGRATORS), default_value = "path")]
    integrator: Integrator,
    #[arg(long, value_parser = from_table(&SAMPLERS), default_value = "independent")]
    sampler: SamplerKind,
    /// Also write the variance of the traced mean as <out>.variance.exr.
    #[arg(long)]
    variance: bool,
}

/// A parser for one of the `names` tables: its names are the possible values in --help and in
/// the error for anything else.
fn from_table<T: Copy + Send + Sync + 'static>(
    table: &'static [(&'static str, T)],
) -> impl clap::builder::TypedValueParser<Value = T> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(names(table))
        .map(move |s: String| named(table, &s).expect("a listed name"))
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// The rasterized frame.
    Raster,
    /// The path-traced frame.
    Trace,
    /// Both: the traced image goes to <out> with `.traced` before the extension.
    Both,
}

#[derive(Subcommand, Debug)]
enum BenchCommand {
    /// Rasterize a mesh with the fixed benchmark camera and light (see `candela_systems::bench`).
    Raster {
        mesh: PathBuf,
        #[arg(long, default_value_t = 1024, value_parser = clap::value_parser!(u32).range(1..=MAX_RESOLUTION as i64))]
        res: u32,
        #[arg(long, default_value = "1", value_parser = ["1", "2", "4", "8", "16"])]
        msaa: String,
        #[arg(long, default_value_t = 0)]
        threads: usize,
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
        #[arg(long)]
        json: bool,
    },
    /// Path-traced samples per second on a scene.
    Trace {
        scene: PathBuf,
        #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..))]
        spp: u32,
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Traces the timed frame this many times and reports the fastest (the least disturbed
        /// on a shared machine).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
        runs: u32,
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Info { scene } => info(&scene),
        Command::Compare(args) => compare(args),
        Command::Sweep(args) => sweep(args),
        Command::Bench(BenchCommand::Raster { mesh, res, msaa, threads, frames, json }) => {
            bench_raster(RasterBench { mesh, res, msaa: msaa.parse().expect("clap checked"), threads, frames }, json)
        }
        Command::Bench(BenchCommand::Rays { mesh, res, threads, json, runs, export }) => {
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
        Command::Bench(BenchCommand::Shadows { scene, spp, res, filters, runs, threads, json }) => {
            run_shadow_bench(&ShadowBench { scene, spp, resolutions: res, filters, runs, threads })
                .map(|r| print_shadow_bench(&r, json))
        }
        Command::Bench(BenchCommand::Trace { scene, spp, threads, runs, json }) => {
            run_trace_bench(&TraceBench { scene, spp, threads, runs: runs as usize }).map(|r| {
                if json {
                    println!("{}", serde_json::to_string(&r).expect("serialises"));
                } else {
                    println!(
                        "{}: {}×{} at {} spp on {} thread(s): {:.0} ms, {:.3} M samples/s (prepare {:.1} ms{})",
                        r.scene,
                        r.width,
                        r.height,
                        r.spp,
                        r.threads,
                        r.trace_ms,
                        r.samples_per_s / 1e6,
                        r.prepare_ms,
                        if r.runs > 1 { format!("; fastest of {} runs", r.runs) } else { String::new() }
                    );
                }
            })
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn load(scene: &Path) -> Result<Engine, String> {
    candela_systems::engine_for_scene_file(scene).map_err(|e| e.to_string())
}

fn render(args: RenderArgs) -> Result<(), String> {
    let mut engine = load(&args.scene)?;
    engine.set_threads(args.threads).map_err(|e| e.to_string())?;
    engine.world_mut().insert_resource(Seed(args.seed));
    let camera = match &args.camera {
        Some(name) => engine
            .entity_by_name(name)
            .filter(|&e| engine.world().get::<Camera>(e).is_some())
            .ok_or_else(|| format!("{}: no camera is named '{name}'", args.scene.display()))?,
        None => {
            *engine.cameras().first().ok_or_else(|| format!("{}: the scene has no camera", args.scene.display()))?
        }
    };
    {
        let mut cam = engine.world_mut().get_mut::<Camera>(camera).expect("checked above");
        if let Some(w) = args.width {
            cam.width = w;
        }
        if let Some(h) = args.height {
            cam.height = h;
        }
        if let Some(aa) = args.aa {
            cam.aa = aa;
        }
        if let Some(m) = &args.msaa {
            cam.msaa = m.parse().expect("clap checked");
        }
    }
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args.scene.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "frame".into());
        if args.frames > 1 { format!("{stem}_{{:04}}.png") } else { format!("{stem}.png") }
    });
    if args.frames > 1 && !has_frame_placeholder(&out) {
        return Err(format!(
            "--out '{out}' would be overwritten by each of the {} frames; use a pattern such as frame_{{:04}}.png",
            args.frames
        ));
    }
    if args.max_depth == 0 || args.max_depth < -1 {
        return Err(format!("--max-depth must be −1 (unbounded) or ≥ 1, got {}", args.max_depth));
    }
    let trace = (args.mode != Mode::Raster).then(|| TraceOptions {
        spp: args.spp,
        max_depth: args.max_depth,
        integrator: args.integrator,
        sampler: args.sampler,
        seed: args.seed,
        ..TraceOptions::default()
    });
    engine.world_mut().insert_resource(RenderMode { raster: args.mode != Mode::Trace, trace });
    let mut targets = Vec::new();
    let sibling = |tag: &str, ext: Option<&str>| {
        let path = Path::new(&out);
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let ext = ext
            .map(str::to_owned)
            .or_else(|| path.extension().map(|e| e.to_string_lossy().into_owned()))
            .unwrap_or_default();
        path.with_file_name(format!("{stem}.{tag}.{ext}")).to_string_lossy().into_owned()
    };
    match args.mode {
        Mode::Raster => targets.push(OutputTarget { camera, pattern: out.clone(), source: FilmSource::Raster }),
        Mode::Trace => targets.push(OutputTarget { camera, pattern: out.clone(), source: FilmSource::Traced }),
        Mode::Both => {
            targets.push(OutputTarget { camera, pattern: out.clone(), source: FilmSource::Raster });
            targets.push(OutputTarget { camera, pattern: sibling("traced", None), source: FilmSource::Traced });
        }
    }
    if args.variance && args.mode != Mode::Raster {
        targets.push(OutputTarget {
            camera,
            pattern: sibling("variance", Some("exr")),
            source: FilmSource::TracedVariance,
        });
    }
    engine.world_mut().insert_resource(OutputTargets(targets));
    let control = engine.world().resource::<TraceControl>().clone();
    if trace.is_some() {
        let stop = control.stop.clone();
        // Ctrl-C only asks: the render ends after the sample pass in flight and writes what it has.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }

    let progress = if args.frames > 1 && trace.is_none() && std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(Some(args.frames), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} frames {per_sec} eta {eta}").expect("valid template"),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    // Traced renders: a bar over camera samples with samples/s, fed from the pass's counter.
    let sample_bar = match (trace, std::io::stderr().is_terminal()) {
        (Some(t), true) => {
            let cam = engine.world().get::<Camera>(camera).expect("camera exists");
            let total = cam.width as u64 * cam.height as u64 * t.spp as u64 * args.frames;
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {percent}% {per_sec} samples eta {eta}")
                    .expect("valid template"),
            );
            let (bar2, counter) = (bar.clone(), control.samples.clone());
            std::thread::spawn(move || {
                while !bar2.is_finished() {
                    bar2.set_position(counter.load(Ordering::Relaxed));
                    std::thread::sleep(std::time::Duration::from_millis(200));
                }
            });
            Some(bar)
        }
        _ => None,
    };
    let mut reports: Vec<FrameReport> = Vec::new();
    let mut failure = None;
    for _ in 0..args.frames {
        reports.push(engine.run_frame());
        progress.inc(1);
        let errors = std::mem::take(&mut engine.world_mut().resource_mut::<OutputErrors>().0);
        if !errors.is_empty() {
            failure = Some(errors.join("\n"));
            break;
        }
    }
    progress.finish_and_clear();
    if let Some(bar) = sample_bar {
        bar.finish_and_clear();
    }
    let interrupted = control.stop.load(Ordering::Relaxed);
    if let Some(path) = &args.report {
        #[derive(serde::Serialize)]
        struct Report<'a> {
            frames: &'a [FrameReport],
        }
        std::fs::write(path, serde_json::to_string_pretty(&Report { frames: &reports }).expect("reports serialise"))
            .map_err(|e| format!("{}: cannot write the report: {e}", path.display()))?;
    }
    if let Some(message) = failure {
        return Err(message);
    }
    let mean_ms = |pass: PassId| {
        let ms: Vec<f64> = reports.iter().filter_map(|r| r.pass(pass).and_then(|p| p.ms)).collect();
        (!ms.is_empty()).then(|| ms.iter().sum::<f64>() / ms.len() as f64)
    };
    let cam = engine.world().get::<Camera>(camera).expect("camera exists");
    let mut summary = format!("wrote {out}: {}×{}, {} frame(s)", cam.width, cam.height, reports.len());
    if let Some(ms) = mean_ms(PassId::Raster) {
        summary += &format!(", msaa {}, raster {ms:.1} ms/frame", cam.msaa);
    }
    if let Some(ms) = mean_ms(PassId::Trace) {
        let film = engine.world().get::<TraceFilm>(camera);
        let spp = film.map_or(0, |f| f.spp);
        let mean = film.map(|f| f.mean().mean()).unwrap_or_default();
        summary += &format!(
            ", traced {spp} spp, trace {ms:.0} ms/frame, traced image mean ({:.6}, {:.6}, {:.6})",
            mean.x, mean.y, mean.z
        );
    }
    eprintln!("{summary}");
    if interrupted {
        return Err("interrupted: the image holds the samples finished so far (see the .json sidecar)".into());
    }
    Ok(())
}

fn info(scene: &Path) -> Result<(), String> {
    let mut engine = load(scene)?;
    let world = engine.world_mut();
    let entities = world.query::<&Name>().iter(world).count();
    let cameras = world.query::<&Camera>().iter(world).count();
    let meshes: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
    let triangles: usize = meshes.iter().map(|&h| world.resource::<Assets<Mesh>>().get(h).triangles().len()).sum();
    let points = world.query::<&PointLight>().iter(world).count();
    let spots = world.query::<&SpotLight>().iter(world).count();
    let dirs = world.query::<&DirectionalLight>().iter(world).count();
    let animated = world.query::<&Spin>().iter(world).count();
    let materials = world.resource::<Assets<candela_engine::material::Material>>().len();
    println!("{}", scene.display());
    println!("  entities            {entities}");
    println!("  cameras             {cameras}");
    println!("  meshes              {} ({triangles} triangles)", meshes.len());
    println!("  materials           {materials}");
    println!("  point lights        {points}");
    println!("  spot lights         {spots}");
    println!("  directional lights  {dirs}");
    let features = world.resource::<candela_engine::SceneFeatures>().clone();
    println!("  area lights         {} emissive mesh(es)", features.emissive_meshes);
    println!("  casting shadows     {} light(s)", features.shadow_casting_lights);
    println!("  animated            {animated}");
    println!("frame plan:");
    print!("{}", engine.plan());
    Ok(())
}

fn compare(args: CompareArgs) -> Result<(), String> {
    let integrator = match args.integrator {
        CompareIntegrator::Direct => Integrator::Direct,
        CompareIntegrator::Path => Integrator::Path,
    };
    let config = CompareConfig {
        scene: args.scene,
        trace: TraceOptions { spp: args.spp, integrator, seed: args.seed, ..TraceOptions::default() },
        out: args.out.clone(),
        threads: args.threads,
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

fn sweep(args: SweepArgs) -> Result<(), String> {
    let knobs = args.knobs.iter().map(|k| parse_knob(k)).collect::<Result<Vec<_>, _>>()?;
    let total: usize = knobs.iter().map(|k| k.values.len()).product();
    let config = SweepConfig {
        scene: args.scene,
        knobs,
        reference: args.reference,
        reference_spp: args.reference_spp,
        reference_integrator: args.reference_integrator.map(|i| match i {
            CompareIntegrator::Direct => Integrator::Direct,
            CompareIntegrator::Path => Integrator::Path,
        }),
        runs: args.runs,
        width: args.width,
        height: args.height,
        threads: args.threads,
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

fn bench_raster(config: RasterBench, json: bool) -> Result<(), String> {
    let r = run_raster_bench(&config)?;
    if json {
        println!("{}", serde_json::to_string(&r).expect("serialises"));
    } else {
        println!(
            "{}: {} triangles at {}² msaa {} on {} thread(s): {:.1} ms median ({:.1}–{:.1}), {:.1} Mtris/s",
            r.mesh,
            r.triangles,
            r.res,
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
