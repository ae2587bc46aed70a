//! The tracer's edge with the ECS: the prepare pass reads the World (mesh entities, assets, the
//! frame's `SceneLights`) and extracts a `TraceScene` — per-mesh BVHs built once per mesh asset
//! and cached, instances, a top-level BVH, materials and the light table — only when change
//! detection says something it is made of changed. Past this file nothing knows about the World.

use std::collections::HashMap;
use std::sync::Arc;

use bevy_ecs::prelude::*;
use candela_engine::assets::{Assets, Handle};
use candela_engine::backend::Backend;
use candela_engine::components::{GlobalTransform, Mesh3d, MeshMaterial, NotShadowCaster, RenderOrigin};
use candela_engine::frame::{BvhBuild, FrameReport, PassId, PassTimer};
use candela_engine::light::{Emitter, EmitterSphere, Environment, SceneLights};
use candela_engine::material::Material;
use candela_engine::math::flattens;
use candela_engine::mesh::Mesh;
use candela_engine::texture::Texture;
use glam::Mat4;

use super::lights::{EmissionTexture, Light, LightSet};
use super::scene::{Instance, TraceMesh, TraceScene, top_level};

/// Per-asset BLAS cache: meshes are immutable once loaded, so each is built once.
#[derive(Resource, Debug, Default)]
pub struct BlasCache {
    pub meshes: HashMap<(usize, BvhBuild), Arc<TraceMesh>>,
    pub built_last_frame: usize,
}

/// A mesh entity as the tracer extracts it.
#[derive(Clone, Copy, Debug)]
pub struct Drawable {
    pub entity: Entity,
    pub mesh: Handle<Mesh>,
    pub material: Handle<Material>,
    pub world_from_local: Mat4,
    /// False with `NotShadowCaster`: shadow rays pass it.
    pub casts_shadows: bool,
}

/// What a traced scene is extracted from: the mesh entities in spawn order (their indices are
/// the instance indices, and with them every random key), the assets, and the frame's lights.
#[derive(Debug)]
pub struct SceneInputs<'a> {
    pub drawables: Vec<Drawable>,
    pub meshes: &'a Assets<Mesh>,
    pub materials: &'a Assets<Material>,
    pub textures: &'a Assets<Texture>,
    pub lights: &'a SceneLights,
}

impl TraceScene {
    pub fn extract(inputs: &SceneInputs, cache: &mut BlasCache, method: BvhBuild) -> TraceScene {
        cache.built_last_frame = 0;
        let mut instances = Vec::with_capacity(inputs.drawables.len());
        for d in &inputs.drawables {
            let key = (d.mesh.index(), method);
            let tick = inputs.meshes.changed_at(d.mesh);
            // A mesh asset that changed since its BVH was built is built again.
            let cached = cache.meshes.get(&key).filter(|m| m.source.is_some_and(|(_, t)| t == tick));
            let trace_mesh = match cached {
                Some(m) => m.clone(),
                None => {
                    cache.built_last_frame += 1;
                    let built =
                        Arc::new(TraceMesh::new(inputs.meshes.get(d.mesh), method).from_asset(d.mesh.index(), tick));
                    cache.meshes.insert(key, built.clone());
                    built
                }
            };
            let instance = Instance::new(trace_mesh, d.world_from_local, d.material.index() as u32);
            instances.push(Instance { casts_shadows: d.casts_shadows, ..instance });
        }
        let (tlas, bounds) = top_level(&instances);
        let materials: Vec<Material> = inputs.materials.iter().map(|(_, m)| *m).collect();

        // Emitters in instance order (spawn order), each triangle (or sphere) one light, then
        // the punctual lights, then the environment: the order of the light table.
        let instance_of: HashMap<Entity, u32> =
            inputs.drawables.iter().enumerate().map(|(i, d)| (d.entity, i as u32)).collect();
        let mut emitting: Vec<(u32, &Emitter)> =
            inputs.lights.emitters.iter().filter_map(|e| Some((*instance_of.get(&e.entity)?, e))).collect();
        emitting.sort_by_key(|(index, _)| *index);
        let mut lights = Vec::new();
        let mut emitters = HashMap::new();
        for (index, emitter) in emitting {
            match emitter.sphere {
                Some(EmitterSphere::Sphere { center, radius, radiance }) => {
                    emitters.insert((index, 0), lights.len() as u32);
                    lights.push(Light::Sphere { center, radius, radiance });
                }
                // A stretched or textured emissive sphere is still hit by BSDF rays (with
                // pdf_light = 0, so MIS gives them full weight), but it is not cone sampled.
                Some(EmitterSphere::Unsampled) => {}
                None => {
                    let material = instances[index as usize].material;
                    for t in &emitter.triangles {
                        emitters.insert((index, t.index), lights.len() as u32);
                        let texture = t.uvs.map(|uvs| EmissionTexture { material, uvs });
                        lights.push(Light::Triangle { area: t.triangle.area(), emitter: t.triangle, texture });
                    }
                }
            }
        }
        // A map's sun is the rasterizers' stand-in for what the tracer samples in the map itself.
        lights.extend(inputs.lights.punctual.iter().filter(|p| !p.environment_sun).map(|p| Light::Punctual(p.light)));
        match &inputs.lights.environment {
            Some(Environment::Constant(radiance)) => lights.push(Light::Environment { radiance: *radiance }),
            Some(Environment::Map(map)) => lights.push(Light::EnvironmentMap(map.clone())),
            None => {}
        }
        let lights = LightSet::new(lights, emitters, bounds);
        TraceScene { instances, tlas, materials, textures: inputs.textures.clone(), lights, bounds }
    }
}

/// The extracted scene.
#[derive(Resource, Debug, Default)]
pub struct PreparedScene {
    pub scene: Arc<TraceScene>,
    /// Bumped whenever the scene is re-extracted; films compare it to know they are stale.
    pub version: u64,
}

/// Mesh entities whose mesh, material, placement or shadow casting changed since the prepare
/// pass last ran.
type ChangedDrawables<'w, 's> = Query<
    'w,
    's,
    (),
    (With<Mesh3d>, Or<(Changed<Mesh3d>, Changed<MeshMaterial>, Changed<GlobalTransform>, Added<NotShadowCaster>)>),
>;

/// Re-extracts the traced scene when anything it is made of changed, found by change detection:
/// a mesh entity's mesh, material or transform (propagation writes only transforms that
/// changed), a mesh entity removed or made to cast shadows again, the lights, the materials, the BVH method, or the render
/// origin (the scene is extracted in render space; a moving camera moves every instance).
#[allow(clippy::too_many_arguments)] // A system's parameters are its dependency list.
pub(super) fn prepare_trace_scene(
    drawables: Query<(Entity, &Mesh3d, &MeshMaterial, &GlobalTransform, Has<NotShadowCaster>)>,
    changed: ChangedDrawables,
    (mut removed, mut casting_again): (RemovedComponents<Mesh3d>, RemovedComponents<NotShadowCaster>),
    lights: Res<SceneLights>,
    method: Res<BvhBuild>,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<Material>>,
    textures: Res<Assets<Texture>>,
    mut cache: ResMut<BlasCache>,
    mut prepared: ResMut<PreparedScene>,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let removed_any = removed.read().count() > 0 || casting_again.read().count() > 0;
    let stale = prepared.version == 0
        || removed_any
        || !changed.is_empty()
        || lights.is_changed()
        || method.is_changed()
        || materials.is_changed()
        || textures.is_changed()
        || origin.is_changed();
    if !stale {
        report.ran(PassId::Prepare, timer.ms(), &[("rebuilt", 0)]);
        return;
    }
    // Spawn order, so instance indices (and with them every random key) are stable.
    let mut placed: Vec<Drawable> = drawables
        .iter()
        .map(|(entity, mesh, material, global, not_caster)| Drawable {
            entity,
            mesh: mesh.0,
            material: material.0,
            world_from_local: origin.relative(global),
            casts_shadows: !not_caster,
        })
        // A flattened placement has no inverse to carry rays into (and nothing to hit).
        .filter(|d| !flattens(&d.world_from_local))
        .collect();
    placed.sort_by_key(|d| d.entity);
    let inputs =
        SceneInputs { drawables: placed, meshes: &meshes, materials: &materials, textures: &textures, lights: &lights };
    let scene = backend.install(|| TraceScene::extract(&inputs, &mut cache, *method));
    let counts = [
        ("rebuilt", 1),
        ("blas_built", cache.built_last_frame as u64),
        ("instances", scene.instances.len() as u64),
        ("lights", scene.lights.lights.len() as u64),
    ];
    prepared.scene = Arc::new(scene);
    prepared.version += 1;
    report.ran(PassId::Prepare, timer.ms(), &counts);
}
