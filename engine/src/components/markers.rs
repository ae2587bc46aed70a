use bevy_ecs::component::Component;

/// This mesh casts no shadow.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct NotShadowCaster;

/// This mesh is drawn by every camera without a frustum test.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct NoFrustumCulling;
