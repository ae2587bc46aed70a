//! The `post` pass: a camera's post-process anti-aliasing (`Camera::aa`) applied to its raster
//! frame — FXAA in one frame, or TAA's resolve against the camera's history. MSAA happens inside
//! the rasterizer and needs no pass.
//!
//! ```ron
//! camera: (projection: …, width: 640, height: 360, msaa: 4, aa: Fxaa),   // or aa: Taa(blend: 0.1)
//! ```

pub mod fxaa;
pub mod gpu;
mod pixels;
pub mod taa;

use bevy_ecs::prelude::*;
use candela_engine::backend::{Backend, BackendKind, DeviceState, GpuError};
use candela_engine::components::Tonemap;
use candela_engine::components::{
    AntiAliasing, Camera, CameraFilm, GlobalTransform, Mesh3d, MotionVectors, PreviousTransform, RenderOrigin,
    TaaHistory,
};
use candela_engine::frame::{FrameReport, PassId, PassInfo, PassTimer, RenderMode};
use candela_engine::image::Film;
use candela_engine::{Engine, Plugin};
use glam::Vec2;

#[derive(Debug, Clone, Copy, Default)]
pub struct PostPlugin;

impl Plugin for PostPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.add_pass(
            PassInfo::cpu_and_wgpu(PassId::Post, post_needed),
            (resolve_anti_aliasing, remember_transforms).chain(),
        );
        engine.add_pass_on(
            PassId::Post,
            BackendKind::Wgpu,
            (resolve_anti_aliasing_on_gpu, remember_transforms).chain(),
        );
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

/// The two filters, on one backend or the other (`CpuFilters`, `gpu::GpuPost`).
pub trait Filters {
    fn fxaa(&self, film: &Film, exposure: f32, tonemap: Tonemap) -> Result<Film, GpuError>;
    fn taa(&self, current: &Film, motion: &[Vec2], history: &Film, frames: u32, blend: f32) -> Result<Film, GpuError>;
}

/// The CPU filters, on the backend's thread pool.
struct CpuFilters<'a>(&'a Backend);

impl Filters for CpuFilters<'_> {
    fn fxaa(&self, film: &Film, exposure: f32, tonemap: Tonemap) -> Result<Film, GpuError> {
        Ok(self.0.install(|| fxaa::fxaa(film, exposure, tonemap)))
    }
    fn taa(&self, current: &Film, motion: &[Vec2], history: &Film, frames: u32, blend: f32) -> Result<Film, GpuError> {
        Ok(self.0.install(|| taa::resolve(current, motion, history, frames, blend)))
    }
}

fn resolve_anti_aliasing(
    cameras: AntiAliasedViews,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    commands: Commands,
    report: ResMut<FrameReport>,
) {
    resolve_with(&CpuFilters(&backend), cameras, &origin, commands, report);
}

/// The post pass on wgpu: the same resolve, its filters run by `gpu::GpuPost`. A failure is
/// recorded in the report and leaves that camera's frame unfiltered.
fn resolve_anti_aliasing_on_gpu(
    cameras: AntiAliasedViews,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    commands: Commands,
    mut report: ResMut<FrameReport>,
    mut state: Local<Option<DeviceState<gpu::GpuPost>>>,
) {
    let Some(device) = backend.gpu() else { return };
    match DeviceState::for_device(&mut state, device, gpu::GpuPost::new) {
        Ok(post) => resolve_with(post, cameras, &origin, commands, report),
        Err(e) => report.failed(PassId::Post, &e.to_string()),
    }
}

fn resolve_with(
    filters: &impl Filters,
    mut cameras: AntiAliasedViews,
    origin: &RenderOrigin,
    mut commands: Commands,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let (mut fxaa, mut taa) = (0, 0);
    for (entity, camera, global, mut film, motion, history) in &mut cameras {
        match camera.aa {
            AntiAliasing::None => {}
            AntiAliasing::Fxaa => match filters.fxaa(&film.0, camera.exposure, camera.tonemap) {
                Ok(filtered) => {
                    film.0 = filtered;
                    fxaa += 1;
                }
                Err(e) => report.failed(PassId::Post, &e.to_string()),
            },
            AntiAliasing::Taa { blend } => {
                taa += 1;
                let clip_from_world = camera.clip_from_world(&origin.relative(global));
                let same_size = |h: &TaaHistory| h.film.width() == film.0.width() && h.film.height() == film.0.height();
                match (history, motion) {
                    (Some(mut history), Some(motion)) if same_size(&history) => {
                        let resolved = match filters.taa(&film.0, &motion.0, &history.film, history.frames, blend) {
                            Ok(resolved) => resolved,
                            Err(e) => {
                                report.failed(PassId::Post, &e.to_string());
                                continue;
                            }
                        };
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
