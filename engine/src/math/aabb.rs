use glam::{Mat4, Vec3};

/// An axis-aligned bounding box. `Aabb::EMPTY` (min = +∞, max = −∞) is the identity of `union`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Default for Aabb {
    /// The empty box.
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };

    pub fn from_points(points: impl IntoIterator<Item = Vec3>) -> Aabb {
        points.into_iter().fold(Aabb::EMPTY, |b, p| b.including(p))
    }

    pub fn including(self, p: Vec3) -> Aabb {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }

    pub fn union(self, other: Aabb) -> Aabb {
        Aabb { min: self.min.min(other.min), max: self.max.max(other.max) }
    }

    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Length of the diagonal: the scene-scale unit benchmarks and offsets use.
    pub fn diagonal(&self) -> f32 {
        (self.max - self.min).length()
    }

    pub fn corners(&self) -> [Vec3; 8] {
        let (a, b) = (self.min, self.max);
        [
            Vec3::new(a.x, a.y, a.z),
            Vec3::new(b.x, a.y, a.z),
            Vec3::new(a.x, b.y, a.z),
            Vec3::new(b.x, b.y, a.z),
            Vec3::new(a.x, a.y, b.z),
            Vec3::new(b.x, a.y, b.z),
            Vec3::new(a.x, b.y, b.z),
            Vec3::new(b.x, b.y, b.z),
        ]
    }

    /// The tightest box around this box after an affine transform (Arvo 1990: per output axis,
    /// sum the smaller and the larger of each matrix entry times the input interval).
    pub fn transformed(&self, m: &Mat4) -> Aabb {
        if self.is_empty() {
            return *self;
        }
        let translation = m.w_axis.truncate();
        let mut min = translation;
        let mut max = translation;
        for (axis, column) in [m.x_axis, m.y_axis, m.z_axis].into_iter().enumerate() {
            let a = column.truncate() * self.min[axis];
            let b = column.truncate() * self.max[axis];
            min += a.min(b);
            max += a.max(b);
        }
        Aabb { min, max }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    #[test]
    fn transformed_box_contains_every_transformed_corner_tightly() {
        let b = Aabb { min: Vec3::new(-1.0, -2.0, 0.5), max: Vec3::new(2.0, 1.0, 3.0) };
        let m = Mat4::from_scale_rotation_translation(
            Vec3::new(0.5, 2.0, 1.5),
            Quat::from_euler(glam::EulerRot::YXZ, 0.3, -0.7, 1.1),
            Vec3::new(4.0, -3.0, 2.0),
        );
        let exact = Aabb::from_points(b.corners().map(|c| m.transform_point3(c)));
        let fast = b.transformed(&m);
        // Tolerance: a few ulps of the coordinates (|x| < 10).
        assert!((exact.min - fast.min).abs().max_element() < 1e-5);
        assert!((exact.max - fast.max).abs().max_element() < 1e-5);
    }

    #[test]
    fn empty_box_stays_empty() {
        assert!(Aabb::EMPTY.is_empty());
        assert!(Aabb::EMPTY.transformed(&Mat4::IDENTITY).is_empty());
        assert!(!Aabb::from_points([Vec3::ZERO]).is_empty());
    }
}
