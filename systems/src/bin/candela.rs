//! The `candela` command line: render | info | bench.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::{Camera, DirectionalLight, Mesh3d, Name, PointLight, Spin, SpotLight};
use candela_engine::frame::{FrameReport, Seed};
use candela_engine::mesh::Mesh;
use candela_engine::scene::MAX_RESOLUTION;
use candela_systems::bench::{RasterBench, run_raster_bench};
use candela_systems::output::{OutputErrors, OutputTarget, OutputTargets, has_frame_placeholder};
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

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
    /// Fixed benchmark workloads.
    #[command(subcommand)]
    Bench(BenchCommand),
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
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    /// The rasterized frame.
    Raster,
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Info { scene } => info(&scene),
        Command::Bench(BenchCommand::Raster { mesh, res, msaa, threads, frames, json }) => {
            bench_raster(RasterBench { mesh, res, msaa: msaa.parse().expect("clap checked"), threads, frames }, json)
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
    engine.world_mut().insert_resource(OutputTargets(vec![OutputTarget { camera, pattern: out.clone() }]));

    let progress = if args.frames > 1 && std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(Some(args.frames), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} frames {per_sec} eta {eta}").expect("valid template"),
        );
        bar
    } else {
        ProgressBar::hidden()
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
    let raster_ms: Vec<f64> = reports.iter().filter_map(|r| r.pass("raster").and_then(|p| p.ms)).collect();
    let cam = engine.world().get::<Camera>(camera).expect("camera exists");
    eprintln!(
        "wrote {out}: {}×{}, {} frame(s), msaa {}, raster {:.1} ms/frame",
        cam.width,
        cam.height,
        reports.len(),
        cam.msaa,
        raster_ms.iter().sum::<f64>() / raster_ms.len().max(1) as f64
    );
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
    println!("  animated            {animated}");
    println!("frame plan:");
    print!("{}", engine.plan());
    Ok(())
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
