//! Energy-normalised Blinn-Phong: the notes' ambient + diffuse + specular model written as a BRDF.
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `diffuse` | RGB | Lambertian albedo (also the ambient colour k_a) |
//! | `specular` | RGB | specular albedo at normal incidence |
//! | `shininess` | > 0 | exponent p of (n·h)^p |
//!
//! RON: `BlinnPhong(diffuse: (0.8, 0.2, 0.2), specular: 0.2, shininess: 32)`.
//!
//! f = diffuse/π + specular·(p + 8)/(8π)·(n·h)^p. The (p + 8)/(8π) factor (Akenine-Möller et
//! al., "Real-Time Rendering") keeps the lobe's reflected energy near `specular` for every p, so
//! changing the shininess changes the highlight's shape, not the scene's brightness.

use glam::{Vec2, Vec3};

use super::BsdfSample;
use super::microfacet::reflect;
use crate::image::luminance;
use crate::sampling::warp::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlinnPhong {
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub shininess: f32,
}

impl BlinnPhong {
    pub fn eval(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Vec3 {
        self.diffuse * std::f32::consts::FRAC_1_PI + self.specular_lobe(n, wo, wi)
    }

    /// The specular term alone; wo and wi must be above the surface.
    pub fn specular_lobe(&self, n: Vec3, wo: Vec3, wi: Vec3) -> Vec3 {
        let Some(h) = (wo + wi).try_normalize() else {
            return Vec3::ZERO;
        };
        let normalisation = (self.shininess + 8.0) / (8.0 * std::f32::consts::PI);
        self.specular * normalisation * n.dot(h).max(0.0).powf(self.shininess)
    }

    /// Probability of sampling the specular lobe: its share of the two albedos' luminance.
    fn specular_probability(&self) -> f32 {
        let (s, d) = (luminance(self.specular), luminance(self.diffuse));
        if s + d <= 0.0 { 0.0 } else { s / (s + d) }
    }

    /// Local frame, z = n.
    pub fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 { Vec3::ZERO } else { self.eval(Vec3::Z, wo, wi) }
    }

    /// Mixture of the cosine lobe and the half-vector lobe p(h) = (p+1)/(2π)·cos^p θh, which
    /// becomes p(h)/(4 wo·h) per solid angle of wi.
    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let ps = self.specular_probability();
        let spec = match (wo + wi).try_normalize() {
            Some(h) if h.z > 0.0 => {
                (self.shininess + 1.0) / std::f32::consts::TAU * h.z.powf(self.shininess) / (4.0 * wo.dot(h))
            }
            _ => 0.0,
        };
        ps * spec + (1.0 - ps) * cosine_hemisphere_pdf(wi)
    }

    pub fn sample(&self, wo: Vec3, u1: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 || (self.diffuse.max_element() <= 0.0 && self.specular.max_element() <= 0.0) {
            return None;
        }
        let wi = if u1 < self.specular_probability() {
            let cos = u.x.powf(1.0 / (self.shininess + 1.0));
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let phi = std::f32::consts::TAU * u.y;
            reflect(wo, Vec3::new(sin * phi.cos(), sin * phi.sin(), cos))
        } else {
            square_to_cosine_hemisphere(u)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| BsdfSample {
            wi,
            weight: self.eval_local(wo, wi) * wi.z / pdf,
            pdf,
            delta: false,
            eta: 1.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn highlight_peaks_at_the_mirror_direction_and_is_symmetric() {
        let b = BlinnPhong { diffuse: Vec3::ZERO, specular: Vec3::ONE, shininess: 32.0 };
        let n = Vec3::Z;
        let wo = Vec3::new(0.5, 0.0, 1.0).normalize();
        let mirror = Vec3::new(-0.5, 0.0, 1.0).normalize();
        let off = Vec3::new(-0.2, 0.3, 1.0).normalize();
        assert!(b.eval(n, wo, mirror).x > b.eval(n, wo, off).x);
        // Reciprocity: f(wo, wi) = f(wi, wo), exactly, since h is symmetric.
        assert_eq!(b.eval(n, wo, off), b.eval(n, off, wo));
    }
}
