//! Light extraction: every light of the World in render space (see `RenderOrigin`), once per
//! frame, as the
//! backend-neutral `SceneLights` that the raster, shadow and trace passes all read. It runs in
//! the propagate pass right after transforms (lights are placed by them) and writes the resource
//! only when a light changed, so readers can rely on change detection.

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::components::{
    AreaLight, DirectionalLight, EnvironmentLight, GlobalTransform, Mesh3d, MeshMaterial, PointLight, RenderOrigin,
    SpotLight,
};
use candela_engine::frame::{FrameReport, PassId, PassTimer};
use candela_engine::image::luminance;
use candela_engine::light::{
    EmissiveTriangle, Emitter, EmitterSphere, EmitterTriangle, Environment, PlacedEnvironment, PunctualEntry,
    PunctualLight, SceneLights, mean_emission,
};
use candela_engine::material::{Material, TextureSlot};
use candela_engine::math::{flattens, mirrors, placed_winding};
use candela_engine::mesh::Mesh;
use candela_engine::scene::SceneSettings;
use candela_engine::texture::Texture;
use glam::{Mat4, Vec3};
use std::collections::HashMap;
use std::sync::Arc;

/// Relative tolerance on a sphere's three axis scales for it to count as uniformly scaled (cone
/// sampling needs a true sphere): above f32 rounding of a composed transform, far below any
/// visible stretch.
const UNIFORM_SCALE_TOLERANCE: f32 = 1e-5;

/// Every light the World holds, punctual lights and emitters in query order.
#[derive(bevy_ecs::system::SystemParam)]
#[allow(missing_debug_implementations)] // Queries and resources have no useful Debug.
pub struct LightQueries<'w, 's> {
    points: Query<'w, 's, (Entity, &'static PointLight, &'static GlobalTransform)>,
    spots: Query<'w, 's, (Entity, &'static SpotLight, &'static GlobalTransform)>,
    dirs: Query<'w, 's, (Entity, &'static DirectionalLight, &'static GlobalTransform)>,
    emitters: Query<'w, 's, (Entity, &'static Mesh3d, &'static MeshMaterial, &'static GlobalTransform)>,
    areas: Query<'w, 's, &'static AreaLight>,
    environments: Query<'w, 's, (Entity, &'static EnvironmentLight, &'static GlobalTransform)>,
    meshes: Res<'w, Assets<Mesh>>,
    materials: Res<'w, Assets<Material>>,
    textures: Res<'w, Assets<Texture>>,
    settings: Res<'w, SceneSettings>,
    origin: Res<'w, RenderOrigin>,
}

/// The mean radiance of every triangle of textured emitters, per (mesh, material) and kept
/// while neither they nor the textures change: a quadrature of up to a thousand lookups a
/// triangle (`mean_emission`) is not redone every frame.
#[derive(Debug, Default)]
pub struct EmissionMeans {
    /// (mesh index, material index) → the means and what they were computed from.
    means: HashMap<(usize, usize), TriangleMeans>,
}

/// The mesh's and the material's change ticks and the textures' (`Assets::change_tick`), and
/// the mean radiance of each triangle then.
#[derive(Debug)]
struct TriangleMeans {
    version: (u64, u64, u64),
    means: Arc<Vec<Vec3>>,
}

pub fn extract_lights(
    queries: LightQueries,
    mut means: Local<EmissionMeans>,
    mut lights: ResMut<SceneLights>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let changed = lights.set_if_neq(queries.extract(&mut means));
    let mut counts = vec![
        ("punctual_lights", lights.punctual.len() as u64),
        ("emitters", lights.emitters.len() as u64),
        ("lights_changed", changed as u64),
    ];
    if let Some(Environment::Map(placed)) = &lights.environment {
        // The map's power: the luminance of ∫ Le dω over the sphere (W·m⁻², as mW·m⁻²: the
        // counts are integers), and its size.
        let power = 4.0 * std::f64::consts::PI * luminance(placed.map.mean_radiance()) as f64;
        let texture = placed.map.texture();
        counts.push(("environment_power_mw_per_m2", (power * 1e3).round() as u64));
        counts.push(("environment_texels", texture.width() as u64 * texture.height() as u64));
    }
    report.ran(PassId::Propagate, timer.ms(), &counts);
}

impl LightQueries<'_, '_> {
    fn extract(&self, cache: &mut EmissionMeans) -> SceneLights {
        let mut punctual = Vec::new();
        let placed = |g: &GlobalTransform| self.origin.relative(g);
        for (entity, l, g) in &self.points {
            punctual.push(PunctualEntry {
                entity,
                light: PunctualLight::from_point(l, &placed(g)),
                outer_angle: 0.0,
                shadows: l.shadows,
                environment_sun: false,
            });
        }
        for (entity, l, g) in &self.spots {
            let light = PunctualLight::from_spot(l, &placed(g));
            punctual.push(PunctualEntry {
                entity,
                light,
                outer_angle: l.outer_angle,
                shadows: l.shadows,
                environment_sun: false,
            });
        }
        for (entity, l, g) in &self.dirs {
            let light = PunctualLight::from_directional(l, &placed(g));
            punctual.push(PunctualEntry {
                entity,
                light,
                outer_angle: 0.0,
                shadows: l.shadows,
                environment_sun: false,
            });
        }
        let emitters = self
            .emitters
            .iter()
            .filter_map(|(entity, mesh, material, global)| {
                let handle = material.0;
                let material = self.materials.get(handle);
                let shadows = self.areas.get(entity).is_ok_and(|a| a.shadows);
                let m = placed(global);
                // A flattened emitter has no area to shine from (and is drawn by no pass).
                if !material.is_emissive() || flattens(&m) {
                    return None;
                }
                let means = material.textures.get(TextureSlot::Emission).is_some().then(|| {
                    let key = (mesh.0.index(), handle.index());
                    let version = (
                        self.meshes.changed_at(mesh.0),
                        self.materials.changed_at(handle),
                        self.textures.change_tick(),
                    );
                    match cache.means.get(&key) {
                        Some(t) if t.version == version => t.means.clone(),
                        _ => {
                            let means = Arc::new(triangle_means(self.meshes.get(mesh.0), material, &self.textures));
                            cache.means.insert(key, TriangleMeans { version, means: means.clone() });
                            means
                        }
                    }
                });
                Some(emitter(
                    entity,
                    self.meshes.get(mesh.0),
                    material,
                    means.as_deref().map(Vec::as_slice),
                    m,
                    shadows,
                ))
            })
            .collect();
        let environment = environment(&self.environments);
        punctual.extend(environment_sun(&self.environments, environment.as_ref()));
        SceneLights { punctual, emitters, environment, ambient: self.settings.ambient }
    }
}

/// The scene's environment: its first map in spawn order, placed by its entity's rotation (the
/// scene loader refuses a map beside any other environment); else the sum of the constants.
fn environment(environments: &Query<(Entity, &EnvironmentLight, &GlobalTransform)>) -> Option<Environment> {
    let mut lights: Vec<_> = environments.iter().collect();
    lights.sort_by_key(|(e, ..)| e.index_u32());
    if let Some((_, light, placed)) = lights.iter().find(|(_, l, _)| l.map.is_some()) {
        let map = light.map.clone().expect("found by its map");
        let world_from_map = glam::Quat::from_mat3(&orthonormal(placed.linear())) * light.map_rotation;
        let image_based = light.image_based;
        return Some(Environment::Map(PlacedEnvironment { map, world_from_map, texture: light.texture, image_based }));
    }
    lights.iter().map(|(_, l, _)| l.radiance).reduce(|a, b| a + b).map(Environment::Constant)
}

/// The map's sun as a shadowed directional light in the world (`image_based::sun`), placed by
/// the map's entity, when the map has a clear one and its settings take it out.
fn environment_sun(
    environments: &Query<(Entity, &EnvironmentLight, &GlobalTransform)>,
    environment: Option<&Environment>,
) -> Option<PunctualEntry> {
    let Some(Environment::Map(placed)) = environment else { return None };
    let sun = placed.image_based.sun_of(&placed.map)?;
    let entity = environments.iter().find(|(_, l, _)| l.map.as_ref().is_some_and(|m| Arc::ptr_eq(m, &placed.map)))?.0;
    let light =
        PunctualLight::Directional { direction: -(placed.world_from_map * sun.direction), irradiance: sun.irradiance };
    Some(PunctualEntry { entity, light, outer_angle: 0.0, shadows: true, environment_sun: true })
}

/// The rotation part of a placement's linear map (its columns normalised: a scaled entity
/// turns the map all the same).
fn orthonormal(m: glam::Mat3) -> glam::Mat3 {
    glam::Mat3::from_cols(m.x_axis.normalize(), m.y_axis.normalize(), m.z_axis.normalize())
}

/// The mean radiance of each triangle of `mesh` under `material`'s textured emission.
fn triangle_means(mesh: &Mesh, material: &Material, textures: &Assets<Texture>) -> Vec<Vec3> {
    let uvs = |tri: &[u32; 3]| tri.map(|i| mesh.uv_pair(i as usize));
    mesh.triangles().iter().map(|tri| mean_emission(material, textures, uvs(tri))).collect()
}

/// An emissive mesh placed by `world_from_local`: its emitting triangles, and its sphere if the
/// mesh is an exact one. `means` holds each triangle's mean radiance for textured emission.
fn emitter(
    entity: Entity,
    mesh: &Mesh,
    material: &Material,
    means: Option<&[Vec3]>,
    world_from_local: Mat4,
    shadows: bool,
) -> Emitter {
    let m = world_from_local;
    let mirrored = mirrors(&m);
    let triangles = mesh
        .triangles()
        .iter()
        .enumerate()
        .filter_map(|(index, &tri)| {
            // The emitting side follows the winding, which a mirror turns around.
            let corners = placed_winding(tri, mirrored);
            let vertices = corners.map(|i| m.transform_point3(mesh.positions()[i as usize]));
            let radiance = means.map_or(material.emission, |means| means[index]);
            // A textured triangle whose mean is black (glTF's emissive maps are mostly black)
            // lights nothing: the rasterizer would integrate zero and the tracers would select
            // it with probability zero, so it is no light at all (a BSDF ray that hits it still
            // reads its emission, with MIS weight 1 as for any unsampled emitter).
            if radiance == Vec3::ZERO {
                return None;
            }
            let triangle = EmissiveTriangle::new(vertices, radiance, material.two_sided)?;
            let uvs = means.map(|_| corners.map(|i| mesh.uv_pair(i as usize)));
            Some(EmitterTriangle { index: index as u32, triangle, uvs })
        })
        .collect();
    let sphere = mesh.analytic_sphere().map(|sphere| {
        if means.is_some() {
            return EmitterSphere::Unsampled;
        }
        let scales =
            Vec3::new(m.x_axis.truncate().length(), m.y_axis.truncate().length(), m.z_axis.truncate().length());
        if (scales.max_element() - scales.min_element()).abs() <= UNIFORM_SCALE_TOLERANCE * scales.max_element() {
            EmitterSphere::Sphere {
                center: m.transform_point3(sphere.center),
                radius: sphere.radius * scales.x,
                radiance: material.emission,
            }
        } else {
            EmitterSphere::Unsampled
        }
    });
    Emitter { entity, world_from_local, two_sided: material.two_sided, shadows, triangles, sphere }
}
