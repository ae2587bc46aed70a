//! # candela-systems
//!
//! One module and plugin per pass — `simulate` (animate), `propagate` (transform), `cull`,
//! `shadow`, `raster`, `trace`, `post`, `output` — and `DefaultPlugins`, which wires them all into an `Engine`.
//! The `candela` CLI lives in `src/bin/candela.rs`.

pub mod animate;
pub mod bench;
pub mod compare;
pub mod cull;
pub mod error;
pub mod lights;
pub mod memory;
pub mod names;
pub mod output;
pub mod plot_font;
pub mod post;
pub mod raster;
pub mod rasterize;
pub mod render_job;
pub mod shadow;
pub mod sweep;
pub mod trace;
pub mod transform;
mod wgsl;

use std::path::Path;

use candela_engine::backend::{Backend, BackendChoice};
use candela_engine::scene::{SceneError, SceneSettings};
use candela_engine::{Engine, Plugin};

pub use self::error::Error;

/// Every pass this build has, in stage order.
#[derive(Debug, Clone, Copy, Default)]
pub struct DefaultPlugins;

impl Plugin for DefaultPlugins {
    fn build(&self, engine: &mut Engine) {
        engine
            .add_plugin(animate::AnimatePlugin)
            .add_plugin(transform::TransformPlugin)
            .add_plugin(cull::CullPlugin)
            .add_plugin(shadow::ShadowPlugin)
            .add_plugin(raster::RasterPlugin)
            .add_plugin(trace::TracePlugin)
            .add_plugin(post::PostPlugin)
            .add_plugin(output::OutputPlugin);
    }
}

/// A fully wired engine with no scene.
pub fn default_engine() -> Engine {
    let mut engine = Engine::new();
    engine.add_plugin(DefaultPlugins);
    engine
}

/// A fully wired engine with the scene file spawned. What a glTF import skipped is said on
/// stderr, a line each (`candela info` lists it with the counts).
pub fn engine_for_scene_file(path: &Path) -> Result<Engine, SceneError> {
    let mut engine = default_engine();
    engine.load_scene_file(path)?;
    if let Some(reports) = engine.world().get_resource::<candela_engine::gltf::GltfReports>() {
        for line in reports.0.iter().flat_map(|r| r.skipped.iter().map(move |s| (r, s))) {
            eprintln!("candela: {}: {}", line.0.path.display(), line.1);
        }
    }
    Ok(engine)
}

/// Puts `engine` on the backend a run asks for: `choice` (a `--backend` flag) or else the
/// scene's `backend:` setting, with a CPU pool of `threads` (0: one per core). `auto` falling
/// back to the CPU is said on stderr.
pub fn use_backend(engine: &mut Engine, choice: Option<BackendChoice>, threads: usize) -> Result<(), Error> {
    let choice = choice.unwrap_or(engine.world().resource::<SceneSettings>().backend);
    let chosen = Backend::choose(choice, threads)?;
    if let Some(note) = &chosen.note {
        eprintln!("candela: {note}");
    }
    engine.set_backend(chosen.backend);
    Ok(())
}

/// A loaded scene's engine and the camera a command measures.
#[derive(Debug)]
pub struct SceneCamera {
    pub engine: Engine,
    pub camera: bevy_ecs::entity::Entity,
}

/// The scene file's engine on `backend` (see `use_backend`) with `threads` threads (0: all
/// cores) and its first camera: what every command that measures one camera's frames starts
/// from.
pub fn engine_and_first_camera(
    path: &Path,
    threads: usize,
    backend: Option<BackendChoice>,
) -> Result<SceneCamera, Error> {
    let mut engine = engine_for_scene_file(path)?;
    use_backend(&mut engine, backend, threads)?;
    let camera = *engine.cameras().first().ok_or_else(|| Error::NoCamera(path.to_path_buf()))?;
    Ok(SceneCamera { engine, camera })
}
