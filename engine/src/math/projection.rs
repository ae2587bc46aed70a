//! Projection matrices into Candela's clip space: x, y in [−w, w], reversed depth z in [0, w]
//! (z/w = 1 at the near plane, 0 at the far plane), which is wgpu's depth range with the
//! comparison flipped.
//!
//! Why reversed-Z: with a float depth buffer the exponent gives most precision near 0; mapping
//! the far plane to 0 spends it where perspective depth z/w ≈ near/d flattens out, so two
//! surfaces 1e-3 apart at distance 100 stay distinct (the depth-precision test) while a
//! conventional [0, 1] float buffer resolves only ~6e-8 near 1.

use glam::{Mat4, Vec4};

/// Perspective projection, derived as in the notes: "squish the frustum into a box, then apply an
/// orthographic projection".
///
/// With the near and far planes at z = n = −near and z = f = −far (the camera looks down −Z), the
/// squish matrix keeps the near plane fixed, keeps z = f on z = f, and maps every point (x, y, z)
/// to (n·x/z, n·y/z, z′) after the homogeneous divide:
///
/// ```text
///            ⎡ n  0   0    0  ⎤
/// M_squish = ⎢ 0  n   0    0  ⎥        (rows 1–2: x′ = n·x/z by similar triangles;
///            ⎢ 0  0  n+f  −nf ⎥         row 3: solved from z′(n) = n and z′(f) = f)
///            ⎣ 0  0   1    0  ⎦
/// ```
///
/// The box it produces is [−r, r] × [−t, t] × [f, n] with t = near·tan(fov_y/2), r = aspect·t.
/// The orthographic part scales x and y to [−1, 1] and maps z ∈ [f, n] to depth ∈ [0, 1] with the
/// near plane at 1 (reversed). The product has w = z < 0 for visible points; multiplying the whole
/// matrix by −1 changes no projected point (homogeneous coordinates) and makes w = −z = distance
/// along the view axis, which clipping expects to be positive.
///
/// Multiplied out (and negated), the product is written below in closed form: forming it as a
/// product in f32 would cancel (n+f)/(n−f) against f/(n−f) and lose the small depth slope
/// near/(far−near). The test `closed_form_equals_ortho_times_squish` checks the two agree.
pub fn perspective_reversed_z(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    debug_assert!(fov_y > 0.0 && fov_y < std::f32::consts::PI, "fov_y in (0, π)");
    debug_assert!(aspect > 0.0 && near > 0.0 && far > near, "0 < near < far, aspect > 0");
    let cot = 1.0 / (0.5 * fov_y).tan();
    let depth = 1.0 / (far - near);
    Mat4::from_cols(
        Vec4::new(cot / aspect, 0.0, 0.0, 0.0),
        Vec4::new(0.0, cot, 0.0, 0.0),
        Vec4::new(0.0, 0.0, near * depth, -1.0),
        Vec4::new(0.0, 0.0, near * far * depth, 0.0),
    )
}

/// The notes' construction, literally: −(orthographic · squish). Kept for the test above.
#[cfg(test)]
fn perspective_as_ortho_times_squish(fov_y: f32, aspect: f32, near: f32, far: f32) -> Mat4 {
    let (n, f) = (-near, -far);
    let squish = Mat4::from_cols(
        Vec4::new(n, 0.0, 0.0, 0.0),
        Vec4::new(0.0, n, 0.0, 0.0),
        Vec4::new(0.0, 0.0, n + f, 1.0),
        Vec4::new(0.0, 0.0, -n * f, 0.0),
    );
    let t = near * (0.5 * fov_y).tan();
    -(orthographic_box(aspect * t, t, n, f) * squish)
}

/// Orthographic projection of the view box |x| ≤ half_width, |y| ≤ half_height,
/// −far ≤ z ≤ −near into reversed-Z clip space (w = 1).
pub fn orthographic_reversed_z(half_width: f32, half_height: f32, near: f32, far: f32) -> Mat4 {
    debug_assert!(half_width > 0.0 && half_height > 0.0 && far > near, "non-empty box");
    orthographic_box(half_width, half_height, -near, -far)
}

/// Maps [−r, r] × [−t, t] × [f, n] (z coordinates, n > f) to [−1, 1]² × [0, 1], z = n ↦ 1.
fn orthographic_box(r: f32, t: f32, n: f32, f: f32) -> Mat4 {
    Mat4::from_cols(
        Vec4::new(1.0 / r, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0 / t, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 1.0 / (n - f), 0.0),
        Vec4::new(0.0, 0.0, -f / (n - f), 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn project(m: &Mat4, p: Vec3) -> Vec3 {
        let c = *m * p.extend(1.0);
        assert!(c.w > 0.0, "w is the positive view distance");
        c.truncate() / c.w
    }

    #[test]
    fn near_maps_to_one_far_to_zero_and_frustum_edges_to_unit_square() {
        let (fov, aspect, near, far) = (50f32.to_radians(), 1.5, 0.1, 100.0);
        let m = perspective_reversed_z(fov, aspect, near, far);
        let t = (0.5 * fov).tan();
        // Tolerances: f32 round-off of a few operations on values of order 1.
        let at_near = project(&m, Vec3::new(aspect * t * near, t * near, -near));
        assert!((at_near - Vec3::new(1.0, 1.0, 1.0)).abs().max_element() < 1e-5);
        let at_far = project(&m, Vec3::new(-aspect * t * far, -t * far, -far));
        assert!((at_far - Vec3::new(-1.0, -1.0, 0.0)).abs().max_element() < 1e-5);
    }

    #[test]
    fn depth_matches_the_closed_form_near_times_far_minus_d_over_d_times_far_minus_near() {
        let (near, far) = (0.01, 1000.0);
        let m = perspective_reversed_z(1.0, 1.0, near, far);
        for d in [0.01f32, 0.1, 1.0, 10.0, 100.0, 999.0] {
            let z = project(&m, Vec3::new(0.0, 0.0, -d)).z;
            let expected = near * (far - d) / (d * (far - near));
            // Tolerance: z_clip sums two terms of size near·far/(far−near) that cancel towards
            // the far plane, so the error is a few ulps of that size, divided by w = d.
            let tolerance = 4.0 * f32::EPSILON * near * far / (far - near) / d;
            assert!((z - expected).abs() <= tolerance, "d = {d}: {z} vs {expected}");
        }
    }

    #[test]
    fn closed_form_equals_ortho_times_squish() {
        let (fov, aspect, near, far) = (0.8, 1.25, 0.5, 20.0);
        let closed = perspective_reversed_z(fov, aspect, near, far);
        let product = perspective_as_ortho_times_squish(fov, aspect, near, far);
        // Moderate near/far ratio, so the product's cancellation stays at f32 round-off level.
        assert!(closed.abs_diff_eq(product, 1e-5), "{closed} vs {product}");
    }

    #[test]
    fn orthographic_maps_box_to_clip_cube() {
        let m = orthographic_reversed_z(2.0, 1.0, 1.0, 11.0);
        assert!((project(&m, Vec3::new(2.0, -1.0, -1.0)) - Vec3::new(1.0, -1.0, 1.0)).length() < 1e-6);
        assert!((project(&m, Vec3::new(-2.0, 1.0, -11.0)) - Vec3::new(-1.0, 1.0, 0.0)).length() < 1e-6);
    }
}
