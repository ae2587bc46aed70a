//! The ECS components a scene is made of. Each type's doc states its units.

mod animation;
mod camera;
mod keyframes;
mod light;
mod markers;
mod mesh;
mod reference;
mod render_origin;
mod shadow;
mod temporal;
mod transform;
mod visibility;

pub use animation::Spin;
pub use camera::{AntiAliasing, Camera, CameraFilm, Fov, Projection, Tonemap};
pub use keyframes::{Animatable, Interpolation, Keyframes, Track};
pub use light::{DirectionalLight, PointLight, SpotLight};
pub use markers::{NoFrustumCulling, NotShadowCaster};
pub use mesh::{Mesh3d, MeshMaterial, WorldAabb};
pub use reference::{EnvironmentLight, Integrator, Reference};
pub use render_origin::RenderOrigin;
pub use shadow::{AreaLight, CascadeSettings, ShadowBias, ShadowFilter, ShadowSettings};
pub use temporal::{MotionVectors, PreviousTransform, TaaHistory};
pub use transform::{GlobalTransform, Transform, TransformError};
pub use visibility::VisibleEntities;

/// The parent/child relationship (bevy_ecs's): a child's `Transform` is relative to its parent.
pub use bevy_ecs::hierarchy::{ChildOf, Children};
/// Entity names, as written in the scene file.
pub use bevy_ecs::name::Name;

/// How reports and errors name an entity: `kind 'name'`, or `kind 12v0` if it has no name.
pub fn entity_label(kind: &str, name: Option<&Name>, entity: bevy_ecs::entity::Entity) -> String {
    match name {
        Some(n) => format!("{kind} '{}'", n.as_str()),
        None => format!("{kind} {entity}"),
    }
}
