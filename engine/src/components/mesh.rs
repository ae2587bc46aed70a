use bevy_ecs::component::Component;
use glam::{DAffine3, DVec3};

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

/// The mesh's bounds in world space (metres, f64: see `RenderOrigin`), written by the
/// propagate stage.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct WorldAabb {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for WorldAabb {
    fn default() -> Self {
        WorldAabb::EMPTY
    }
}

impl WorldAabb {
    pub const EMPTY: WorldAabb = WorldAabb { min: DVec3::INFINITY, max: DVec3::NEG_INFINITY };

    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// The tightest box around local bounds after a world-from-local placement (Arvo 1990, as
    /// `Aabb::transformed`, in f64).
    pub fn of(local: &Aabb, world_from_local: &DAffine3) -> WorldAabb {
        if local.is_empty() {
            return WorldAabb::EMPTY;
        }
        let (mut min, mut max) = (world_from_local.translation, world_from_local.translation);
        for axis in 0..3 {
            let column = world_from_local.matrix3.col(axis);
            let a = column * local.min[axis] as f64;
            let b = column * local.max[axis] as f64;
            min += a.min(b);
            max += a.max(b);
        }
        WorldAabb { min, max }
    }

    pub fn union(&self, other: &WorldAabb) -> WorldAabb {
        WorldAabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }
}
