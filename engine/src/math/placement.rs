//! What a placement's linear part does to what it places: a mirror turns windings around, a
//! zero scale flattens space.

use glam::{Mat3, Mat4};

/// Whether world-from-local turns space inside out (negative determinant, e.g. a scale of −1 on
/// one axis): counter-clockwise triangles come out clockwise, so whatever reads a front side
/// from the winding (back-face culling, one-sided emitters) must take the triangles reversed.
/// Normals need nothing: the inverse transpose keeps them outward.
pub fn mirrors(world_from_local: &Mat4) -> bool {
    Mat3::from_mat4(*world_from_local).determinant() < 0.0
}

/// Whether world-from-local flattens space (a zero scale on some axis, or one so small that
/// f32 cannot invert it): what it places has no volume, normals have no inverse transpose, and
/// the tracer cannot carry rays into its frame. Such entities are drawn by no pass.
pub fn flattens(world_from_local: &Mat4) -> bool {
    let linear = Mat3::from_mat4(*world_from_local);
    linear.determinant() == 0.0 || !linear.inverse().is_finite()
}

/// A triangle's vertex indices in the order that keeps its front side under `world_from_local`.
pub fn placed_winding(triangle: [u32; 3], mirrored: bool) -> [u32; 3] {
    if mirrored { [triangle[0], triangle[2], triangle[1]] } else { triangle }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn mirrors_and_flattening_are_told_apart() {
        assert!(!mirrors(&Mat4::IDENTITY) && !flattens(&Mat4::IDENTITY));
        let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        assert!(mirrors(&mirror) && !flattens(&mirror));
        // Two mirrors make a rotation.
        assert!(!mirrors(&Mat4::from_scale(Vec3::new(-1.0, -1.0, 1.0))));
        assert!(flattens(&Mat4::from_scale(Vec3::new(0.0, 1.0, 1.0))));
        assert!(flattens(&Mat4::from_scale(Vec3::splat(1e-30))));
        // Thin is not flat: a 1e-6 plank inverts fine.
        assert!(!flattens(&Mat4::from_scale(Vec3::new(1.0, 1e-6, 1.0))));
    }
}
