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
    /// One pixel's step in film coordinates: (1/width, 1/height).
    pub(super) pixel: Vec2,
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
        let pixel = Vec2::new(1.0 / camera.width as f32, 1.0 / camera.height as f32);
        TraceCamera { origin: m.w_axis.truncate(), right, up, forward, half, orthographic, pixel }
    }

    /// The film position (u, v) whose ray passes through `p` (None behind a pinhole).
    pub fn film_position(&self, p: Vec3) -> Option<Vec2> {
        let d = p - self.origin;
        let (x, y) = if self.orthographic {
            (d.dot(self.right), d.dot(self.up))
        } else {
            let z = d.dot(self.forward);
            if z <= 0.0 {
                return None;
            }
            (d.dot(self.right) / z, d.dot(self.up) / z)
        };
        Some(Vec2::new(0.5 + 0.5 * x / self.half.x, 0.5 - 0.5 * y / self.half.y))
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
