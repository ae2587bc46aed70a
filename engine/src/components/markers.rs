use bevy_ecs::component::Component;

/// This mesh casts no shadow: shadow maps leave it out, and traced shadow rays (next-event
/// estimation) pass through it, while camera and bounce rays still see it. As Cycles' shadow ray
/// visibility: for an area light, the light sampled through it is unshadowed and the light hit
/// by a bounce through it is not, so MIS mixes the two (no physical answer, but finite).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct NotShadowCaster;

/// This mesh is drawn by every camera without a frustum test.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct NoFrustumCulling;
