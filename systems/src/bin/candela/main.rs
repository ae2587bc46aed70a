//! The `candela` command line: render | info | compare | sweep | bench, one module per command.
//! Each module parses its arguments into the library's own job or config and prints the result;
//! the work itself is `candela_systems`' (so tests and other programs can do the same).

mod bench;
mod compare;
mod info;
mod options;
mod render;
mod sweep;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    Render(render::RenderArgs),
    /// Print the scene's entities, the GPU adapters found and the frame plan (which passes run,
    /// on which backend, and why not).
    Info {
        scene: std::path::PathBuf,
        /// The backend to plan for: cpu, wgpu, or auto (default: the scene's `backend:`).
        #[arg(long, value_enum)]
        backend: Option<options::BackendArg>,
    },
    /// Compare the raster frame with its traced reference: images, FLIP heatmap, metrics,
    /// and an HTML report, written into --out.
    Compare(compare::CompareArgs),
    /// Sweep quality knobs: render every combination, time it, measure its error against a
    /// reference, and write sweep.csv, sweep.png/.svg (error against time) and sweep.md.
    Sweep(sweep::SweepArgs),
    /// Fixed benchmark workloads.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
}

fn main() -> ExitCode {
    quiet_headless_vulkan_probe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => render::run(args),
        Command::Info { scene, backend } => info::run(&scene, backend.map(Into::into)),
        Command::Compare(args) => compare::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Bench(command) => bench::run(command),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}

/// Mesa's Vulkan device-select layer (installed with lavapipe) asks Wayland for the default
/// GPU while adapters are listed; with no valid `XDG_RUNTIME_DIR` (a headless machine)
/// libwayland prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment." twice,
/// a false error in our output. Candela lists and orders adapters itself, so on such a machine
/// the layer is switched off (`NODEVICE_SELECT=1`, the layer's own switch); a desktop session
/// with a runtime directory keeps it.
#[allow(unsafe_code)]
fn quiet_headless_vulkan_probe() {
    let runtime_dir_valid = std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir());
    if !runtime_dir_valid && std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: the first statement of `main`, before any thread exists (the Ctrl-C handler's
        // and rayon's come later), so nothing reads the environment concurrently.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
}
