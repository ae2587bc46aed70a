use bevy_ecs::component::Component;

use crate::assets::Handle;
use crate::material::Material;
use crate::math::Aabb;
use crate::mesh::Mesh;

/// The triangle mesh this entity draws.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
#[require(WorldAabb)]
pub struct Mesh3d(pub Handle<Mesh>);

/// The material the entity's mesh is drawn with.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeshMaterial(pub Handle<Material>);

/// The mesh's bounds in world space (metres), written by the propagate stage.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct WorldAabb(pub Aabb);

impl Default for WorldAabb {
    fn default() -> Self {
        WorldAabb(Aabb::EMPTY)
    }
}
