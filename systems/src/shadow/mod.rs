//! The `shadow` pass: a depth map per shadow-casting light that sees a caster — a perspective
//! map for spot lights, a cube map (six faces) for point lights and area lights, and cascades
//! fitted to every camera for directional lights — left in `candela_engine::shadow::ShadowMaps`
//! for the passes that shade, whose lookups (`candela_engine::shadow`'s filters) answer "how lit
//! is this point".
//!
//! `fit` fits views to lights and cameras; `cpu` renders the depth, or on wgpu `gpu` does (the
//! rest of the pass is the same code on both). Casters are culled per map against its
//! frustum with the cull pass's math (`Frustum`); a light whose maps see no caster at all is
//! skipped, and the report says which and why.

pub mod cpu;
pub mod fit;
pub mod gpu;
pub mod overrides;

use std::hash::{Hash, Hasher};
use std::sync::Arc;

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::backend::{Backend, BackendKind, DeviceState};
use candela_engine::components::{
    Camera, Fov, GlobalTransform, Mesh3d, MeshMaterial, Name, NotShadowCaster, Projection, RenderOrigin, ShadowFilter,
    ShadowSettings, Transform, WorldAabb, entity_label,
};
use candela_engine::frame::{FrameReport, PassId, PassInfo, PassTimer, RenderMode, SceneFeatures};
use candela_engine::light::{PunctualLight, SceneLights};
use candela_engine::material::Material;
use candela_engine::material::gpu::GpuMaterials;
use candela_engine::math::{Aabb, Frustum, flattens};
use candela_engine::mesh::Mesh;
use candela_engine::mesh::gpu::{GpuMeshes, MeshUploads};
use candela_engine::shadow::{DepthMap, LightShadow, MapKey, MapLayout, ShadowMaps, ShadowView};
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::GpuTextures;
use candela_engine::{Engine, Plugin};
use glam::{Mat4, Vec3};

pub use self::cpu::render_depth;
use self::fit::{CameraFrustum, cascade_splits, cascade_view, cube_views, shadow_distance, spot_view};
pub use self::overrides::ShadowLights;

#[derive(Debug, Clone, Copy, Default)]
pub struct ShadowPlugin;

impl Plugin for ShadowPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.world_mut().init_resource::<ShadowMaps>();
        engine.add_pass(PassInfo::cpu_and_wgpu(PassId::Shadow, shadow_needed), render_shadow_maps);
        engine.add_pass_on(PassId::Shadow, BackendKind::Wgpu, render_shadow_maps_on_gpu);
    }
}

fn shadow_needed(world: &World) -> Result<(), String> {
    let features = world.resource::<SceneFeatures>();
    if features.shadow_casting_lights == 0 {
        Err("no light casts shadows".into())
    } else if features.cameras == 0 {
        Err("the scene has no camera".into())
    } else if !RenderMode::rasterizes(world.get_resource::<RenderMode>()) {
        Err("--mode trace: nothing is rasterized".into())
    } else {
        Ok(())
    }
}

/// A hash of everything a set of maps depends on, floats by their bits. (Change detection
/// cannot see all of it: a cascade depends on the camera and on every mesh's bounds.)
fn signature(parts: impl Hash) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    parts.hash(&mut h);
    h.finish()
}

fn matrix_bits(m: &Mat4) -> [u32; 16] {
    m.to_cols_array().map(f32::to_bits)
}

fn vec3_bits(v: Vec3) -> [u32; 3] {
    v.to_array().map(f32::to_bits)
}

/// The camera projection's kind and parameters, floats by their bits.
fn projection_bits(p: &Projection) -> (u8, u32, u32, u32) {
    match *p {
        Projection::Perspective { fov: Fov::Vertical(a), near, far } => (0, a.to_bits(), near.to_bits(), far.to_bits()),
        Projection::Perspective { fov: Fov::Horizontal(a), near, far } => {
            (1, a.to_bits(), near.to_bits(), far.to_bits())
        }
        Projection::Orthographic { height, near, far } => (2, height.to_bits(), near.to_bits(), far.to_bits()),
    }
}

/// Every field of the settings, floats by their bits.
fn settings_bits(s: &ShadowSettings) -> impl Hash {
    let filter = match s.filter {
        ShadowFilter::Hard => (0, 0, 0),
        ShadowFilter::Pcf { taps, radius } => (1, taps, radius.to_bits()),
        ShadowFilter::Pcss { light_size, taps } => (2, taps, light_size.map_or(u32::MAX, f32::to_bits)),
    };
    let b = s.bias;
    let c = s.cascades;
    (
        s.resolution,
        filter,
        [b.constant, b.slope, b.normal].map(f32::to_bits),
        (c.count, c.split_lambda.to_bits(), c.max_distance.map(f32::to_bits), c.blend.to_bits()),
    )
}

/// Renders one map's depth: `cpu::render_depth`, or the GPU's (`None` where it failed; the
/// failure is reported by the system that owns the GPU state).
/// A mesh instance that casts shadows.
#[derive(Clone, Copy, Debug)]
pub struct Caster<'a> {
    pub mesh: &'a Mesh,
    /// The mesh's asset index (the GPU twin keeps meshes uploaded by it).
    pub mesh_id: usize,
    pub world_from_local: Mat4,
    /// The caster's material where it has an alpha cut-out (its cuts cast no shadow), with
    /// its asset index (the GPU's material table's) and the textures it reads.
    pub cutout: Option<CasterCutout<'a>>,
}

/// A caster's cut-out: what the depth pass's alpha test reads.
#[derive(Clone, Copy, Debug)]
pub struct CasterCutout<'a> {
    pub material: &'a Material,
    pub material_id: usize,
    pub textures: &'a Assets<Texture>,
}

type DepthRenderer<'a> = dyn FnMut(ShadowView, &[Caster]) -> Option<DepthMap> + Send + 'a;

/// The cut-out of a caster with material `material`, if its material has one.
fn caster_cutout<'a>(
    material: Option<&MeshMaterial>,
    materials: &'a Assets<Material>,
    textures: &'a Assets<Texture>,
) -> Option<CasterCutout<'a>> {
    let handle = material?.0;
    let material = materials.get(handle);
    material.has_cutout().then_some(CasterCutout { material, material_id: handle.index(), textures })
}

/// A shadow caster of the frame: its entity, its caster record, its world bounds.
struct CasterEntry<'a> {
    entity: Entity,
    caster: Caster<'a>,
    bounds: Aabb,
}

/// Every shadow caster of the frame, in spawn order.
struct CasterSet<'a, 'r> {
    list: Vec<CasterEntry<'a>>,
    bounds: Aabb,
    /// Of every caster's entity, mesh asset and transform, and what its cut-out reads.
    signature: u64,
    depth: std::sync::Mutex<&'r mut DepthRenderer<'r>>,
}

impl CasterSet<'_, '_> {
    /// The casters whose bounds reach into `view` and in front of `emitter`'s plane, except the
    /// emitter itself.
    fn in_view(&self, view: &ShadowView, emitter: Option<&Emitter>) -> Vec<Caster<'_>> {
        let frustum = Frustum::from_clip_from_world(&view.clip_from_world());
        self.list
            .iter()
            .filter(|c| {
                frustum.intersects_aabb(&c.bounds) && emitter.is_none_or(|em| em.may_shadow(c.entity, &c.bounds))
            })
            .map(|c| c.caster)
            .collect()
    }

    /// Renders `view` if any caster is in it.
    fn render(&self, view: ShadowView, emitter: Option<&Emitter>, stats: &mut ShadowStats) -> Option<DepthMap> {
        let casters = self.in_view(&view, emitter);
        if casters.is_empty() {
            stats.empty_maps += 1;
            return None;
        }
        let mut depth = self.depth.lock().unwrap_or_else(|p| p.into_inner());
        let map = depth(view, &casters)?;
        stats.maps += 1;
        stats.texels += map.texels();
        stats.triangles += map.triangles;
        Some(map)
    }
}

/// An area light as the caster filter sees it.
struct Emitter {
    entity: Entity,
    /// A one-sided flat emitter lights only the half-space in front of it, and a blocker of that
    /// light lies between it and the receiver — in front too. Casters wholly behind the plane
    /// (the ceiling a light is mounted under) never shadow it.
    front: Option<(Vec3, Vec3)>,
}

impl Emitter {
    fn may_shadow(&self, caster: Entity, bounds: &Aabb) -> bool {
        caster != self.entity
            && self.front.is_none_or(|(point, normal)| bounds.corners().iter().any(|c| (*c - point).dot(normal) > 0.0))
    }
}

#[derive(Default)]
struct ShadowStats {
    maps: u64,
    empty_maps: u64,
    texels: u64,
    triangles: u64,
    lights: u64,
    reused: u64,
}

/// A shadowed light's own settings, name and placement (its settings' lengths are in the frame
/// it is placed in).
type ShadowedLights<'w, 's> = Query<
    'w,
    's,
    (
        Option<&'static ShadowSettings>,
        Option<&'static Name>,
        Option<&'static GlobalTransform>,
        Option<&'static Transform>,
    ),
>;

/// A shadow caster as the pass queries it: entity, mesh, placement, bounds and material.
type CasterItem =
    (Entity, &'static Mesh3d, &'static GlobalTransform, &'static WorldAabb, Option<&'static MeshMaterial>);

/// What the shadow pass reads and writes, on either backend.
#[derive(bevy_ecs::system::SystemParam)]
#[allow(missing_debug_implementations)] // Queries and resources have no useful Debug.
struct ShadowInputs<'w, 's> {
    lights: Res<'w, SceneLights>,
    shadowed: ShadowedLights<'w, 's>,
    cameras: Query<'w, 's, (Entity, &'static Camera, &'static GlobalTransform)>,
    casters: Query<'w, 's, CasterItem, Without<NotShadowCaster>>,
    scene_meshes: Query<'w, 's, &'static WorldAabb, With<Mesh3d>>,
    meshes: Res<'w, Assets<Mesh>>,
    materials: Res<'w, Assets<Material>>,
    textures: Res<'w, Assets<Texture>>,
    backend: Res<'w, Backend>,
    origin: Res<'w, RenderOrigin>,
    maps: ResMut<'w, ShadowMaps>,
    report: ResMut<'w, FrameReport>,
}

fn render_shadow_maps(mut inputs: ShadowInputs) {
    make_shadow_maps(&mut inputs, &mut |view, casters| Some(render_depth(view, casters)));
}

/// The shadow pass on wgpu: the same maps, their depth rendered by `gpu::GpuShadows`. A
/// failure is recorded in the report (naming the pass) and leaves that map out.
fn render_shadow_maps_on_gpu(
    mut inputs: ShadowInputs,
    (meshes, mut shared): (Res<Assets<Mesh>>, ResMut<GpuMeshes>),
    (mut pool, mut table): (ResMut<GpuTextures>, ResMut<GpuMaterials>),
    mut state: Local<Option<DeviceState<gpu::GpuShadows>>>,
) {
    let Some(device) = inputs.backend.gpu().cloned() else { return };
    let shadows = match DeviceState::for_device(&mut state, &device, gpu::GpuShadows::new) {
        Ok(shadows) => shadows,
        Err(e) => return inputs.report.failed(PassId::Shadow, &e.to_string()),
    };
    // Cut-out casters read the engine's material table and texture pool (the raster and trace
    // passes' too): brought up to date here only when a caster has a cut-out.
    let cutouts = inputs.casters.iter().any(|c| caster_cutout(c.4, &inputs.materials, &inputs.textures).is_some());
    let mut texture_bytes = 0;
    if cutouts {
        match pool.sync(&device, &inputs.textures) {
            Ok(bytes) => texture_bytes = bytes,
            Err(e) => return inputs.report.failed(PassId::Shadow, &e.to_string()),
        }
        let (_, layout) = pool.current().expect("synced");
        table.sync(&device, &inputs.materials, layout);
    }
    let surfaces = pool
        .current()
        .zip(table.buffer())
        .filter(|_| cutouts)
        .map(|((texture_pool, _), material_table)| gpu::CasterSurfaces { material_table, texture_pool });
    let mut errors = Vec::new();
    let mut uploads = MeshUploads::default();
    make_shadow_maps(&mut inputs, &mut |view, casters| {
        // The casters' meshes in the engine's vertex pool (the raster and trace passes bind it).
        let on_device: Result<Vec<_>, _> = casters
            .iter()
            .map(|c| {
                let handle = meshes.handle_at(c.mesh_id).expect("casters name meshes of the scene");
                shared.get(&device, &meshes, handle, &mut uploads)
            })
            .collect();
        on_device
            .and_then(|slices| Ok((shared.pool_on(&device, &mut uploads)?, slices)))
            .and_then(|(pool, slices)| shadows.render_depth_of(view, casters, (&pool, &slices), surfaces))
            .map_err(|e| errors.push(e.to_string()))
            .ok()
    });
    let counts = [
        ("meshes_uploaded", uploads.meshes),
        ("bytes_uploaded", uploads.bytes),
        ("pool_bytes_copied_on_device", uploads.bytes_copied_on_device),
        ("texture_bytes_uploaded", texture_bytes),
    ];
    inputs.report.ran(PassId::Shadow, 0.0, &counts);
    if let Some(first) = errors.first() {
        inputs.report.failed(PassId::Shadow, first);
    }
}

fn make_shadow_maps(inputs: &mut ShadowInputs, depth: &mut DepthRenderer) {
    let ShadowInputs {
        lights,
        shadowed,
        cameras,
        casters,
        scene_meshes,
        meshes,
        materials,
        textures,
        backend,
        origin,
        maps,
        report,
    } = inputs;
    let timer = PassTimer::start();
    // Maps are rendered in render space; the caster matrices in the signature are too, so a
    // moved origin renders them again.
    let mut list: Vec<_> = casters
        .iter()
        .map(|(entity, m, g, b, material)| {
            let cutout = caster_cutout(material, materials, textures);
            let caster =
                Caster { mesh: meshes.get(m.0), mesh_id: m.0.index(), world_from_local: origin.relative(g), cutout };
            CasterEntry { entity, caster, bounds: origin.aabb(b) }
        })
        .filter(|c| !flattens(&c.caster.world_from_local)) // As in the raster pass: a flattened entity is not drawn.
        .collect();
    list.sort_by_key(|c| c.entity);
    // A cut-out's shadow changes with its material and textures too.
    let cutout_ticks =
        list.iter().any(|c| c.caster.cutout.is_some()).then(|| (materials.change_tick(), textures.change_tick()));
    let casters_signature = signature((
        list.iter()
            .map(|c| {
                let cutout = c.caster.cutout.map(|k| k.material_id);
                (c.entity.to_bits(), c.caster.mesh_id, matrix_bits(&c.caster.world_from_local), cutout)
            })
            .collect::<Vec<_>>(),
        cutout_ticks,
    ));
    let bounds = list.iter().fold(Aabb::EMPTY, |acc, c| acc.union(c.bounds));
    let set = CasterSet { list, bounds, signature: casters_signature, depth: std::sync::Mutex::new(depth) };
    let scene_bounds = scene_meshes.iter().fold(Aabb::EMPTY, |acc, b| acc.union(origin.aabb(b)));
    let mut skipped: Vec<(String, String)> = Vec::new();
    // Where the maps live is part of what they are: a backend reuses only its own.
    let residency = backend.gpu().map_or(0, |gpu| Arc::as_ptr(gpu) as usize);
    let mut frame = MapsOfFrame {
        previous: maps.begin_frame(),
        maps,
        stats: ShadowStats::default(),
        casters: signature((set.signature, residency)),
    };
    // A light's settings with their lengths (a PCSS light size, a cascade reach) brought from
    // the frame the light is placed in — its parent's: an area light's own scale sizes its
    // mesh, not its settings — to the world, and its name.
    let settings_and_name = |entity: Entity| {
        let (settings, name, global, local) = shadowed.get(entity).unwrap_or((None, None, None, None));
        let own = local.map_or(1.0, Transform::length_scale);
        let placed = global.map_or(1.0, GlobalTransform::length_scale);
        let scale = if own > 0.0 { placed / own } else { 0.0 };
        (in_world_lengths(settings.copied().unwrap_or_default(), scale), name)
    };
    let punctual = || lights.punctual.iter().filter(|p| p.shadows);

    backend.install(|| {
        // Positional lights first (point, spot, area), then directional: the report lists
        // skipped lights in this order.
        for entry in punctual() {
            let entity = entry.entity;
            let (settings, name) = settings_and_name(entity);
            let made = match entry.light {
                PunctualLight::Point { position, .. } => {
                    let parts = (b"point", vec3_bits(position), settings_bits(&settings));
                    frame.keep_or_make((entity, None), signature(parts), |stats| {
                        let faces = cube_views(position, &set.bounds, settings.resolution)
                            .map(|view| set.render(view, None, stats));
                        positional(MapLayout::Cube { position, faces: Box::new(faces) }, &settings)
                    })
                }
                PunctualLight::Spot { position, direction, .. } => {
                    let outer = entry.outer_angle;
                    let parts =
                        (b"spot", vec3_bits(position), vec3_bits(direction), outer.to_bits(), settings_bits(&settings));
                    frame.keep_or_make((entity, None), signature(parts), |stats| {
                        let view = spot_view(position, direction, outer, &set.bounds, settings.resolution);
                        positional(MapLayout::Spot { position, map: set.render(view, None, stats) }, &settings)
                    })
                }
                PunctualLight::Directional { .. } => continue,
            };
            count(made, name, entity, &mut frame.stats, &mut skipped);
        }
        for emitter in lights.emitters.iter().filter(|e| e.shadows) {
            let entity = emitter.entity;
            let (mut settings, name) = settings_and_name(entity);
            let vertices: Vec<[Vec3; 3]> = emitter.emissive_triangles().map(|t| t.vertices).collect();
            let parts = (
                b"area",
                vertices.iter().map(|v| v.map(vec3_bits)).collect::<Vec<_>>(),
                emitter.two_sided,
                settings_bits(&settings),
            );
            let made = frame.keep_or_make((entity, None), signature(parts), |stats| {
                let shape = EmitterShape::of(&vertices, &emitter.world_from_local);
                let caster_filter = Emitter { entity, front: shape.plane.filter(|_| !emitter.two_sided) };
                if let ShadowFilter::Pcss { light_size, taps } = settings.filter {
                    // The disk of the same area: 2·√(A/π).
                    let size = light_size.unwrap_or(2.0 * (shape.area / std::f32::consts::PI).sqrt());
                    settings.filter = ShadowFilter::Pcss { light_size: Some(size), taps };
                }
                let faces = cube_views(shape.centroid, &set.bounds, settings.resolution)
                    .map(|view| set.render(view, Some(&caster_filter), stats));
                positional(MapLayout::Cube { position: shape.centroid, faces: Box::new(faces) }, &settings)
            });
            count(made, name, entity, &mut frame.stats, &mut skipped);
        }
        for entry in punctual() {
            let PunctualLight::Directional { direction, .. } = entry.light else { continue };
            let entity = entry.entity;
            let (settings, name) = settings_and_name(entity);
            let light_size = match settings.filter {
                ShadowFilter::Pcss { light_size, .. } => (0.5 * light_size.unwrap_or(0.0).to_radians()).tan(),
                _ => 0.0,
            };
            let mut any = false;
            for (camera_entity, camera, camera_global) in cameras.iter() {
                let world_from_view = origin.relative(camera_global);
                let parts = (
                    b"directional",
                    vec3_bits(direction),
                    settings_bits(&settings),
                    projection_bits(&camera.projection),
                    matrix_bits(&world_from_view),
                    (camera.width, camera.height),
                    (vec3_bits(scene_bounds.min), vec3_bits(scene_bounds.max)),
                );
                any |= frame.keep_or_make((entity, Some(camera_entity)), signature(parts), |stats| {
                    let frustum = CameraFrustum::new(camera, &world_from_view);
                    let c = settings.cascades;
                    let far = shadow_distance(&frustum, &c, &scene_bounds);
                    let splits = cascade_splits(frustum.near, far, c.count, c.split_lambda);
                    let cascade_maps: Vec<Option<DepthMap>> = splits
                        .windows(2)
                        .map(|w| {
                            let view =
                                cascade_view(&frustum, w[0], w[1], direction, &set.bounds, settings.resolution, origin);
                            set.render(view, None, stats)
                        })
                        .collect();
                    if cascade_maps.iter().all(Option::is_none) {
                        return None;
                    }
                    let layout = MapLayout::Cascades {
                        direction,
                        eye: frustum.eye,
                        forward: frustum.forward,
                        splits,
                        maps: cascade_maps,
                        blend: c.blend,
                    };
                    Some(LightShadow::new(layout, settings.filter, settings.bias, light_size))
                });
            }
            if any {
                frame.stats.lights += 1;
            } else {
                skipped.push((entity_label("light", name, entity), "no shadow caster in any cascade".into()));
            }
        }
    });
    let stats = frame.stats;

    report.ran(
        PassId::Shadow,
        timer.ms(),
        &[
            ("lights", stats.lights),
            ("lights_reused", stats.reused),
            ("maps", stats.maps),
            ("maps_without_casters", stats.empty_maps),
            ("texels", stats.texels),
            ("triangles", stats.triangles),
        ],
    );
    for (what, reason) in skipped {
        report.skip_part(PassId::Shadow, &what, &reason);
    }
}

/// This frame's maps as they are made, next to last frame's.
struct MapsOfFrame<'a> {
    previous: ShadowMaps,
    maps: &'a mut ShadowMaps,
    stats: ShadowStats,
    /// Of the caster set and of where maps live (host memory or which device), part of every
    /// map's signature.
    casters: u64,
}

impl MapsOfFrame<'_> {
    /// Reuses last frame's maps for `key` if nothing they depend on (`parts`, a signature of
    /// the light and its settings, and the casters)
    /// changed, else makes them; false when there are none (no caster in view).
    fn keep_or_make(
        &mut self,
        key: MapKey,
        parts: u64,
        make: impl FnOnce(&mut ShadowStats) -> Option<LightShadow>,
    ) -> bool {
        let sig = signature((self.casters, parts));
        if let Some(old) = self.previous.unchanged(key, sig) {
            self.stats.reused += 1;
            self.maps.insert(key, sig, old);
            return true;
        }
        match make(&mut self.stats) {
            Some(shadow) => {
                self.maps.insert(key, sig, Arc::new(shadow));
                true
            }
            None => false,
        }
    }
}

/// `settings` with its lengths (given in the frame the light is placed in) times that frame's
/// scale: under a root scaled by 10⁻⁴ a bulb's PCSS size and a sun's shadow reach shrink with
/// the scene, so its shadows look the same.
fn in_world_lengths(mut settings: ShadowSettings, length_scale: f32) -> ShadowSettings {
    if let ShadowFilter::Pcss { light_size: Some(size), taps } = settings.filter {
        settings.filter = ShadowFilter::Pcss { light_size: Some(size * length_scale), taps };
    }
    settings.cascades.max_distance = settings.cascades.max_distance.map(|d| d * length_scale);
    settings
}

/// A positional light's maps, unless none of them sees a caster.
fn positional(layout: MapLayout, settings: &ShadowSettings) -> Option<LightShadow> {
    layout.maps().next()?;
    let light_size = match settings.filter {
        ShadowFilter::Pcss { light_size, .. } => light_size.unwrap_or(0.0),
        _ => 0.0,
    };
    Some(LightShadow::new(layout, settings.filter, settings.bias, light_size))
}

/// Counts a light that has maps, or lists it as skipped.
fn count(
    made: bool,
    name: Option<&Name>,
    entity: Entity,
    stats: &mut ShadowStats,
    skipped: &mut Vec<(String, String)>,
) {
    if made {
        stats.lights += 1;
    } else {
        skipped.push((entity_label("light", name, entity), "no shadow caster in its frustum".into()));
    }
}

/// An emissive mesh's shape in world space.
struct EmitterShape {
    /// Area-weighted centroid.
    centroid: Vec3,
    area: f32,
    /// (point, unit normal on the emitting side) if the mesh is flat.
    plane: Option<(Vec3, Vec3)>,
}

impl EmitterShape {
    /// Of the emitting triangles' world-space vertices; the mesh origin when they have no area.
    fn of(triangles: &[[Vec3; 3]], world_from_local: &Mat4) -> EmitterShape {
        let (mut sum, mut area, mut normal) = (Vec3::ZERO, 0.0, Vec3::ZERO);
        for v in triangles {
            let n = 0.5 * (v[1] - v[0]).cross(v[2] - v[0]);
            sum += n.length() * (v[0] + v[1] + v[2]) / 3.0;
            area += n.length();
            normal += n;
        }
        let centroid = if area > 0.0 { sum / area } else { world_from_local.transform_point3(Vec3::ZERO) };
        // Flat when the summed vector area is the total area (to 1e-4: rounding of the sums).
        let flat = area > 0.0 && normal.length() >= area * (1.0 - 1e-4);
        EmitterShape { centroid, area, plane: flat.then(|| (centroid, normal.normalize())) }
    }
}
