//! Primary rays, matching Mitsuba's pinhole: for film coordinates u, v ∈ [0, 1] (v down), the
//! camera-space direction is normalize(((2u−1)·tan(fov_x/2), −(2v−1)·tan(fov_y/2), −1)).

use candela_engine::components::{Camera, Projection};
use glam::{Mat4, Vec2, Vec3};

use super::intersect::Ray;

#[derive(Clone, Copy, Debug)]
pub struct TraceCamera {
    pub(super) origin: Vec3,
    pub(super) right: Vec3,
    pub(super) up: Vec3,
    pub(super) forward: Vec3,
    /// Perspective: tan of the half angles; orthographic: half extents in metres.
    pub(super) half: Vec2,
    pub(super) orthographic: bool,
}

impl TraceCamera {
    /// The camera placed by `world_from_view` (render space).
    pub fn new(camera: &Camera, world_from_view: &Mat4) -> TraceCamera {
        let m = world_from_view;
        let right = m.x_axis.truncate().normalize();
        let up = m.y_axis.truncate().normalize();
        let forward = -m.z_axis.truncate().normalize();
        let aspect = camera.aspect();
        let (half, orthographic) = match camera.projection {
            Projection::Perspective { .. } => {
                let ty = (0.5 * camera.fov_y().expect("perspective")).tan();
                (Vec2::new(ty * aspect, ty), false)
            }
            Projection::Orthographic { height, .. } => (Vec2::new(0.5 * height * aspect, 0.5 * height), true),
        };
        TraceCamera { origin: m.w_axis.truncate(), right, up, forward, half, orthographic }
    }

    /// The ray through film position (u, v) ∈ [0, 1]², v down.
    pub fn ray(&self, film: Vec2) -> Ray {
        let sx = (2.0 * film.x - 1.0) * self.half.x;
        let sy = -(2.0 * film.y - 1.0) * self.half.y;
        if self.orthographic {
            Ray { origin: self.origin + sx * self.right + sy * self.up, dir: self.forward }
        } else {
            Ray { origin: self.origin, dir: (sx * self.right + sy * self.up + self.forward).normalize() }
        }
    }
}
