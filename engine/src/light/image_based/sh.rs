//! Diffuse irradiance from an environment map by spherical harmonics of order 2 (nine
//! coefficients per channel; Ramamoorthi & Hanrahan 2001, "An Efficient Representation for
//! Irradiance Environment Maps"). The map's radiance is projected exactly (a sum over its texels,
//! each weighted by its solid angle); the clamped-cosine kernel's band weights Â₀ = π,
//! Â₁ = 2π/3, Â₂ = π/4 then turn radiance into irradiance. Bands above 2 hold under 1% of the
//! kernel's energy, so the error is small wherever radiance varies smoothly, and largest (a few
//! percent, measured in docs/environment.md) beside small bright sources.

use std::f32::consts::PI;

use glam::Vec3;

use crate::light::texel_direction;
use crate::texture::Texture;

/// Nine RGB coefficients, in the basis order of `basis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphericalHarmonics9(pub [Vec3; 9]);

/// The real SH basis of bands 0–2 at unit direction `d` (the usual normalisation constants).
pub fn basis(d: Vec3) -> [f32; 9] {
    let (x, y, z) = (d.x, d.y, d.z);
    [
        0.282_095,
        0.488_603 * y,
        0.488_603 * z,
        0.488_603 * x,
        1.092_548 * x * y,
        1.092_548 * y * z,
        0.315_392 * (3.0 * z * z - 1.0),
        1.092_548 * x * z,
        0.546_274 * (x * x - y * y),
    ]
}

/// The clamped-cosine kernel's weight for each coefficient's band.
const BAND_WEIGHT: [f32; 9] =
    [PI, 2.0 * PI / 3.0, 2.0 * PI / 3.0, 2.0 * PI / 3.0, PI / 4.0, PI / 4.0, PI / 4.0, PI / 4.0, PI / 4.0];

impl SphericalHarmonics9 {
    /// The irradiance coefficients of equirectangular `texture` (map frame, level 0) times
    /// `intensity`, leaving out the texels `excluded` names (row-major; those another light
    /// carries).
    pub fn irradiance_of(texture: &Texture, intensity: f32, excluded: impl Fn(usize) -> bool) -> SphericalHarmonics9 {
        let (w, h) = (texture.width() as usize, texture.height() as usize);
        let mut sum = [glam::DVec3::ZERO; 9];
        let cell = (2.0 * PI / w as f32) * (PI / h as f32);
        for y in 0..h {
            for x in 0..w {
                if excluded(y * w + x) {
                    continue;
                }
                let (d, sin_theta) = texel_direction(w as u32, h as u32, x as u32, y as u32);
                let radiance = texture.texel(0, x as u32, y as u32).truncate() * (sin_theta * cell);
                for (s, b) in sum.iter_mut().zip(basis(d)) {
                    *s += (radiance * b).as_dvec3();
                }
            }
        }
        SphericalHarmonics9(std::array::from_fn(|i| sum[i].as_vec3() * BAND_WEIGHT[i] * intensity))
    }

    /// Irradiance E(n) on a surface facing unit direction `n`, floored at zero (a truncated
    /// series can dip below it opposite a strong source).
    pub fn irradiance(&self, n: Vec3) -> Vec3 {
        let b = basis(n);
        self.0.iter().zip(b).map(|(c, b)| *c * b).sum::<Vec3>().max(Vec3::ZERO)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;

    fn map(w: u32, h: u32, f: impl Fn(Vec3) -> Vec3) -> Texture {
        let texels = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| f(texel_direction(w, h, x, y).0).extend(1.0))
            .collect::<Vec<Vec4>>();
        Texture::from_rgba_f32(w, h, texels).unwrap()
    }

    #[test]
    fn a_constant_map_gives_pi_times_its_radiance_everywhere() {
        let sh = SphericalHarmonics9::irradiance_of(&map(64, 32, |_| Vec3::new(1.0, 0.5, 0.25)), 2.0, |_| false);
        for n in [Vec3::X, Vec3::Y, -Vec3::Z, Vec3::new(0.6, -0.8, 0.0)] {
            let e = sh.irradiance(n);
            // The texel sum's quadrature error on a constant: ≈ 4e-4 relative at 64×32 (measured 3.2e-4).
            assert!((e / (2.0 * PI * Vec3::new(1.0, 0.5, 0.25)) - 1.0).abs().max_element() < 1e-3, "{n}: {e}");
        }
    }

    #[test]
    fn two_hemispheres_give_the_closed_form_irradiance() {
        // Upper hemisphere radiance 1, lower 0: E(n) = π(1 + cos θ)/2 for a plane at angle θ to
        // +y. A step's radiance has band 0 and odd bands only, and the cosine kernel's odd
        // weights above band 1 vanish, so bands 0–1 hold this irradiance exactly: what is left is
        // the texel sum's quadrature error at the step (measured ≤ 1.3e-3·π at 128×64).
        let sh =
            SphericalHarmonics9::irradiance_of(&map(128, 64, |d| Vec3::splat((d.y > 0.0) as u8 as f32)), 1.0, |_| {
                false
            });
        for theta in [0.0f32, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0] {
            let t = theta.to_radians();
            let n = Vec3::new(t.sin(), t.cos(), 0.0);
            let exact = PI * (1.0 + t.cos()) / 2.0;
            let e = sh.irradiance(n).x;
            eprintln!("θ {theta}: SH {e:.5}, exact {exact:.5}");
            assert!((e - exact).abs() < 5e-3 * PI, "θ {theta}: {e} vs {exact}");
        }
    }
}
