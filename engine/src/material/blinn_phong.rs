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

use glam::Vec3;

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
