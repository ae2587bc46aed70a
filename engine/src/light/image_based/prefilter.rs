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

use crate::light::{MAP_WRAP, direction_to_uv, uv_to_direction};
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
            let uv = Vec2::new(((i % width) as f32 + 0.5) / width as f32, ((i / width) as f32 + 0.5) / height as f32);
            let r = uv_to_direction(uv).0;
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
