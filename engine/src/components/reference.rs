use bevy_ecs::component::Component;
use glam::Vec3;

/// Asks for a path-traced reference of this camera's view every frame (the `trace` pass).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// Samples per pixel per frame (static scenes accumulate over frames).
    pub spp: u32,
    /// −1 unbounded, 1 emitters seen directly, 2 direct lighting, … (Mitsuba 3's convention).
    pub max_depth: i32,
    pub integrator: Integrator,
}

/// The light-transport estimator of a traced reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Integrator {
    /// Unidirectional path tracing with next-event estimation, MIS and Russian roulette.
    #[default]
    Path,
    /// Recursive mirror/glass rays with shadow rays at every hit; stops at rough surfaces.
    Whitted,
    /// Direct lighting only (the path integrator at max_depth 2).
    Direct,
}

/// Constant radiance arriving from every direction not blocked by the scene (W·sr⁻¹·m⁻²).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentLight {
    pub radiance: Vec3,
}
