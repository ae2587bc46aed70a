//! Textured emission over a triangle: the mean radiance that the rasterizer's area lights shine
//! with and that weighs the triangle in the tracer's power-weighted light selection.
//!
//! The mean is a quadrature of `Material::emission_at` (the function light samples read) over
//! the triangle: the centroids of its n² congruent sub-triangles, equal weights (they have equal
//! areas). n follows the triangle's extent in texels so each sub-triangle spans about a texel,
//! up to `MAX_SUBDIVISIONS`: for a texture smooth at that scale the error is second order; an
//! edge inside a triangle is met to about 1/n of its length. Light selection stays unbiased with
//! any mean (its pdf is what it samples by); only the raster's area light sees the mean itself.

use glam::{Vec2, Vec3, Vec4};

use crate::assets::Assets;
use crate::material::{Material, TextureSlot};
use crate::texture::Texture;

/// Sub-triangles per edge at most: 1024 lookups a triangle.
pub const MAX_SUBDIVISIONS: u32 = 32;

/// The mean emitted radiance of `material` over a triangle whose corners have uv sets `uvs`
/// (`mesh::uv_pair`). The constant emission for an untextured material.
pub fn mean_emission(material: &Material, textures: &Assets<Texture>, uvs: [Vec4; 3]) -> Vec3 {
    let Some(t) = material.textures.get(TextureSlot::Emission) else { return material.emission };
    // Validation gives emission images only (a light sample knows no object-space point).
    let Some(image) = t.image() else { return material.emission };
    let texture = textures.get(image);
    let size = Vec2::new(texture.width() as f32, texture.height() as f32);
    let corners = uvs.map(|v| t.transform.apply(t.uv_set.of(v)) * size);
    let extent = [corners[1] - corners[0], corners[2] - corners[0], corners[2] - corners[1]]
        .iter()
        .map(|e| e.abs().max_element())
        .fold(0.0f32, f32::max);
    let n = (extent.ceil() as u32).clamp(1, MAX_SUBDIVISIONS);
    let mut sum = Vec3::ZERO;
    for (b1, b2) in sub_triangle_centroids(n) {
        let uv = uvs[0] * (1.0 - b1 - b2) + uvs[1] * b1 + uvs[2] * b2;
        sum += material.emission_at(textures, uv);
    }
    sum / (n * n) as f32
}

/// The barycentrics (of corners 1 and 2) of the centroids of the n² sub-triangles a triangle
/// splits into when each edge is cut in n: n(n+1)/2 upright and n(n−1)/2 inverted ones.
fn sub_triangle_centroids(n: u32) -> impl Iterator<Item = (f32, f32)> {
    let step = 1.0 / n as f32;
    (0..n).flat_map(move |i| {
        (0..n - i).flat_map(move |j| {
            let (i, j) = (i as f32, j as f32);
            let upright = ((i + 1.0 / 3.0) * step, (j + 1.0 / 3.0) * step);
            let inverted = ((i + 2.0 / 3.0) * step, (j + 2.0 / 3.0) * step);
            // The inverted one sits beside each upright one but those on the far edge.
            std::iter::once(upright).chain((i + j + 1.0 < n as f32).then_some(inverted))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{ShadingFrequency, Surface, TextureSlot};
    use crate::texture::{ColorSpace, Sampler, TextureFilter, TextureRef, UvSet};

    /// n² centroids, each inside the triangle, with their mean at the triangle's centroid (equal
    /// areas: the quadrature integrates linear functions exactly).
    #[test]
    fn the_sub_triangles_tile_the_triangle() {
        for n in [1, 2, 5, 32] {
            let points: Vec<_> = sub_triangle_centroids(n).collect();
            assert_eq!(points.len() as u32, n * n);
            assert!(points.iter().all(|&(a, b)| a > 0.0 && b > 0.0 && a + b < 1.0));
            let mean = points.iter().fold(Vec2::ZERO, |m, &(a, b)| m + Vec2::new(a, b)) / points.len() as f32;
            assert!(mean.abs_diff_eq(Vec2::splat(1.0 / 3.0), 1e-5), "{n}: {mean}");
        }
    }

    /// A texture black on its left half and white on its right (nearest), over the triangle
    /// (0,0), (1,0), (1,1) in uv: its white part (u > ½) is ¾ of its area. The quadrature meets
    /// the edge to within 1/n (n = 32 here: 64 texels across): measured 0.7500 for 0.75.
    #[test]
    fn a_half_black_texture_gives_the_white_share_of_a_triangle() {
        let mut textures = Assets::default();
        let texels = (0..64).map(|x| if x < 32 { [0, 0, 0, 255] } else { [255; 4] }).collect();
        let texture = textures.add(Texture::from_rgba8(64, 1, texels, ColorSpace::Linear).unwrap());
        let sampler = Sampler { filter: TextureFilter::Nearest, ..Sampler::default() };
        let mut m = Material::reflective(Surface::Black, false, ShadingFrequency::default());
        m.emission = Vec3::new(2.0, 4.0, 6.0);
        m.textures.set(TextureSlot::Emission, TextureRef { sampler, ..TextureRef::new(texture) });
        let uvs = [Vec4::new(0.0, 0.0, 0.0, 0.0), Vec4::new(1.0, 0.0, 0.0, 0.0), Vec4::new(1.0, 1.0, 0.0, 0.0)];
        let mean = mean_emission(&m, &textures, uvs);
        assert!((mean - 0.75 * m.emission).abs().cmple(m.emission / 32.0).all(), "{mean}");
        // Read through uv set 1, which is 0 everywhere: the black texel alone.
        m.textures.get_mut(TextureSlot::Emission).unwrap().uv_set = UvSet::Uv1;
        assert_eq!(mean_emission(&m, &textures, uvs), Vec3::ZERO);
    }
}
