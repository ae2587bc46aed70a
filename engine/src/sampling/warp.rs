//! Warps from the unit square to domains, each with its pdf (with respect to the domain's
//! measure: solid angle for directions, area for points). Directions are in a local frame
//! with z up.

use std::f32::consts::{FRAC_1_PI, PI, TAU};

/// The WGSL twin of these warps (`warp.wgsl`); it needs `BSDF_WGSL` before it.
pub const WARP_WGSL: &str = include_str!("warp.wgsl");

use glam::{Vec2, Vec3};

/// Shirley–Chiu concentric map: area-preserving, low distortion.
pub fn square_to_disk(u: Vec2) -> Vec2 {
    let p = 2.0 * u - Vec2::ONE;
    if p == Vec2::ZERO {
        return Vec2::ZERO;
    }
    let (r, theta) = if p.x.abs() > p.y.abs() {
        (p.x, (PI / 4.0) * (p.y / p.x))
    } else {
        (p.y, PI / 2.0 - (PI / 4.0) * (p.x / p.y))
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// Cosine-weighted hemisphere (Malley's method), pdf = cosθ/π.
pub fn square_to_cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = square_to_disk(u);
    Vec3::new(d.x, d.y, (1.0 - d.length_squared()).max(0.0).sqrt())
}

pub fn cosine_hemisphere_pdf(w: Vec3) -> f32 {
    w.z.max(0.0) * FRAC_1_PI
}

/// Uniform over the sphere, pdf = 1/(4π).
pub fn square_to_uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = TAU * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

pub const UNIFORM_SPHERE_PDF: f32 = 1.0 / (4.0 * PI);

/// Uniform inside the cone of directions within θ_max of +z, pdf = 1/(2π(1 − cosθ_max)).
pub fn square_to_uniform_cone(u: Vec2, cos_max: f32) -> Vec3 {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = TAU * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

pub fn uniform_cone_pdf(cos_max: f32) -> f32 {
    1.0 / (TAU * (1.0 - cos_max))
}

/// Uniform barycentrics (b1, b2) on a triangle (the square-root parametrisation; b0 = 1 − b1 − b2).
pub fn square_to_triangle(u: Vec2) -> Vec2 {
    let s = u.x.sqrt();
    Vec2::new(1.0 - s, u.y * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::chi2::{Chi2Config, sidak, sphere_test};

    /// The warps' family: three χ² tests at α = 0.01 together (Šidák).
    fn alpha() -> f64 {
        sidak(0.01, 3)
    }

    #[test]
    fn cosine_hemisphere_passes_chi2() {
        let r = sphere_test(&Chi2Config::default(), |_, u| Some(square_to_cosine_hemisphere(u)), cosine_hemisphere_pdf);
        assert!(r.passes(alpha()), "{r:?}");
    }

    #[test]
    fn uniform_sphere_and_cone_pass_chi2() {
        let r = sphere_test(&Chi2Config::default(), |_, u| Some(square_to_uniform_sphere(u)), |_| UNIFORM_SPHERE_PDF);
        assert!(r.passes(alpha()), "{r:?}");
        let cos_max = 0.9;
        let r = sphere_test(
            &Chi2Config::default(),
            |_, u| Some(square_to_uniform_cone(u, cos_max)),
            |w| {
                if w.z >= cos_max { uniform_cone_pdf(cos_max) } else { 0.0 }
            },
        );
        assert!(r.passes(alpha()), "{r:?}");
    }

    /// The family's negative controls, at its α: uniform hemisphere samples against the cosine
    /// density (a gross error), and cosine samples against the density of cos^1.04 — a lobe 4%
    /// sharper, which the default 10⁶ samples reject (measured p = 3e-23; at 2%, p = 0.03
    /// passes: the smallest exponent change this family detects is about 3%).
    #[test]
    fn wrong_pdfs_fail_chi2() {
        let r = sphere_test(
            &Chi2Config::default(),
            |_, u| {
                let w = square_to_uniform_sphere(u);
                Some(Vec3::new(w.x, w.y, w.z.abs()))
            },
            cosine_hemisphere_pdf,
        );
        assert!(!r.passes(alpha()), "{r:?}");
        // cos^n over the hemisphere integrates to 2π/(n + 1).
        let sharper = |w: Vec3| if w.z > 0.0 { w.z.powf(1.04) * 2.04 / (2.0 * std::f32::consts::PI) } else { 0.0 };
        let r = sphere_test(&Chi2Config::default(), |_, u| Some(square_to_cosine_hemisphere(u)), sharper);
        assert!(!r.passes(alpha()), "cos^1.04 passed: {r:?}");
    }

    #[test]
    fn triangle_barycentrics_are_uniform() {
        // Mean of uniform barycentrics is (⅓, ⅓).
        let n = 100_000;
        let mut mean = Vec2::ZERO;
        for i in 0..n {
            let u = Vec2::new((i as f32 + 0.5) / n as f32, ((i * 7919) % n) as f32 / n as f32);
            let b = square_to_triangle(u);
            assert!(b.x >= 0.0 && b.y >= 0.0 && b.x + b.y <= 1.0 + 1e-6);
            mean += b;
        }
        mean /= n as f32;
        assert!((mean - Vec2::splat(1.0 / 3.0)).abs().max_element() < 2e-3, "{mean}");
    }
}
