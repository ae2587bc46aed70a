//! Checked scene → entities. Meshes are loaded first, so a failing file leaves the world
//! untouched.

use std::collections::HashMap;

use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;
use bevy_ecs::world::World;
use glam::Vec3;

use super::SceneError;
use super::validate::{EnvironmentMapFile, MapFiles, MeshSource, TextureFile, ValidLight, ValidScene, ValidSource};
use crate::assets::{AssetSource, Assets, Handle};
use crate::backend::BackendChoice;
use crate::components::{ChildOf, EnvironmentLight, Mesh3d, MeshMaterial, Name, NoFrustumCulling, NotShadowCaster};
use crate::light::EnvironmentMap;
use crate::light::cube_map::{CUBE_FACES, CubeMap};
use crate::material::Material;
use crate::mesh::{self, Mesh};
use crate::texture::{ColorSpace, Texture, TextureRef, TextureSource, UvSet, load_texture};

/// Scene-wide settings from the file.
#[derive(Resource, Clone, Debug, PartialEq)]
pub struct SceneSettings {
    /// Seconds of simulated time per frame.
    pub time_step: f32,
    /// Ambient radiance, W·sr⁻¹·m⁻².
    pub ambient: Vec3,
    /// The backend the scene asks for (a run's `--backend` overrides it).
    pub backend: BackendChoice,
}

impl Default for SceneSettings {
    fn default() -> Self {
        SceneSettings { time_step: 1.0 / 60.0, ambient: Vec3::ZERO, backend: BackendChoice::Cpu }
    }
}

/// Spawns the scene's entities into `world` and returns them in file order.
pub fn spawn(world: &mut World, scene: &ValidScene) -> Result<Vec<Entity>, SceneError> {
    let mut loaded: HashMap<&MeshSource, Mesh> = HashMap::new();
    for e in &scene.entities {
        let Some(source) = &e.mesh else { continue };
        if loaded.contains_key(source) {
            continue;
        }
        let mesh = match source {
            MeshSource::Quad => mesh::quad(),
            MeshSource::Cube => mesh::cube(),
            MeshSource::Sphere { center_bits, radius_bits, subdivisions } => mesh::sphere(
                Vec3::from_array(center_bits.map(f32::from_bits)),
                f32::from_bits(*radius_bits),
                *subdivisions,
            ),
            MeshSource::Icosphere { radius_bits, levels } => mesh::icosphere(f32::from_bits(*radius_bits), *levels),
            MeshSource::File(path) => mesh::load_mesh_file(path).map_err(|err| {
                SceneError::invalid(&scene.path, format!("entity '{}'", e.name), "mesh", err.to_string())
            })?,
        };
        loaded.insert(source, mesh);
    }
    // glTF scenes are read in full before the world is touched too.
    let mut imports = Vec::new();
    for (i, e) in scene.entities.iter().enumerate() {
        if let Some(g) = &e.gltf {
            imports.push((i, crate::gltf::import_gltf(&g.path, g.scene.as_deref()).map_err(SceneError::Gltf)?));
        }
    }
    // A texture read through uv set 1 needs a mesh that has one.
    for e in &scene.entities {
        let (Some(source), Some(m)) = (&e.mesh, e.material) else { continue };
        let (name, material) = &scene.materials[m];
        let second = material.textures.iter().find(|(_, t)| t.uv_set == UvSet::Uv1);
        if let Some((_, t)) = second
            && loaded[source].uvs1().is_none()
        {
            return Err(SceneError::invalid(
                &scene.path,
                format!("entity '{}'", e.name),
                "material",
                format!(
                    "material '{name}' reads field `{}` through uv set 1, but the entity's mesh has one uv set",
                    t.field
                ),
            ));
        }
    }
    // Textures in first-use order (materials in file order, slots in field order).
    let mut textures: Vec<(&TextureFile, Texture)> = Vec::new();
    for (name, m) in &scene.materials {
        for (_, t) in &m.textures {
            let ValidSource::File(file) = &t.source else { continue };
            if textures.iter().any(|(s, _)| *s == file) {
                continue;
            }
            let texture = load_texture(&file.path, file.color_space).map_err(|err| {
                SceneError::invalid(&scene.path, format!("material '{name}'"), t.field, err.to_string())
            })?;
            textures.push((file, texture));
        }
    }

    // Environment maps, per entity, before the world is touched (their distributions built).
    let mut environment_maps: Vec<Option<(EnvironmentMap, &EnvironmentMapFile)>> = Vec::new();
    for e in &scene.entities {
        let Some(ValidLight::EnvironmentMap(file)) = &e.light else {
            environment_maps.push(None);
            continue;
        };
        let texture = load_environment(&file.source).map_err(|(field, message)| {
            SceneError::invalid(&scene.path, format!("entity '{}'", e.name), &field, message)
        })?;
        environment_maps.push(Some((EnvironmentMap::new(texture, file.intensity, file.sampling), file)));
    }

    world.init_resource::<Assets<Mesh>>();
    world.init_resource::<Assets<Material>>();
    world.init_resource::<Assets<Texture>>();
    let texture_handles: HashMap<&TextureFile, Handle<Texture>> = {
        let mut assets = world.resource_mut::<Assets<Texture>>();
        textures
            .into_iter()
            .map(|(source, texture)| (source, assets.add_from(texture, AssetSource::File(source.path.clone()))))
            .collect()
    };
    let mut mesh_handles: HashMap<&MeshSource, Handle<Mesh>> = HashMap::new();
    {
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        // Insert in file order so handles do not depend on hash order.
        for e in &scene.entities {
            if let Some(source) = &e.mesh
                && !mesh_handles.contains_key(source)
            {
                let mesh = loaded.remove(source).expect("loaded above");
                mesh_handles.insert(source, meshes.add_from(mesh, mesh_source(source)));
            }
        }
    }
    let material_handles: Vec<Handle<Material>> = {
        let mut materials = world.resource_mut::<Assets<Material>>();
        scene
            .materials
            .iter()
            .map(|(name, m)| {
                let mut material = m.material;
                for (slot, t) in &m.textures {
                    let source = match &t.source {
                        ValidSource::File(file) => TextureSource::Image(texture_handles[file]),
                        ValidSource::Solid(solid) => TextureSource::Solid(*solid),
                    };
                    material.textures.set(
                        *slot,
                        TextureRef {
                            source,
                            uv_set: t.uv_set,
                            transform: t.transform,
                            sampler: t.sampler,
                            channel: t.channel,
                        },
                    );
                }
                materials.add_from(material, AssetSource::Description(format!("material '{name}'")))
            })
            .collect()
    };
    world.insert_resource(SceneSettings { time_step: scene.time_step, ambient: scene.ambient, backend: scene.backend });

    let mut entities = Vec::with_capacity(scene.entities.len());
    for (i, e) in scene.entities.iter().enumerate() {
        let mut entity = world.spawn((Name::new(e.name.clone()), e.transform));
        if let Some(camera) = &e.camera {
            entity.insert(camera.clone());
        }
        if let Some(reference) = e.reference {
            entity.insert(reference);
        }
        match &e.light {
            Some(ValidLight::Point(l)) => {
                entity.insert(*l);
            }
            Some(ValidLight::Spot(l)) => {
                entity.insert(*l);
            }
            Some(ValidLight::Directional(l)) => {
                entity.insert(*l);
            }
            Some(ValidLight::Environment(l)) => {
                entity.insert(l.clone());
            }
            Some(ValidLight::EnvironmentMap(_)) => {
                let (map, file) = environment_maps[i].take().expect("loaded above");
                let texture = entity.world_scope(|world| {
                    let source = match &file.source {
                        MapFiles::Equirectangular(path) => AssetSource::File(path.clone()),
                        MapFiles::Cube(paths) => AssetSource::Description(format!("cube map {}", paths[0].display())),
                    };
                    world.resource_mut::<Assets<Texture>>().add_from(map.texture().clone(), source)
                });
                entity.insert(EnvironmentLight {
                    image_based: file.image_based,
                    ..EnvironmentLight::map(map, texture, file.rotation)
                });
            }
            Some(ValidLight::Area(l)) => {
                entity.insert(*l);
            }
            None => {}
        }
        if let Some(shadow) = e.shadow {
            entity.insert(shadow);
        }
        if let Some(source) = &e.mesh {
            entity.insert(Mesh3d(mesh_handles[source]));
        }
        if let Some(m) = e.material {
            entity.insert(MeshMaterial(material_handles[m]));
        }
        if let Some(spin) = e.spin {
            entity.insert(spin);
        }
        if !e.casts_shadows {
            entity.insert(NotShadowCaster);
        }
        if !e.frustum_culling {
            entity.insert(NoFrustumCulling);
        }
        entities.push(entity.id());
    }
    for (i, e) in scene.entities.iter().enumerate() {
        if let Some(p) = e.parent {
            world.entity_mut(entities[i]).insert(ChildOf(entities[p]));
        }
    }
    for (i, import) in imports {
        let name = &scene.entities[i].name;
        crate::gltf::spawn_gltf(world, import, Some(entities[i]), &format!("{name}/"));
    }
    Ok(entities)
}

/// Where a scene's mesh comes from, as the scene wrote it.
fn mesh_source(source: &MeshSource) -> AssetSource {
    let f = f32::from_bits;
    AssetSource::Description(match source {
        MeshSource::File(path) => return AssetSource::File(path.clone()),
        MeshSource::Quad => "Quad".into(),
        MeshSource::Cube => "Cube".into(),
        MeshSource::Sphere { center_bits, radius_bits, subdivisions } => format!(
            "Sphere(radius: {}, center: {:?}, subdivisions: {subdivisions})",
            f(*radius_bits),
            center_bits.map(f)
        ),
        MeshSource::Icosphere { radius_bits, levels } => {
            format!("Icosphere(radius: {}, levels: {levels})", f(*radius_bits))
        }
    })
}

/// An environment map's image: the file's, or a cube map's faces read into one
/// (`light::cube_map`). The error names the field at fault (`light.map`, `light.cube.nx`).
fn load_environment(source: &MapFiles) -> Result<Texture, (String, String)> {
    match source {
        MapFiles::Equirectangular(path) => {
            load_texture(path, ColorSpace::Linear).map_err(|err| ("light.map".to_owned(), err.to_string()))
        }
        MapFiles::Cube(paths) => {
            let mut faces = Vec::with_capacity(6);
            for (name, path) in CUBE_FACES.iter().zip(paths) {
                let face = load_texture(path, ColorSpace::Linear);
                faces.push(face.map_err(|err| (format!("light.cube.{name}"), err.to_string()))?);
            }
            let faces: [Texture; 6] = faces.try_into().expect("six faces");
            let cube = CubeMap::new(faces).map_err(|err| ("light.cube".to_owned(), err.to_string()))?;
            cube.to_equirectangular().map_err(|err| ("light.cube".to_owned(), err.to_string()))
        }
    }
}
