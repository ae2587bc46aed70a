use glam::{Mat4, Vec3, Vec4};

use super::Aabb;

/// Six inward-facing planes `(n, d)` with `n·p + d ≥ 0` inside, extracted from a clip-from-world
/// matrix of our clip space (reversed-Z, depth in [0, 1]: −w ≤ x ≤ w, −w ≤ y ≤ w, 0 ≤ z ≤ w).
#[derive(Clone, Copy, Debug)]
pub struct Frustum {
    pub planes: [Vec4; 6],
}

impl Frustum {
    /// Gribb & Hartmann's extraction: each clip inequality is a row combination of the matrix.
    pub fn from_clip_from_world(m: &Mat4) -> Frustum {
        let (r0, r1, r2, r3) = (m.row(0), m.row(1), m.row(2), m.row(3));
        let planes = [r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2].map(|p| {
            let len = p.truncate().length();
            if len > 0.0 { p / len } else { p }
        });
        Frustum { planes }
    }

    pub fn contains_point(&self, p: Vec3) -> bool {
        self.planes.iter().all(|pl| pl.truncate().dot(p) + pl.w >= 0.0)
    }

    /// Conservative test: false only if the box lies wholly outside one plane (the "positive
    /// vertex" test). Boxes near a frustum corner may be kept although outside; never the reverse.
    pub fn intersects_aabb(&self, b: &Aabb) -> bool {
        if b.is_empty() {
            return false;
        }
        self.planes.iter().all(|pl| {
            let n = pl.truncate();
            let positive = Vec3::select(n.cmpge(Vec3::ZERO), b.max, b.min);
            n.dot(positive) + pl.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::perspective_reversed_z;

    #[test]
    fn box_in_front_is_kept_and_boxes_behind_or_aside_are_culled() {
        let f = Frustum::from_clip_from_world(&perspective_reversed_z(60f32.to_radians(), 1.0, 0.1, 100.0));
        let unit = |c: Vec3| Aabb { min: c - 0.5, max: c + 0.5 };
        assert!(f.intersects_aabb(&unit(Vec3::new(0.0, 0.0, -5.0))));
        assert!(!f.intersects_aabb(&unit(Vec3::new(0.0, 0.0, 5.0))), "behind the camera");
        assert!(!f.intersects_aabb(&unit(Vec3::new(50.0, 0.0, -5.0))), "far to the right");
        assert!(!f.intersects_aabb(&unit(Vec3::new(0.0, 0.0, -200.0))), "beyond far");
        assert!(f.intersects_aabb(&unit(Vec3::new(0.0, 0.0, -0.2))), "straddles near");
    }
}
