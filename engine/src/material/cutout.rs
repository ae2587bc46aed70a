//! Alpha cut-outs (glTF's `alphaMode: MASK`): a surface is there where its alpha — the
//! cut-out's factor times the base texture's alpha times the vertex colour's — is at least the
//! cutoff, and absent elsewhere, for every ray and every pass: the camera's view, the shadow
//! maps' depth passes, and the tracers' camera, bounce and shadow rays (an any-hit test during
//! BVH traversal). Blended alpha is glTF import's (#27).
//!
//! **One lookup rule.** Alpha is read by a point lookup of the base texture: its filter at a
//! zero footprint, which is `Nearest` for a nearest-filtered texture and bilinear at the base
//! level for every other filter (`texture::sample` reduces to those at a zero footprint). Rays
//! have no footprint where BVH traversal tests them, and one rule keeps the rasterizer's cut
//! where the tracer's is: the raster tests it once per pixel, at the point it shades (MSAA
//! samples share the pixel's verdict, as a fragment shader's `discard` does).

use glam::Vec4;

use super::{Material, SurfaceUv, TextureSlot};
use crate::assets::Assets;
use crate::texture::Texture;

/// A material's cut-out: alpha = `alpha` × base texel alpha × vertex alpha, cut below `cutoff`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cutout {
    /// glTF's `alphaCutoff` (default 0.5).
    pub cutoff: f32,
    /// The base colour factor's alpha (glTF's `baseColorFactor[3]`).
    pub alpha: f32,
}

impl Material {
    /// The alpha at a point with uv sets `uv` (`mesh::uv_pair`) and vertex colour `color`, by
    /// the point-lookup rule (1 without a cut-out). WGSL twin `alpha_at` in texture.wgsl.
    pub fn alpha_at(&self, textures: &Assets<Texture>, uv: Vec4, color: Vec4) -> f32 {
        let Some(cutout) = self.cutout else { return 1.0 };
        let texel = self
            .textures
            .get(TextureSlot::Base)
            .map_or(1.0, |t| t.lookup(textures, &SurfaceUv { uv, ..SurfaceUv::default() }).w);
        cutout.alpha * texel * color.w
    }

    /// Whether the surface is absent at that point: its alpha below the cutoff.
    pub fn is_cut(&self, textures: &Assets<Texture>, uv: Vec4, color: Vec4) -> bool {
        self.cutout.is_some_and(|c| self.alpha_at(textures, uv, color) < c.cutoff)
    }

    /// Whether any point can be cut: renderers skip the alpha test for other materials.
    pub fn has_cutout(&self) -> bool {
        self.cutout.is_some()
    }
}

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec3};

    use super::*;
    use crate::material::{Diffuse, ShadingFrequency, Surface};
    use crate::texture::{ColorSpace, TextureFilter, TextureRef};

    /// A 2×1 texture, alpha 0 on the left texel and 255 on the right, read nearest: cut on the
    /// left, kept on the right; the factor and the vertex alpha multiply in; no cut-out, no cut.
    #[test]
    fn alpha_multiplies_and_cuts_below_the_cutoff() {
        let mut textures = Assets::default();
        let texture = textures
            .add(Texture::from_rgba8(2, 1, vec![[255, 255, 255, 0], [255, 255, 255, 255]], ColorSpace::Srgb).unwrap());
        let mut m =
            Material::reflective(Surface::Diffuse(Diffuse { albedo: Vec3::ONE }), false, ShadingFrequency::Phong);
        let (left, right) = (Vec2::new(0.25, 0.5), Vec2::new(0.75, 0.5));
        let at = |p: Vec2| Vec4::new(p.x, p.y, p.x, p.y);
        assert!(!m.is_cut(&textures, at(left), Vec4::ONE) && m.alpha_at(&textures, at(left), Vec4::ONE) == 1.0);
        let mut reference = TextureRef::new(texture);
        reference.sampler.filter = TextureFilter::Nearest;
        m.textures.set(TextureSlot::Base, reference);
        m.cutout = Some(Cutout { cutoff: 0.5, alpha: 0.8 });
        assert!(m.is_cut(&textures, at(left), Vec4::ONE));
        assert!(!m.is_cut(&textures, at(right), Vec4::ONE));
        assert_eq!(m.alpha_at(&textures, at(right), Vec4::new(1.0, 1.0, 1.0, 0.5)), 0.4);
        assert!(m.is_cut(&textures, at(right), Vec4::new(1.0, 1.0, 1.0, 0.5)));
    }
}
