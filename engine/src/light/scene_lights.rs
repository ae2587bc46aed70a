//! The frame's lights in world space, extracted once per frame from the ECS (by the propagate
//! pass, right after transforms) and read by every pass that lights or samples: the rasterizer,
//! the shadow pass and the tracer, on any backend. Plain data keyed by entity, so a pass can
//! attach its own per-light state (shadow maps, the tracer's emitter table).

use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;
use glam::{Mat4, Vec3, Vec4};

use super::{EmissiveTriangle, PlacedEnvironment, PunctualLight};

/// Every light of the frame. Punctual lights are in query order, point lights first, then spot,
/// then directional lights; emitters in query order too (the tracer re-orders them by its
/// instance order). Passes that compare it between frames rely on `PartialEq`: the propagate
/// pass only writes it when it changed, so `Res<SceneLights>::is_changed` is exact.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct SceneLights {
    pub punctual: Vec<PunctualEntry>,
    pub emitters: Vec<Emitter>,
    /// The environment: the sum of every constant `EnvironmentLight`, or the map; `None`
    /// without one.
    pub environment: Option<Environment>,
    /// The scene's ambient radiance (raster only: a traced reference has none).
    pub ambient: Vec3,
}

/// The light from the world.
#[derive(Clone, Debug, PartialEq)]
pub enum Environment {
    Constant(Vec3),
    Map(PlacedEnvironment),
}

impl Environment {
    /// Le arriving from the world direction `d` (unit).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        match self {
            Environment::Constant(radiance) => *radiance,
            Environment::Map(map) => map.radiance(d),
        }
    }

    /// The constant environment of the same power (∫ Le dω / 4π): what the rasterizer's
    /// ambient term takes from it.
    pub fn mean_radiance(&self) -> Vec3 {
        match self {
            Environment::Constant(radiance) => *radiance,
            Environment::Map(map) => map.map.mean_radiance(),
        }
    }
}

/// A point, spot or directional light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PunctualEntry {
    pub entity: Entity,
    pub light: PunctualLight,
    /// For spot lights, the cone's outer half-angle in radians (the shadow map's field of view);
    /// 0 otherwise.
    pub outer_angle: f32,
    pub shadows: bool,
    /// An environment map's sun (`image_based::sun`): the rasterizers light the diffuse part
    /// with it, shadowed; the tracer, which samples the map, skips it.
    pub environment_sun: bool,
}

/// An emissive mesh entity: every triangle that emits, and the mesh's placement.
#[derive(Clone, Debug, PartialEq)]
pub struct Emitter {
    pub entity: Entity,
    pub world_from_local: Mat4,
    /// Emits from both faces (else from the front, counter-clockwise side only).
    pub two_sided: bool,
    /// Marked `light: Area(shadows: true)`: the shadow pass gives it cube maps.
    pub shadows: bool,
    /// The triangles with non-zero area and radiance, each with its index in the mesh.
    pub triangles: Vec<EmitterTriangle>,
    /// The mesh is an exact sphere, which the tracer samples as a sphere, not as triangles.
    pub sphere: Option<EmitterSphere>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmitterTriangle {
    pub index: u32,
    /// For textured emission, the triangle's mean radiance (`mean_emission`).
    pub triangle: EmissiveTriangle,
    /// For textured emission, the corners' uv sets (`mesh::uv_pair`, in the triangle's vertex
    /// order): light sampling reads the texture at the sampled point.
    pub uvs: Option<[Vec4; 3]>,
}

/// An exact emissive sphere in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EmitterSphere {
    Sphere {
        center: Vec3,
        radius: f32,
        radiance: Vec3,
    },
    /// A sphere that cone sampling cannot stand for: under a non-uniform scale (an ellipsoid),
    /// or with textured emission (a cone sample knows no point on the sphere to read the texture
    /// at). Rays still hit it, and MIS gives them full weight, but it is not sampled as a light.
    Unsampled,
}

impl Emitter {
    /// The emissive triangles alone, in mesh order.
    pub fn emissive_triangles(&self) -> impl Iterator<Item = EmissiveTriangle> + '_ {
        self.triangles.iter().map(|t| t.triangle)
    }
}
