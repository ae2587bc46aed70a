//! A material's colour textures: each colour parameter (the base colour — `Diffuse` albedo,
//! `BlinnPhong` kd, `Pbr` base colour —, `BlinnPhong` ks, and emission) is a constant or a
//! texture times that constant (glTF's factor × texture). A renderer resolves them at a shading
//! point into a constant material (`Material::at`), so every BSDF stays texture-free and each
//! renderer looks textures up the one way `texture::sample` defines.

use std::borrow::Cow;

use glam::{Vec2, Vec3, Vec4};

use super::{Material, Surface};
use crate::assets::Assets;
use crate::texture::{Texture, TextureFilter, TextureRef};

/// Which colour parameter a texture feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColorSlot {
    /// `Diffuse` albedo, `BlinnPhong` diffuse, `Pbr` base colour.
    Base,
    /// `BlinnPhong` specular.
    Specular,
    Emission,
}

/// The textures of a material's colour slots (`None`: the constant alone).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaterialTextures {
    pub base: Option<TextureRef>,
    pub specular: Option<TextureRef>,
    pub emission: Option<TextureRef>,
}

impl MaterialTextures {
    pub fn set(&mut self, slot: ColorSlot, texture: TextureRef) {
        *match slot {
            ColorSlot::Base => &mut self.base,
            ColorSlot::Specular => &mut self.specular,
            ColorSlot::Emission => &mut self.emission,
        } = Some(texture);
    }

    /// Makes every texture read through `filter`.
    pub fn set_filter(&mut self, filter: TextureFilter) {
        for t in [&mut self.base, &mut self.specular, &mut self.emission].into_iter().flatten() {
            t.sampler.filter = filter;
        }
    }

    pub fn is_empty(&self) -> bool {
        self.base.is_none() && self.specular.is_none() && self.emission.is_none()
    }
}

/// Makes every texture of every material read through `filter` (what the sweep's
/// `texture_filter` knob and its point-lookup reference do); returns how many materials have
/// textures.
pub fn set_texture_filter(materials: &mut Assets<Material>, filter: TextureFilter) -> usize {
    change_textured(materials, |t| t.set_filter(filter))
}

/// Applies `change` to the textures of every textured material (only those count as changed);
/// returns how many there were.
fn change_textured(materials: &mut Assets<Material>, change: impl Fn(&mut MaterialTextures)) -> usize {
    let textured: Vec<_> = materials.iter().filter(|(_, m)| m.is_textured()).map(|(h, _)| h).collect();
    for &h in &textured {
        change(&mut materials.get_mut(h).textures);
    }
    textured.len()
}

/// Takes every texture off every material, leaving their constants (the benchmarks' untextured
/// baseline of a textured scene); returns how many materials had textures.
pub fn strip_textures(materials: &mut Assets<Material>) -> usize {
    change_textured(materials, |t| *t = MaterialTextures::default())
}

/// Where on a surface a material is resolved: the mesh's two uv sets (`mesh::uv_pair`: set 0
/// in xy, set 1 in zw) and their derivatives per pixel step (zero for a point lookup).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceUv {
    pub uv: Vec4,
    pub duv_dx: Vec4,
    pub duv_dy: Vec4,
}

impl SurfaceUv {
    /// A point lookup at uv set 0 `uv` (set 1 the same).
    pub fn point(uv: Vec2) -> SurfaceUv {
        SurfaceUv { uv: Vec4::new(uv.x, uv.y, uv.x, uv.y), ..SurfaceUv::default() }
    }
}

impl Material {
    pub fn is_textured(&self) -> bool {
        !self.textures.is_empty()
    }

    /// The emitted radiance at a point with uv sets `uv` (`mesh::uv_pair`): the emission times
    /// its texture's point lookup. What light sampling reads at a sampled point, which has no
    /// footprint (pbrt-v4's `DiffuseAreaLight` reads its image by point lookups too); a hit
    /// resolves emission with the other colours in `at`, filtered by the hit's footprint.
    pub fn emission_at(&self, textures: &Assets<Texture>, uv: Vec4) -> Vec3 {
        match &self.textures.emission {
            None => self.emission,
            Some(t) => self.emission * t.lookup(textures, &SurfaceUv { uv, ..SurfaceUv::default() }).truncate(),
        }
    }

    /// The constant material this one is at `at`: each textured colour multiplied by its
    /// filtered texel (RGB; alpha is the textured-materials issue's). Untextured materials come
    /// back borrowed, uncopied: renderers call this per hit and per pixel.
    pub fn at(&self, textures: &Assets<Texture>, at: &SurfaceUv) -> Cow<'_, Material> {
        if !self.is_textured() {
            return Cow::Borrowed(self);
        }
        let look = |t: &TextureRef| t.lookup(textures, at).truncate();
        let mut out = *self;
        out.textures = MaterialTextures::default();
        if let Some(t) = &self.textures.base {
            let c = look(t);
            match &mut out.surface {
                Surface::Diffuse(d) => d.albedo *= c,
                Surface::BlinnPhong(b) => b.diffuse *= c,
                Surface::Pbr(p) => p.base_color *= c,
                Surface::Black | Surface::Conductor(_) | Surface::Dielectric(_) => {}
            }
        }
        if let (Some(t), Surface::BlinnPhong(b)) = (&self.textures.specular, &mut out.surface) {
            b.specular *= look(t);
        }
        if let Some(t) = &self.textures.emission {
            out.emission *= look(t);
        }
        Cow::Owned(out)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::material::microfacet::Ggx;
    use crate::material::{BlinnPhong, Conductor, Diffuse, Pbr, ShadingFrequency};
    use crate::texture::{ColorSpace, Sampler, UvSet, UvTransform};

    /// Each slot multiplies exactly its colour: base into Diffuse albedo, BlinnPhong diffuse and
    /// Pbr base colour; specular into BlinnPhong's; metals and glass have no base colour. The
    /// resolved material is constant (no textures left).
    #[test]
    fn slots_multiply_their_own_colours() {
        let mut textures = Assets::default();
        // One linear texel (0.2, 0.4, 0.6): a point lookup reads it anywhere.
        let texture = textures.add(Texture::from_rgba8(1, 1, vec![[51, 102, 153, 255]], ColorSpace::Linear).unwrap());
        let texel = Vec3::new(0.2, 0.4, 0.6);
        let reference =
            TextureRef { texture, uv_set: UvSet::Uv0, transform: UvTransform::IDENTITY, sampler: Sampler::default() };
        let with = |surface, base: bool, specular: bool| {
            let mut m = Material::reflective(surface, false, ShadingFrequency::Phong);
            if base {
                m.textures.set(ColorSlot::Base, reference);
            }
            if specular {
                m.textures.set(ColorSlot::Specular, reference);
            }
            m.at(&textures, &SurfaceUv::default()).into_owned()
        };
        let close = |a: Vec3, b: Vec3| a.abs_diff_eq(b, 1e-6);
        let Surface::Diffuse(d) = with(Surface::Diffuse(Diffuse { albedo: Vec3::splat(0.5) }), true, false).surface
        else {
            unreachable!()
        };
        assert!(close(d.albedo, 0.5 * texel), "{}", d.albedo);
        let plastic = BlinnPhong { diffuse: Vec3::ONE, specular: Vec3::splat(0.5), shininess: 20.0 };
        let resolved = with(Surface::BlinnPhong(plastic), true, true);
        let Surface::BlinnPhong(b) = resolved.surface else { unreachable!() };
        assert!(close(b.diffuse, texel) && close(b.specular, 0.5 * texel) && b.shininess == 20.0);
        assert!(!resolved.is_textured());
        let Surface::Pbr(p) =
            with(Surface::Pbr(Pbr { base_color: Vec3::ONE, metallic: 0.3, roughness: 0.7 }), true, false).surface
        else {
            unreachable!()
        };
        assert!(close(p.base_color, texel) && p.metallic == 0.3 && p.roughness == 0.7);
        let gold = Conductor { eta: Vec3::ONE, k: Vec3::ONE, ggx: Ggx { alpha_x: 0.1, alpha_y: 0.1 } };
        assert_eq!(with(Surface::Conductor(gold), true, false).surface, Surface::Conductor(gold));
    }
}
