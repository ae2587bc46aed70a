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
pub mod post;
pub mod raster;
pub mod rasterize;
pub mod render_job;
pub mod shadow;
pub mod sweep;
pub mod trace;
pub mod transform;

use std::path::Path;

use candela_engine::scene::SceneError;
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

/// A fully wired engine with the scene file spawned.
pub fn engine_for_scene_file(path: &Path) -> Result<Engine, SceneError> {
    let mut engine = default_engine();
    engine.load_scene_file(path)?;
    Ok(engine)
}

/// A loaded scene's engine and the camera a command measures.
#[derive(Debug)]
pub struct SceneCamera {
    pub engine: Engine,
    pub camera: bevy_ecs::entity::Entity,
}

/// The scene file's engine on `threads` threads (0: all cores) and its first camera: what every
/// command that measures one camera's frames starts from.
pub fn engine_and_first_camera(path: &Path, threads: usize) -> Result<SceneCamera, Error> {
    let mut engine = engine_for_scene_file(path)?;
    engine.set_threads(threads)?;
    let camera = *engine.cameras().first().ok_or_else(|| Error::NoCamera(path.to_path_buf()))?;
    Ok(SceneCamera { engine, camera })
}
