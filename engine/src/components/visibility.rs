use bevy_ecs::component::Component;
use bevy_ecs::entity::Entity;

/// A camera's visible set for the current frame, in spawn order (written by the cull stage).
#[derive(Component, Clone, Debug, Default)]
pub struct VisibleEntities {
    pub entities: Vec<Entity>,
    /// Mesh entities rejected by the frustum test this frame.
    pub culled: usize,
}
