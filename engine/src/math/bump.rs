//! Bump mapping, one rule for every renderer (WGSL twins `dual_basis` and `bumped_normal` in
//! `prelude.wgsl`). A height field h displaces the surface along its normal n by s·h (s the
//! map's scale, world units per unit of height). To first order the displaced surface's normal
//! is n − s·∇h, with ∇h the gradient of h along the surface: writing ∂p/∂u and ∂p/∂v for the
//! surface's parameter derivatives, (∂p/∂u + s·hᵤ·n) × (∂p/∂v + s·h_v·n) is that direction times
//! |∂p/∂u × ∂p/∂v| (pbrt-v4's `BumpMap`; Mikkelsen's surface gradient). The notes' tangent-space
//! form n = (−dp, −dq, 1) is the same thing on a surface whose uv axes are orthonormal.
//!
//! A renderer finds ∇h from the height's change along two directions it knows on the surface
//! (a triangle's edges, or a pixel's screen steps) with `dual_basis`, and then keeps the bumped
//! normal above the geometric horizon by `normal_map`'s rule.

use glam::Vec3;

use super::normal_map::above_horizon;

/// The dual basis of two independent vectors e₁, e₂ in their plane: g₁, g₂ with gᵢ·eⱼ = δᵢⱼ,
/// so a linear function on the plane that changes by d₁ along e₁ and d₂ along e₂ has gradient
/// d₁g₁ + d₂g₂ (and a step dp in the plane is s·e₁ + t·e₂ with s = g₁·dp, t = g₂·dp). `None`
/// where e₁ and e₂ are parallel (a degenerate triangle or footprint).
pub fn dual_basis(e1: Vec3, e2: Vec3) -> Option<[Vec3; 2]> {
    let (a, b, c) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let det = a * c - b * b;
    // NaN (from infinite edges) counts as degenerate too.
    if det.is_nan() || det <= 0.0 {
        return None;
    }
    Some([(e1 * c - e2 * b) / det, (e2 * a - e1 * b) / det])
}

/// The gradient in the plane of `e1`, `e2` of a linear function that changes by `d1` along `e1`
/// and `d2` along `e2` (zero where they are parallel).
pub fn plane_gradient(e1: Vec3, e2: Vec3, d1: f32, d2: f32) -> Vec3 {
    dual_basis(e1, e2).map_or(Vec3::ZERO, |[g1, g2]| g1 * d1 + g2 * d2)
}

/// The shading normal at a point with unit shading normal `n` and unit geometric normal `ng` on
/// its side, displaced by a height whose surface gradient times the map's scale is `gradient`
/// (world units per world unit): n − gradient, its part along n removed (a gradient along the
/// surface has none on a flat triangle; on a curved one, the interpolated n leans away from it),
/// normalized, then kept above the horizon.
pub fn bumped_normal(n: Vec3, ng: Vec3, gradient: Vec3) -> Vec3 {
    let along = gradient - n * n.dot(gradient);
    above_horizon((n - along).try_normalize().unwrap_or(n), ng)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dual_basis_inverts_the_edges() {
        let (e1, e2) = (Vec3::new(2.0, 0.0, 0.0), Vec3::new(1.0, 3.0, 0.5));
        let [g1, g2] = dual_basis(e1, e2).unwrap();
        // 1e-6: a few ULP of the 2×2 solve on values of order 1.
        for (g, e, want) in [(g1, e1, 1.0), (g1, e2, 0.0), (g2, e1, 0.0), (g2, e2, 1.0)] {
            assert!((g.dot(e) - want).abs() < 1e-6, "{g} · {e}");
        }
        // The basis lies in the plane.
        assert!(g1.dot(e1.cross(e2)).abs() < 1e-6 && g2.dot(e1.cross(e2)).abs() < 1e-6);
        assert_eq!(dual_basis(e1, e1 * 3.0), None);
        assert_eq!(dual_basis(Vec3::ZERO, e2), None);
    }

    /// A height rising by k per unit along +x on the plane z = 0 tilts the normal away from the
    /// rise, by atan(k); a gradient beyond the horizon is held just above it.
    #[test]
    fn a_height_ramp_tilts_the_normal_away_from_the_rise() {
        let k = 0.75;
        let bumped = bumped_normal(Vec3::Z, Vec3::Z, Vec3::new(k, 0.0, 0.0));
        assert!(bumped.abs_diff_eq(Vec3::new(-k, 0.0, 1.0).normalize(), 1e-6), "{bumped}");
        // The gradient's part along n is not a slope.
        assert!(bumped_normal(Vec3::Z, Vec3::Z, Vec3::new(k, 0.0, 5.0)).abs_diff_eq(bumped, 1e-6));
        // A shading normal leaning 80° towards +x, pushed further by the slope, stays just above
        // the geometric horizon.
        let lean = Vec3::new(80f32.to_radians().sin(), 0.0, 80f32.to_radians().cos());
        let over = bumped_normal(lean, Vec3::Z, Vec3::new(-50.0, 0.0, 0.0));
        // Derived bounds: 1e-6 is a few f32 ULP of the cone's construction (one square root,
        // two products of unit terms, as in `normal_map`'s test); x > 0.99 because the lean
        // keeps its azimuth, so x = √(1 − 0.01²) ≈ 0.99995.
        assert!((over.dot(Vec3::Z) - crate::math::HORIZON_COSINE).abs() < 1e-6 && over.x > 0.99, "{over}");
    }
}
