//! The `post` pass: a camera's post-process anti-aliasing (`Camera::aa`) applied to its raster
//! frame — FXAA in one frame, or TAA's resolve against the camera's history. MSAA happens inside
//! the rasterizer and needs no pass.
//!
//! ```ron
//! camera: (projection: …, width: 640, height: 360, msaa: 4, aa: Fxaa),   // or aa: Taa(blend: 0.1)
//! ```

pub mod fxaa;
mod pixels;
pub mod taa;

use bevy_ecs::prelude::*;
use candela_engine::backend::Backend;
use candela_engine::components::{
    AntiAliasing, Camera, CameraFilm, GlobalTransform, Mesh3d, MotionVectors, PreviousTransform, RenderOrigin,
    TaaHistory,
};
use candela_engine::frame::{FrameReport, PassId, PassInfo, PassTimer, RenderMode};
use candela_engine::{Engine, Plugin};

#[derive(Debug, Clone, Copy, Default)]
pub struct PostPlugin;

impl Plugin for PostPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.add_pass(PassInfo::cpu(PassId::Post, post_needed), (resolve_anti_aliasing, remember_transforms).chain());
    }
}

fn post_needed(world: &World) -> Result<(), String> {
    if !RenderMode::rasterizes(world.get_resource::<RenderMode>()) {
        return Err("--mode trace: nothing is rasterized".into());
    }
    let mut cameras = world.try_query::<&Camera>().expect("Camera is registered");
    if cameras.iter(world).any(|c| c.aa != AntiAliasing::None) {
        Ok(())
    } else {
        Err("no camera asks for FXAA or TAA".into())
    }
}

/// Cameras with what their anti-aliasing reads and writes.
type AntiAliasedViews<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static Camera,
        &'static GlobalTransform,
        &'static mut CameraFilm,
        Option<&'static MotionVectors>,
        Option<&'static mut TaaHistory>,
    ),
>;

fn resolve_anti_aliasing(
    mut cameras: AntiAliasedViews,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    mut commands: Commands,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let (mut fxaa, mut taa) = (0, 0);
    for (entity, camera, global, mut film, motion, history) in &mut cameras {
        match camera.aa {
            AntiAliasing::None => {}
            AntiAliasing::Fxaa => {
                film.0 = backend.install(|| fxaa::fxaa(&film.0, camera.exposure, camera.tonemap));
                fxaa += 1;
            }
            AntiAliasing::Taa { blend } => {
                taa += 1;
                let clip_from_world = camera.clip_from_world(&origin.relative(global));
                let same_size = |h: &TaaHistory| h.film.width() == film.0.width() && h.film.height() == film.0.height();
                match (history, motion) {
                    (Some(mut history), Some(motion)) if same_size(&history) => {
                        let resolved =
                            backend.install(|| taa::resolve(&film.0, &motion.0, &history.film, history.frames, blend));
                        film.0 = resolved.clone();
                        history.film = resolved;
                        history.frames += 1;
                        history.clip_from_world = clip_from_world;
                        history.origin = origin.0;
                    }
                    // The first frame (or a resize) starts the history.
                    _ => {
                        commands.entity(entity).insert(TaaHistory {
                            film: film.0.clone(),
                            frames: 1,
                            clip_from_world,
                            origin: origin.0,
                        });
                    }
                }
            }
        }
    }
    report.ran(PassId::Post, timer.ms(), &[("fxaa_views", fxaa), ("taa_views", taa)]);
}

/// Records every mesh's transform for the next frame's motion vectors (only when some camera
/// uses TAA: nothing else reads them).
fn remember_transforms(
    cameras: Query<&Camera>,
    meshes: Query<(Entity, &GlobalTransform), With<Mesh3d>>,
    mut commands: Commands,
) {
    if !cameras.iter().any(|c| matches!(c.aa, AntiAliasing::Taa { .. })) {
        return;
    }
    for (entity, global) in &meshes {
        commands.entity(entity).insert(PreviousTransform(global.0));
    }
}
