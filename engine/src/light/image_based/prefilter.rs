//! The split-sum's first factor: the environment's radiance prefiltered by the GGX lobe of one
//! roughness, with the usual assumption n = wo = r (the reflected direction), which makes the
//! lobe rotationally symmetric about r (Karis 2013): L̃(r) = Σ L(lₖ)(r·lₖ) / Σ (r·lₖ), with lₖ
//! the reflections of visible-normal samples of the lobe about r. It is what the split sum
//! gets wrong at grazing view (the real lobe stretches there; the docs measure it).
//!
//! Samples are Hammersley points, so a level is the same bits every run; each sample reads the
//! source's mip pyramid at the level whose texels match the sample's share of solid angle
//! (filtered importance sampling, Křivánek & Colbert 2008), so a few dozen samples leave no
//! visible noise. Each level is an equirectangular image in the map's frame.

use std::f32::consts::PI;

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::light::{MAP_WRAP, direction_to_uv, texel_direction};
use crate::material::microfacet::{Ggx, reflect};
use crate::math::ShadingFrame;
use crate::sampling::hammersley;
use crate::texture::{Texture, trilinear};

/// `source` (equirectangular, map frame) prefiltered by GGX of perceptual roughness `rho`
/// (α = ρ², > 0) into a `width` × `width`/2 image, `samples` directions per texel.
pub fn prefiltered_level(source: &Texture, rho: f32, width: u32, samples: u32) -> Texture {
    let height = (width / 2).max(1);
    let a = (rho * rho).max(crate::material::microfacet::SMOOTH_ALPHA);
    let ggx = Ggx { alpha_x: a, alpha_y: a };
    // The lobe's samples in the frame z = r, shared by every texel: (l, r·l, solid angle per sample).
    let lobe: Vec<(Vec3, f32, f32)> = (0..samples)
        .filter_map(|i| {
            let h = ggx.sample_visible(Vec3::Z, hammersley(i, samples))?;
            let l = reflect(Vec3::Z, h);
            // With wo = n, the density of l is D(h)·cos θh / (4 wo·h) = D(h)/4.
            let pdf = ggx.d(h) / 4.0;
            (l.z > 0.0 && pdf > 0.0).then(|| (l, l.z, 1.0 / (samples as f32 * pdf)))
        })
        .collect();
    let (sw, sh) = (source.width() as f32, source.height() as f32);
    let texel_area = (2.0 * PI / sw) * (PI / sh);
    let min_sin = (PI / (2.0 * sh)).sin();
    let texels: Vec<Vec4> = (0..width * height)
        .into_par_iter()
        .map(|i| {
            let r = texel_direction(width, height, i % width, i / width).0;
            let frame = ShadingFrame::from_normal(r);
            let (mut sum, mut weight) = (Vec3::ZERO, 0.0f32);
            for &(l, cos, solid_angle) in &lobe {
                let d = frame.to_world(l);
                let sin_theta = Vec2::new(d.x, d.z).length().max(min_sin);
                // +1: Křivánek & Colbert's bias towards the blurrier level, which hides the
                // pattern of a fixed sample set.
                let lod = (0.5 * (solid_angle / (texel_area * sin_theta)).log2() + 1.0).max(0.0);
                sum += trilinear(source, MAP_WRAP, direction_to_uv(d), lod).truncate() * cos;
                weight += cos;
            }
            (if weight > 0.0 { sum / weight } else { Vec3::ZERO }).extend(1.0)
        })
        .collect();
    Texture::from_rgba_f32(width, height, texels).expect("a prefiltered level's size and values are valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dim map with one soft disc source (radius 20°, radiance 12) towards `source`.
    fn studio_map(source: Vec3) -> Texture {
        let (w, h) = (128u32, 64u32);
        let texels = (0..w * h)
            .map(|i| {
                let angle = texel_direction(w, h, i % w, i / w).0.dot(source).clamp(-1.0, 1.0).acos();
                let fade = ((20f32.to_radians() - angle) / (20f32.to_radians() / 3.0)).clamp(0.0, 1.0);
                Vec3::splat(0.05 + 12.0 * fade).extend(1.0)
            })
            .collect();
        Texture::from_rgba_f32(w, h, texels).unwrap()
    }

    /// The n = v = r lobe average by brute force over the map's texels: Σ L D(h) (r·l) dω / Σ D(h) (r·l) dω.
    fn brute_force(map: &Texture, r: Vec3, rho: f32) -> f32 {
        let a = rho * rho;
        let ggx = Ggx { alpha_x: a, alpha_y: a };
        let frame = ShadingFrame::from_normal(r);
        let (w, h) = (map.width(), map.height());
        let (mut num, mut den) = (0.0f64, 0.0f64);
        for y in 0..h {
            for x in 0..w {
                let (l, sin_theta) = texel_direction(w, h, x, y);
                let cos = r.dot(l);
                if cos > 0.0 {
                    let weight = (ggx.d(frame.to_local((r + l).normalize())) * cos * sin_theta) as f64;
                    num += map.texel(0, x, y).x as f64 * weight;
                    den += weight;
                }
            }
        }
        (num / den) as f32
    }

    /// A prefiltered level against the brute-force lobe average, at directions on, beside and away
    /// from the source. Bound 3% relative (1024 samples; measured ≤ 1.9%, the mip pyramid's box
    /// filter blurring the source's edge). Control: the level of another roughness fails it.
    #[test]
    fn a_prefiltered_level_is_the_lobe_average_of_the_map() {
        let source = Vec3::new(-0.6, 0.6, 0.5).normalize();
        let map = studio_map(source);
        let directions = [source, Vec3::new(0.0, 0.3, 1.0).normalize(), Vec3::new(-0.3, 0.2, 0.9).normalize()];
        for rho in [0.4f32, 0.6] {
            let level = prefiltered_level(&map, rho, 64, 1024);
            let wrong = prefiltered_level(&map, rho / 2.0, 64, 1024);
            let mut control_fails = false;
            for r in directions {
                let expected = brute_force(&map, r, rho);
                let at = |t: &Texture| crate::texture::bilinear(t, 0, MAP_WRAP, direction_to_uv(r)).x;
                let got = at(&level);
                // Measured ≤ 1.9% (the mip pyramid's box filter blurring the source's edge); the
                // bound is 1.6× that. The half-roughness control misses by more than it.
                assert!((got / expected - 1.0).abs() < 0.03, "ρ {rho}, r {r}: {got} vs {expected}");
                control_fails |= (at(&wrong) / expected - 1.0).abs() >= 0.03;
            }
            assert!(control_fails, "ρ {rho}: the level of half the roughness must fail somewhere");
        }
    }
}
