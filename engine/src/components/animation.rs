use bevy_ecs::component::Component;
use glam::{Quat, Vec3};

/// Spins the entity about a local axis at a constant rate. The simulate stage sets
/// `rotation = start · R(axis, rate · t)` with t = frame index × time step, so any frame is
/// reproducible on its own (no accumulated round-off).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Spin {
    /// Unit axis in the entity's local frame.
    pub axis: Vec3,
    /// Angular speed, radians per second.
    pub rate: f32,
    /// Rotation at t = 0.
    pub start: Quat,
}

impl Spin {
    pub fn rotation_at(&self, seconds: f32) -> Quat {
        (self.start * Quat::from_axis_angle(self.axis, self.rate * seconds)).normalize()
    }
}
