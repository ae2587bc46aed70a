//! The `raster` pass: every camera's visible meshes drawn into its film.
//!
//! `cpu` is the tiled software rasterizer, built on the shared kernels of `crate::rasterize`
//! (clipping, fixed-point edge functions, sample patterns, triangle chunks).

pub mod cpu;
pub mod gpu;
pub mod image_based;
pub mod lighting;
mod view;

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::assets::Handle;
use candela_engine::backend::GpuContext;
use candela_engine::backend::{Backend, BackendKind, DeviceState};
use candela_engine::components::{
    AntiAliasing, Camera, CameraFilm, GlobalTransform, Mesh3d, MeshMaterial, MotionVectors, PreviousTransform,
    Projection, RenderOrigin, TaaHistory, VisibleEntities,
};
use candela_engine::frame::{FramePlan, FrameReport, PassId, PassInfo, PassTimer, RenderMode, SceneFeatures};
use candela_engine::light::{Environment, SceneLights};
use candela_engine::material::Material;
use candela_engine::material::gpu::GpuMaterials;
use candela_engine::math::{flattens, jitter, jittered};
use candela_engine::mesh::Mesh;
use candela_engine::mesh::gpu::{GpuMeshes, MeshUploads};
use candela_engine::shadow::ShadowMaps;
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::GpuTextures;
use candela_engine::{Engine, Plugin};
use glam::Mat4;
use std::sync::Arc;

use self::cpu::{RasterStats, rasterize};
use self::gpu::{GpuRaster, Surfaces, Uploads};
use self::image_based::{PreparedImageBased, prepare_image_based_light};
pub use self::lighting::{AreaEmitter, Lighting, PunctualSource, area_reflected, punctual_reflected};
pub use self::view::{Draw, Eye, MotionView, View};

#[derive(Debug, Clone, Copy, Default)]
pub struct RasterPlugin;

impl Plugin for RasterPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.world_mut().init_resource::<PreparedImageBased>();
        engine.add_pass(
            PassInfo::cpu_and_wgpu(PassId::Raster, raster_needed),
            (prepare_image_based_light, draw_raster_frames).chain(),
        );
        engine.add_pass_on(
            PassId::Raster,
            BackendKind::Wgpu,
            (prepare_image_based_light, draw_raster_frames_on_gpu).chain(),
        );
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
    image_based: Res<'w, PreparedImageBased>,
}

impl LightSources<'_> {
    /// The frame's lights for shading: punctual lights, every triangle of every emissive mesh
    /// (lights shine into the view from outside it, so this ignores culling), the ambient term
    /// and the environment map prepared for image-based lighting, in `SceneLights`' order.
    pub fn collect(&self) -> Lighting {
        let lights = &self.lights;
        let punctual = lights
            .punctual
            .iter()
            .map(|p| PunctualSource { light: p.light, shadow: None, diffuse_only: p.environment_sun })
            .collect();
        let area = lights
            .emitters
            .iter()
            .map(|e| AreaEmitter { triangles: e.emissive_triangles().collect(), shadow: None })
            .collect();
        // A constant environment lights an unoccluded surface like ambient light of the same
        // radiance: exact for the diffuse part of convex objects (the white furnace). A map
        // lights it by image-based lighting instead.
        let image_based = self.image_based.for_lights(lights);
        let constant = match &lights.environment {
            Some(Environment::Constant(radiance)) => *radiance,
            _ => glam::Vec3::ZERO,
        };
        Lighting { punctual, area, ambient: lights.ambient + constant, image_based }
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

/// What one camera draws, in render space, and each draw's mesh asset: the opaque draws in
/// their order, then the blended ones (`Material::blends`) back to front by the distance from
/// the eye to the centre of their bounds (along the view direction for an orthographic view),
/// each composited over what is drawn before it. The order is per draw, not per triangle: a
/// blended mesh's triangles go in mesh order (its own overlaps may composite in the wrong order),
/// and blended meshes that interpenetrate, or whose centres' order is not their order along a
/// pixel's ray (a large mesh around a small one), composite wrongly where that order breaks.
fn camera_draws<'a>(
    visible: &VisibleEntities,
    drawables: &'a Drawables,
    (meshes, materials): (&'a Assets<Mesh>, &Assets<Material>),
    origin: &RenderOrigin,
    eye: Eye,
) -> (Vec<Draw<'a>>, Vec<Handle<Mesh>>) {
    let mut draws: Vec<(Draw, Handle<Mesh>, Option<f32>)> = visible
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
            let centre = draw.world_from_local.transform_point3(draw.mesh.aabb().center());
            let depth = materials.get(material.0).blends().then(|| match eye {
                Eye::Point(e) => centre.distance(e),
                Eye::Direction(towards) => -centre.dot(towards),
            });
            (draw, mesh.0, depth)
        })
        // A zero scale leaves nothing to draw (and no inverse transpose for normals).
        .filter(|(d, _, _)| !flattens(&d.world_from_local))
        .collect();
    // Stable: opaque draws keep their order; blended ones go last, farthest first.
    draws.sort_by(|a, b| match (a.2, b.2) {
        (None, None) => std::cmp::Ordering::Equal,
        (None, Some(_)) => std::cmp::Ordering::Less,
        (Some(_), None) => std::cmp::Ordering::Greater,
        (Some(x), Some(y)) => y.total_cmp(&x),
    });
    draws.into_iter().map(|(d, h, _)| (d, h)).unzip()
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

/// What the raster pass reads and writes, on either backend: one system parameter.
#[derive(bevy_ecs::system::SystemParam)]
#[allow(missing_debug_implementations)] // Queries and resources have no useful Debug.
pub struct RasterInputs<'w, 's> {
    cameras: RasterViews<'w, 's>,
    drawables: Drawables<'w, 's>,
    commands: Commands<'w, 's>,
    lights: LightSources<'w>,
    meshes: Res<'w, Assets<Mesh>>,
    materials: Res<'w, Assets<Material>>,
    origin: Res<'w, RenderOrigin>,
    report: ResMut<'w, FrameReport>,
}

/// One view as a backend drew it.
#[derive(Debug)]
pub struct DrawnView {
    pub film: candela_engine::image::Film,
    pub motion: Option<Vec<glam::Vec2>>,
    /// The MSAA count drawn with (the camera's, or under `--backend auto` the nearest the
    /// adapter has).
    pub samples: u32,
}

/// The raster pass's backend: the CPU rasterizer (`cpu`) or the GPU's (`gpu::GpuRaster`),
/// drawing one view at a time and counting its own work for the report.
pub trait Rasterizer {
    fn draw(
        &mut self,
        view: &View,
        draws: &[Draw],
        meshes: &[Handle<Mesh>],
        lighting: &Lighting,
    ) -> Result<DrawnView, String>;
    /// The backend's own counts for the frame, after every view.
    fn counts(&self) -> Vec<(&'static str, u64)>;
}

/// Draws every camera's visible meshes with `rasterizer` and reports the pass: one loop for
/// both backends. A failure is recorded in the report (naming the pass) and leaves that
/// camera's last film and the later cameras undrawn.
fn draw_views(inputs: &mut RasterInputs, rasterizer: &mut dyn Rasterizer, timer: PassTimer) {
    let RasterInputs { cameras, drawables, commands, lights, meshes, materials, origin, report } = inputs;
    let (mut views, mut triangles) = (0, 0);
    // Lights are gathered once; only their shadow maps differ between cameras.
    let mut lighting = lights.collect();
    for (entity, camera, global, visible, mut film, history) in cameras.iter_mut() {
        lights.with_shadows(&mut lighting, entity);
        let view = camera_view(camera, global, history, origin);
        let (draws, handles) = camera_draws(visible, drawables, (meshes, materials), origin, view.eye);
        match rasterizer.draw(&view, &draws, &handles, &lighting) {
            Ok(drawn) => {
                if drawn.samples != camera.msaa {
                    let what = format!("MSAA {}", camera.msaa);
                    let why = format!("--backend auto: the adapter lacks it; drew with MSAA {}", drawn.samples);
                    report.skip_part(PassId::Raster, &what, &why);
                }
                film.0 = drawn.film;
                if let Some(motion) = drawn.motion {
                    commands.entity(entity).insert(MotionVectors(motion));
                }
                views += 1;
                triangles += draws.iter().map(|d| d.mesh.triangles().len() as u64).sum::<u64>();
            }
            Err(e) => {
                report.failed(PassId::Raster, &e);
                break;
            }
        }
    }
    let mut counts = vec![("views", views), ("triangles", triangles)];
    counts.extend(rasterizer.counts());
    report.ran(PassId::Raster, timer.ms(), &counts);
    report.ran(PassId::Raster, 0.0, &light_counts(&lighting));
}

/// The CPU rasterizer over the frame's material table and textures, on the backend's pool.
struct CpuRasterizer<'a> {
    backend: &'a Backend,
    materials: Vec<Material>,
    textures: &'a Assets<Texture>,
    total: RasterStats,
}

impl Rasterizer for CpuRasterizer<'_> {
    fn draw(
        &mut self,
        view: &View,
        draws: &[Draw],
        _: &[Handle<Mesh>],
        lighting: &Lighting,
    ) -> Result<DrawnView, String> {
        let output = self.backend.install(|| rasterize(view, draws, &self.materials, self.textures, lighting));
        let (t, s) = (&mut self.total, output.stats);
        t.triangles_rasterized += s.triangles_rasterized;
        t.triangles_clipped += s.triangles_clipped;
        t.triangles_backface_culled += s.triangles_backface_culled;
        t.fragments += s.fragments;
        t.samples += s.samples;
        Ok(DrawnView { film: output.film, motion: output.motion, samples: view.msaa })
    }

    fn counts(&self) -> Vec<(&'static str, u64)> {
        let t = &self.total;
        vec![
            ("triangles_rasterized", t.triangles_rasterized),
            ("triangles_clipped", t.triangles_clipped),
            ("triangles_backface_culled", t.triangles_backface_culled),
            ("fragments", t.fragments),
            ("samples", t.samples),
        ]
    }
}

/// The surfaces the pass reads: materials and their textures.
type SurfaceAssets<'w> = (Res<'w, Assets<Material>>, Res<'w, Assets<Texture>>);

fn draw_raster_frames(mut inputs: RasterInputs, (materials, textures): SurfaceAssets, backend: Res<Backend>) {
    let timer = PassTimer::start();
    let materials = materials.iter().map(|(_, m)| *m).collect();
    let mut rasterizer =
        CpuRasterizer { backend: &backend, materials, textures: &textures, total: RasterStats::default() };
    draw_views(&mut inputs, &mut rasterizer, timer);
}

/// `gpu::GpuRaster` over the frame's materials, the engine's shared meshes and texture pool,
/// with its uploads.
struct GpuRasterizer<'a> {
    raster: &'a mut GpuRaster,
    gpu: &'a Arc<GpuContext>,
    meshes: (&'a Assets<Mesh>, &'a mut GpuMeshes),
    surfaces: Surfaces<'a>,
    uploads: Uploads,
    mesh_uploads: MeshUploads,
    /// Materials and texture bytes this pass uploaded to the engine's shared tables.
    materials_uploaded: u64,
    texture_bytes: u64,
}

impl Rasterizer for GpuRasterizer<'_> {
    fn draw(
        &mut self,
        view: &View,
        draws: &[Draw],
        meshes: &[Handle<Mesh>],
        lighting: &Lighting,
    ) -> Result<DrawnView, String> {
        let (assets, shared) = &mut self.meshes;
        let on_device = meshes
            .iter()
            .map(|&h| shared.get(self.gpu, assets, h, &mut self.mesh_uploads))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?;
        let pool = shared.pool_on(self.gpu, &mut self.mesh_uploads).map_err(|e| e.to_string())?;
        self.raster
            .render(view, draws, (&pool, &on_device), &self.surfaces, lighting, &mut self.uploads)
            .map_err(|e| e.to_string())
    }

    fn counts(&self) -> Vec<(&'static str, u64)> {
        let u = &self.uploads;
        vec![
            // Meshes this pass was the first to need on the device (the shadow pass shares them).
            ("meshes_uploaded", self.mesh_uploads.meshes),
            ("materials_uploaded", self.materials_uploaded),
            ("shadow_tables_reused", u.shadow_tables_reused),
            ("bytes_uploaded", u.bytes + self.mesh_uploads.bytes),
            // The vertex pool's growth, moved on the device.
            ("pool_bytes_copied_on_device", self.mesh_uploads.bytes_copied_on_device),
            ("shadow_depth_bytes_uploaded", u.shadow_depth_bytes),
            ("shadow_depth_bytes_copied_on_device", u.shadow_depth_bytes_copied),
            ("texture_bytes_uploaded", self.texture_bytes),
        ]
    }
}

/// The raster pass on wgpu: the CPU system's loop, drawn by `gpu::GpuRaster`. A lost device
/// moves the run to the CPU from the next frame.
fn draw_raster_frames_on_gpu(
    mut inputs: RasterInputs,
    (materials, textures): SurfaceAssets,
    backend: Res<Backend>,
    (meshes, mut shared_meshes): (Res<Assets<Mesh>>, ResMut<GpuMeshes>),
    (mut pool, mut table): (ResMut<GpuTextures>, ResMut<GpuMaterials>),
    mut state: Local<Option<DeviceState<GpuRaster>>>,
) {
    let timer = PassTimer::start();
    let Some(gpu) = backend.gpu() else { return };
    if let Some(Environment::Map(placed)) = &inputs.lights.lights.environment
        && placed.texture.is_none()
    {
        let why = "the map is no texture asset: it lights as ambient light of its mean radiance, the background black";
        inputs.report.skip_part(PassId::Raster, "image-based lighting", why);
    }
    let raster = match DeviceState::for_device(&mut state, gpu, GpuRaster::new) {
        Ok(raster) => raster,
        Err(e) => return inputs.report.failed(PassId::Raster, &e.to_string()),
    };
    raster.begin_frame();
    let texture_bytes = match pool.sync(gpu, &textures) {
        Ok(bytes) => bytes,
        Err(e) => return inputs.report.failed(PassId::Raster, &e.to_string()),
    };
    let (texture_pool, layout) = pool.current().expect("synced");
    let materials_uploaded = table.sync(gpu, &materials, layout);
    let all: Vec<Material> = materials.iter().map(|(_, m)| *m).collect();
    let material_table = table.buffer().expect("synced");
    let surfaces = Surfaces { materials: &all, material_table, texture_pool, texture_layout: layout };
    let mut rasterizer = GpuRasterizer {
        raster,
        gpu,
        meshes: (&meshes, &mut shared_meshes),
        surfaces,
        uploads: Uploads::default(),
        mesh_uploads: MeshUploads::default(),
        materials_uploaded,
        texture_bytes,
    };
    draw_views(&mut inputs, &mut rasterizer, timer);
}
