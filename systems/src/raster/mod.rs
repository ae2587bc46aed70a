//! The `raster` pass: every camera's visible meshes drawn into its film.
//!
//! `cpu` is the tiled software rasterizer, built on the shared kernels of `crate::rasterize`
//! (clipping, fixed-point edge functions, sample patterns, triangle chunks).

pub mod cpu;
pub mod gpu;

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::backend::{Backend, BackendKind, DeviceState};
use candela_engine::components::{
    AntiAliasing, Camera, CameraFilm, GlobalTransform, Mesh3d, MeshMaterial, MotionVectors, PreviousTransform,
    Projection, RenderOrigin, TaaHistory, VisibleEntities,
};
use candela_engine::frame::{FramePlan, FrameReport, PassId, PassInfo, PassTimer, RenderMode, SceneFeatures};
use candela_engine::light::SceneLights;
use candela_engine::material::Material;
use candela_engine::math::{flattens, jitter, jittered};
use candela_engine::mesh::Mesh;
use candela_engine::shadow::ShadowMaps;
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::{GpuTextures, texture_layout};
use candela_engine::{Engine, Plugin};
use glam::Mat4;

use self::cpu::shade::{AreaEmitter, Eye, Lighting, PunctualSource};
use self::cpu::{Draw, MotionView, RasterStats, View, rasterize};
use self::gpu::{GpuRaster, MaterialsVersion, Surfaces, Uploads};

#[derive(Debug, Clone, Copy, Default)]
pub struct RasterPlugin;

impl Plugin for RasterPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.add_pass(PassInfo::cpu_and_wgpu(PassId::Raster, raster_needed), draw_raster_frames);
        engine.add_pass_on(PassId::Raster, BackendKind::Wgpu, draw_raster_frames_on_gpu);
    }
}

fn raster_needed(world: &World) -> Result<(), String> {
    if world.resource::<SceneFeatures>().cameras == 0 {
        Err("the scene has no camera".into())
    } else if !RenderMode::rasterizes(world.get_resource::<RenderMode>()) {
        Err("--mode trace".into())
    } else {
        Ok(())
    }
}

/// The camera's view for the rasterizer, placed by `world_from_view` (render space).
pub fn view_for(camera: &Camera, world_from_view: &Mat4) -> View {
    let eye = match camera.projection {
        Projection::Perspective { .. } => Eye::Point(world_from_view.w_axis.truncate()),
        Projection::Orthographic { .. } => Eye::Direction(world_from_view.z_axis.truncate().normalize()),
    };
    View {
        clip_from_world: camera.clip_from_world(world_from_view),
        width: camera.width,
        height: camera.height,
        msaa: camera.msaa,
        eye,
        motion: None,
    }
}

/// What lights a frame, as one system parameter: the extracted lights and their shadow maps.
#[derive(bevy_ecs::system::SystemParam)]
#[allow(missing_debug_implementations)] // Resources have no useful Debug.
pub struct LightSources<'w> {
    lights: Res<'w, SceneLights>,
    shadows: Res<'w, ShadowMaps>,
    plan: Res<'w, FramePlan>,
}

impl LightSources<'_> {
    /// The frame's lights for shading: punctual lights, every triangle of every emissive mesh
    /// (lights shine into the view from outside it, so this ignores culling) and the ambient
    /// term, in `SceneLights`' order.
    pub fn collect(&self) -> Lighting {
        let lights = &self.lights;
        let punctual = lights.punctual.iter().map(|p| PunctualSource { light: p.light, shadow: None }).collect();
        let area = lights
            .emitters
            .iter()
            .map(|e| AreaEmitter { triangles: e.emissive_triangles().collect(), shadow: None })
            .collect();
        // A constant environment lights an unoccluded surface like ambient light of the same
        // radiance: exact for the diffuse part of convex objects (the white furnace).
        let environment = lights.environment.unwrap_or(glam::Vec3::ZERO);
        Lighting { punctual, area, ambient: lights.ambient + environment }
    }

    /// Gives `lighting` the shadow maps `camera` sees this frame (cascades are per camera), or
    /// none if the shadow pass did not run.
    pub fn with_shadows(&self, lighting: &mut Lighting, camera: Entity) {
        let ran = self.plan.runs(PassId::Shadow);
        let shadow = |light: Entity| if ran { self.shadows.get(light, camera) } else { None };
        for (source, p) in lighting.punctual.iter_mut().zip(&self.lights.punctual) {
            source.shadow = shadow(p.entity);
        }
        for (emitter, e) in lighting.area.iter_mut().zip(&self.lights.emitters) {
            emitter.shadow = shadow(e.entity);
        }
    }
}

/// A TAA camera's view: the projection jittered by this frame's Halton offset, and motion
/// vectors measured from last frame's unjittered projection, carried into this frame's render
/// space.
fn taa_view(mut view: View, history: Option<&TaaHistory>, origin: &RenderOrigin) -> View {
    let frames = history.map_or(0, |h| h.frames);
    let unjittered = view.clip_from_world;
    view.clip_from_world = jittered(unjittered, jitter(frames), view.width, view.height);
    let previous = |h: &TaaHistory| {
        // Last frame's render space is this frame's shifted by origin_now − origin_then.
        h.clip_from_world * Mat4::from_translation(RenderOrigin(h.origin).point(origin.0))
    };
    view.motion =
        Some(MotionView { clip_from_world: unjittered, prev_clip_from_world: history.map_or(unjittered, previous) });
    view
}

/// Meshes with their placements, as the raster pass reads them.
type Drawables<'w, 's> = Query<
    'w,
    's,
    (&'static Mesh3d, &'static MeshMaterial, &'static GlobalTransform, Option<&'static PreviousTransform>),
>;

/// What one camera draws, in render space, and each draw's mesh asset index.
fn camera_draws<'a>(
    visible: &VisibleEntities,
    drawables: &'a Drawables,
    meshes: &'a Assets<Mesh>,
    origin: &RenderOrigin,
) -> (Vec<Draw<'a>>, Vec<usize>) {
    visible
        .entities
        .iter()
        .filter_map(|&e| drawables.get(e).ok())
        .map(|(mesh, material, g, prev)| {
            let draw = Draw {
                mesh: meshes.get(mesh.0),
                material: material.0.index() as u32,
                world_from_local: origin.relative(g),
                prev_world_from_local: origin.relative_affine(&prev.map_or(g.0, |p| p.0)),
            };
            (draw, mesh.0.index())
        })
        // A zero scale leaves nothing to draw (and no inverse transpose for normals).
        .filter(|(d, _)| !flattens(&d.world_from_local))
        .unzip()
}

/// The camera's view this frame: jittered with motion vectors under TAA.
fn camera_view(camera: &Camera, global: &GlobalTransform, history: Option<&TaaHistory>, origin: &RenderOrigin) -> View {
    let view = view_for(camera, &origin.relative(global));
    if matches!(camera.aa, AntiAliasing::Taa { .. }) { taa_view(view, history, origin) } else { view }
}

/// The lights' part of the pass's report, the same on both backends: emissive triangles,
/// punctual lights, and the lights with shadow maps (for the last camera drawn).
fn light_counts(lighting: &Lighting) -> [(&'static str, u64); 3] {
    let shadowed = lighting.punctual.iter().filter(|p| p.shadow.is_some()).count()
        + lighting.area.iter().filter(|a| a.shadow.is_some()).count();
    [
        ("area_light_triangles", lighting.area.iter().map(|a| a.triangles.len() as u64).sum()),
        ("punctual_lights", lighting.punctual.len() as u64),
        ("shadowed_lights", shadowed as u64),
    ]
}

/// Cameras with what drawing them reads and writes.
type RasterViews<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static Camera,
        &'static GlobalTransform,
        &'static VisibleEntities,
        &'static mut CameraFilm,
        Option<&'static TaaHistory>,
    ),
>;

#[allow(clippy::too_many_arguments)] // A system's parameters are its dependency list.
fn draw_raster_frames(
    mut cameras: RasterViews,
    drawables: Drawables,
    mut commands: Commands,
    lights: LightSources,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<Material>>,
    textures: Res<Assets<Texture>>,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let table: Vec<Material> = materials.iter().map(|(_, m)| *m).collect();
    let mut total = RasterStats::default();
    let mut views = 0;
    // Lights are gathered once; only their shadow maps differ between cameras.
    let mut lighting = lights.collect();
    for (entity, camera, global, visible, mut film, history) in &mut cameras {
        lights.with_shadows(&mut lighting, entity);
        let (draws, _) = camera_draws(visible, &drawables, &meshes, &origin);
        let view = camera_view(camera, global, history, &origin);
        let output = backend.install(|| rasterize(&view, &draws, &table, &textures, &lighting));
        let stats = output.stats;
        film.0 = output.film;
        if let Some(motion) = output.motion {
            commands.entity(entity).insert(MotionVectors(motion));
        }
        views += 1;
        total.triangles_submitted += stats.triangles_submitted;
        total.triangles_rasterized += stats.triangles_rasterized;
        total.triangles_clipped += stats.triangles_clipped;
        total.triangles_backface_culled += stats.triangles_backface_culled;
        total.fragments += stats.fragments;
        total.samples += stats.samples;
    }
    report.ran(
        PassId::Raster,
        timer.ms(),
        &[
            ("views", views),
            ("triangles", total.triangles_submitted),
            ("triangles_rasterized", total.triangles_rasterized),
            ("triangles_clipped", total.triangles_clipped),
            ("triangles_backface_culled", total.triangles_backface_culled),
            ("fragments", total.fragments),
            ("samples", total.samples),
        ],
    );
    report.ran(PassId::Raster, 0.0, &light_counts(&lighting));
}

/// The raster pass on wgpu: the CPU system's inputs, drawn by `gpu::GpuRaster`. A failure is
/// recorded in the report (naming the pass) and leaves the camera's last film; a lost device
/// moves the run to the CPU from the next frame.
#[allow(clippy::too_many_arguments)] // A system's parameters are its dependency list.
fn draw_raster_frames_on_gpu(
    mut cameras: RasterViews,
    drawables: Drawables,
    mut commands: Commands,
    lights: LightSources,
    meshes: Res<Assets<Mesh>>,
    (materials, textures, mut pool): (Res<Assets<Material>>, Res<Assets<Texture>>, ResMut<GpuTextures>),
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    mut report: ResMut<FrameReport>,
    mut state: Local<Option<DeviceState<GpuRaster>>>,
) {
    let timer = PassTimer::start();
    let Some(gpu) = backend.gpu() else { return };
    let raster = match DeviceState::for_device(&mut state, gpu, GpuRaster::new) {
        Ok(raster) => raster,
        Err(e) => return report.failed(PassId::Raster, &e.to_string()),
    };
    raster.begin_frame();
    let texture_bytes = match pool.sync(gpu, &textures) {
        Ok(bytes) => bytes,
        Err(e) => return report.failed(PassId::Raster, &e.to_string()),
    };
    let (texture_pool, _) = pool.current().expect("synced");
    let table: Vec<Material> = materials.iter().map(|(_, m)| *m).collect();
    let version =
        MaterialsVersion { tick: materials.change_tick(), count: table.len(), layout: texture_layout(&textures) };
    let surfaces = Surfaces { materials: &table, version: &version, texture_pool };
    let mut uploads = Uploads::default();
    let (mut views, mut triangles) = (0, 0);
    // As on the CPU: lights gathered once, their shadow maps per camera.
    let mut lighting = lights.collect();
    for (entity, camera, global, visible, mut film, history) in &mut cameras {
        lights.with_shadows(&mut lighting, entity);
        let (draws, mesh_ids) = camera_draws(visible, &drawables, &meshes, &origin);
        let view = camera_view(camera, global, history, &origin);
        match raster.render(&view, &draws, &mesh_ids, &surfaces, &lighting, &mut uploads) {
            Ok(output) => {
                if output.samples != camera.msaa {
                    let what = format!("MSAA {}", camera.msaa);
                    let why = format!("--backend auto: the adapter lacks it; drew with MSAA {}", output.samples);
                    report.skip_part(PassId::Raster, &what, &why);
                }
                film.0 = output.film;
                if let Some(motion) = output.motion {
                    commands.entity(entity).insert(MotionVectors(motion));
                }
                views += 1;
                triangles += draws.iter().map(|d| d.mesh.triangles().len() as u64).sum::<u64>();
            }
            Err(e) => {
                report.failed(PassId::Raster, &e.to_string());
                break;
            }
        }
    }
    report.ran(
        PassId::Raster,
        timer.ms(),
        &[
            ("views", views),
            ("triangles", triangles),
            ("meshes_uploaded", uploads.meshes),
            ("materials_uploaded", uploads.materials),
            ("shadow_tables_reused", uploads.shadow_tables_reused),
            ("bytes_uploaded", uploads.bytes),
            ("texture_bytes_uploaded", texture_bytes),
        ],
    );
    report.ran(PassId::Raster, 0.0, &light_counts(&lighting));
}
