//! The GGX (Trowbridge–Reitz) microfacet distribution, anisotropic, with separable Smith
//! shadowing G = G1(wo)·G1(wi) (Mitsuba 3's choice) and visible-normal sampling (Heitz 2018,
//! "Sampling the GGX Distribution of Visible Normals"). Local frame, z = macro normal.

use std::f32::consts::PI;

use glam::{Vec2, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ggx {
    pub alpha_x: f32,
    pub alpha_y: f32,
}

/// Roughness below which a lobe is treated as a perfect (delta) reflector/refractor: GGX with
/// α < 1e-4 has a peak above 10⁷ sr⁻¹, beyond what f32 sampling and evaluation resolve.
pub const SMOOTH_ALPHA: f32 = 1e-4;

impl Ggx {
    /// Both α times `k` (a roughness texture's t² on α = r²).
    pub fn scaled(self, k: f32) -> Ggx {
        Ggx { alpha_x: self.alpha_x * k, alpha_y: self.alpha_y * k }
    }

    pub fn is_smooth(&self) -> bool {
        self.alpha_x.max(self.alpha_y) < SMOOTH_ALPHA
    }

    /// D(h), the density of micro-normals per projected area.
    pub fn d(&self, h: Vec3) -> f32 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (self.alpha_x, self.alpha_y);
        let e = (h.x / ax).powi(2) + (h.y / ay).powi(2) + h.z * h.z;
        1.0 / (PI * ax * ay * e * e)
    }

    /// Smith's Λ for direction w.
    fn lambda(&self, w: Vec3) -> f32 {
        let xy2 = (self.alpha_x * w.x).powi(2) + (self.alpha_y * w.y).powi(2);
        if xy2 <= 0.0 {
            return 0.0;
        }
        let tan2 = xy2 / (w.z * w.z);
        0.5 * ((1.0 + tan2).sqrt() - 1.0)
    }

    /// Smith's G1 without the side test, for either hemisphere (Λ depends on w only via tan²θ).
    pub fn smith_g1(&self, w: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// Masking G1(w, h): zero when w is on the other side of h than of the macro surface.
    pub fn g1(&self, w: Vec3, h: Vec3) -> f32 {
        if w.dot(h) * w.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(w))
    }

    /// Visible-normal sample for `w` (w.z > 0): h with density D_w(h) = G1(w,h)·max(0, w·h)·D(h)/w.z.
    ///
    /// `None` in the rare case (about 10⁻⁴ of samples at 89° incidence) where the hemisphere
    /// sample lands just below the horizon of the stretched frame: clamping it to the horizon,
    /// as Heitz and pbrt-v4 do, yields a normal facing away from w that the density does not
    /// contain.
    pub fn sample_visible(&self, w: Vec3, u: Vec2) -> Option<Vec3> {
        // Stretch to the unit-roughness configuration, sample the visible hemisphere there.
        let wh = Vec3::new(self.alpha_x * w.x, self.alpha_y * w.y, w.z).normalize();
        let len2 = wh.x * wh.x + wh.y * wh.y;
        let t1 = if len2 > 0.0 { Vec3::new(-wh.y, wh.x, 0.0) / len2.sqrt() } else { Vec3::X };
        let t2 = wh.cross(t1);
        let r = u.x.sqrt();
        let phi = 2.0 * PI * u.y;
        let p1 = r * phi.cos();
        let s = 0.5 * (1.0 + wh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
        let nh = p1 * t1 + p2 * t2 + (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt() * wh;
        let h = Vec3::new(self.alpha_x * nh.x, self.alpha_y * nh.y, nh.z.max(1e-6)).normalize();
        (h.dot(w) > 0.0).then_some(h)
    }

    /// Density of `sample_visible(w)` at h, per solid angle of h.
    pub fn visible_pdf(&self, w: Vec3, h: Vec3) -> f32 {
        if w.z <= 0.0 {
            return 0.0;
        }
        self.g1(w, h) * w.dot(h).max(0.0) * self.d(h) / w.z
    }
}

/// Mirror w about h.
pub fn reflect(w: Vec3, h: Vec3) -> Vec3 {
    2.0 * w.dot(h) * h - w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::chi2::{Chi2Config, sphere_test};

    #[test]
    fn projected_area_of_micro_normals_is_one() {
        // ∫ D(h) cos θh dω = 1, by midpoint quadrature in (cos θ, φ).
        for (ax, ay) in [(0.2, 0.2), (0.7, 0.7), (0.1, 0.5)] {
            let g = Ggx { alpha_x: ax, alpha_y: ay };
            let (nt, np) = (4000, 64);
            let mut sum = 0.0f64;
            for i in 0..nt {
                let z = (i as f32 + 0.5) / nt as f32;
                for j in 0..np {
                    let phi = (j as f32 + 0.5) / np as f32 * 2.0 * PI;
                    let r = (1.0 - z * z).sqrt();
                    let h = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                    sum += (g.d(h) * z) as f64;
                }
            }
            let integral = sum * (1.0 / nt as f64) * (2.0 * std::f64::consts::PI / np as f64);
            // Tolerance: quadrature error of the peaked integrand at this resolution.
            assert!((integral - 1.0).abs() < 5e-3, "α = ({ax}, {ay}): {integral}");
        }
    }

    #[test]
    fn visible_normal_sampling_passes_chi2() {
        for (ax, ay) in [(0.2, 0.2), (0.7, 0.7), (0.1, 0.4)] {
            let g = Ggx { alpha_x: ax, alpha_y: ay };
            // Not at grazing incidence here: the density then jumps to zero along the great
            // circle w·h = 0, which passes next to the pole, and the cell integration cannot
            // follow that edge. Grazing incidence is tested where it matters, on the BSDFs'
            // reflected directions (material::tests).
            for theta in [0.0f32, 45.0, 75.0] {
                let t = theta.to_radians();
                let w = Vec3::new(t.sin(), 0.0, t.cos());
                let config = Chi2Config { samples: 400_000, ..Chi2Config::default() };
                let r = sphere_test(&config, |_, u| g.sample_visible(w, u), |h| g.visible_pdf(w, h));
                assert!(r.passes(0.001), "α = ({ax}, {ay}), θ = {theta}: {r:?}");
            }
        }
    }
}
