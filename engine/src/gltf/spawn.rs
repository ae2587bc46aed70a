//! An import as entities: each node an entity (its name, placement and parent), under `parent`
//! when given; a mesh of one primitive on its node, a mesh of several as one child entity per
//! primitive ("node/primitive j"). A mesh drawn by several nodes is one set of mesh assets,
//! instanced: every node's entity points at the same handles. Textures and materials become
//! assets once per import. A primitive whose material is alpha BLEND casts no shadow
//! (`NotShadowCaster`: shadow maps and traced shadow rays pass it), as in Bevy's glTF renderer:
//! a blended surface is a veil or a gizmo — ShadowsSpot's light sits inside its own closed,
//! blended (and emissive, so drawn opaque) cone.

use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;
use bevy_ecs::world::World;

use super::{GltfImport, GltfReport};
use crate::assets::{AssetSource, Assets, Handle};
use crate::components::{ChildOf, Mesh3d, MeshMaterial, Name, NotShadowCaster, Transform};
use crate::material::Material;
use crate::mesh::Mesh;
use crate::scene::ValidLight;
use crate::texture::{Texture, TextureRef, TextureSource};

/// A primitive's mesh and material assets, and whether it casts shadows.
type Primitive = (Handle<Mesh>, Handle<Material>, bool);

/// The reports of every glTF file spawned into the world, in spawn order (`candela info`).
#[derive(Resource, Debug, Default)]
pub struct GltfReports(pub Vec<GltfReport>);

/// Spawns `import`'s nodes, each name prefixed by `prefix`; returns the nodes' entities in the
/// import's order.
pub fn spawn_gltf(world: &mut World, import: GltfImport, parent: Option<Entity>, prefix: &str) -> Vec<Entity> {
    let file = import.path.display().to_string();
    world.init_resource::<Assets<Mesh>>();
    world.init_resource::<Assets<Material>>();
    world.init_resource::<Assets<Texture>>();
    let textures: Vec<Handle<Texture>> = {
        let mut assets = world.resource_mut::<Assets<Texture>>();
        let source = |name: &str| AssetSource::Description(format!("{file}: {name}"));
        import.textures.into_iter().map(|t| assets.add_from(t.texture, source(&t.name))).collect()
    };
    let materials: Vec<Handle<Material>> = {
        let mut assets = world.resource_mut::<Assets<Material>>();
        import
            .materials
            .iter()
            .map(|m| {
                let mut material = m.material;
                for &(slot, t) in &m.textures {
                    let source = TextureSource::Image(textures[t.texture]);
                    let reference = TextureRef {
                        source,
                        uv_set: t.uv_set,
                        transform: t.transform,
                        sampler: t.sampler,
                        channel: t.channel,
                    };
                    material.textures.set(slot, reference);
                }
                assets.add_from(material, AssetSource::Description(format!("{file}: {}", m.name)))
            })
            .collect()
    };
    let casts_shadows: Vec<bool> = import.materials.iter().map(|m| m.casts_shadows).collect();
    let meshes: Vec<Option<Vec<Primitive>>> = {
        let mut assets = world.resource_mut::<Assets<Mesh>>();
        import
            .meshes
            .into_iter()
            .enumerate()
            .map(|(i, primitives)| {
                let primitives = primitives?;
                let handles = primitives.into_iter().enumerate().map(|(j, (mesh, material))| {
                    let source = AssetSource::Description(format!("{file}: mesh {i} primitive {j}"));
                    (assets.add_from(mesh, source), materials[material], casts_shadows[material])
                });
                Some(handles.collect())
            })
            .collect()
    };
    let mut entities: Vec<Entity> = Vec::with_capacity(import.nodes.len());
    for node in &import.nodes {
        let name = format!("{prefix}{}", node.name);
        let mut entity = world.spawn((Name::new(name.clone()), node.transform));
        if let Some(p) = node.parent.map(|p| entities[p]).or(parent) {
            entity.insert(ChildOf(p));
        }
        if let Some(camera) = &node.camera {
            entity.insert(camera.clone());
        }
        match &node.light {
            Some((ValidLight::Point(l), _)) => {
                entity.insert(*l);
            }
            Some((ValidLight::Spot(l), _)) => {
                entity.insert(*l);
            }
            Some((ValidLight::Directional(l), _)) => {
                entity.insert(*l);
            }
            Some((ValidLight::Environment(_) | ValidLight::EnvironmentMap(_) | ValidLight::Area(_), _)) | None => {}
        }
        if let Some((_, Some(shadow))) = node.light {
            entity.insert(shadow);
        }
        if let Some(keys) = &node.keyframes {
            entity.insert(keys.clone());
        }
        let id = entity.id();
        match node.mesh.and_then(|m| meshes[m].as_deref()) {
            Some([(mesh, material, casts_shadows)]) => {
                let mut drawn = world.entity_mut(id);
                drawn.insert((Mesh3d(*mesh), MeshMaterial(*material)));
                if !casts_shadows {
                    drawn.insert(NotShadowCaster);
                }
            }
            Some(primitives) => {
                for (j, &(mesh, material, casts_shadows)) in primitives.iter().enumerate() {
                    let mut drawn = world.spawn((
                        Name::new(format!("{name}/primitive {j}")),
                        Transform::IDENTITY,
                        Mesh3d(mesh),
                        MeshMaterial(material),
                        ChildOf(id),
                    ));
                    if !casts_shadows {
                        drawn.insert(NotShadowCaster);
                    }
                }
            }
            None => {}
        }
        entities.push(id);
    }
    world.get_resource_or_init::<GltfReports>().0.push(import.report);
    entities
}
