//! A material's colour textures: each colour parameter (the base colour — `Diffuse` albedo,
//! `BlinnPhong` kd, `Pbr` base colour —, `BlinnPhong` ks, and emission) is a constant or a
//! texture times that constant (glTF's factor × texture). A renderer resolves them at a shading
//! point into a constant material (`Material::at`), so every BSDF stays texture-free and each
//! renderer looks textures up the one way `texture::sample` defines.

use glam::Vec2;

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
    let textured: Vec<_> = materials.iter().filter(|(_, m)| m.is_textured()).map(|(h, _)| h).collect();
    for &h in &textured {
        materials.get_mut(h).textures.set_filter(filter);
    }
    textured.len()
}

/// Takes every texture off every material, leaving their constants (the benchmarks' untextured
/// baseline of a textured scene); returns how many materials had textures.
pub fn strip_textures(materials: &mut Assets<Material>) -> usize {
    let textured: Vec<_> = materials.iter().filter(|(_, m)| m.is_textured()).map(|(h, _)| h).collect();
    for &h in &textured {
        materials.get_mut(h).textures = MaterialTextures::default();
    }
    textured.len()
}

/// Where on a surface a material is resolved: the mesh's uv and its derivatives per pixel step
/// (zero for a point lookup).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceUv {
    pub uv: Vec2,
    pub duv_dx: Vec2,
    pub duv_dy: Vec2,
}

impl Material {
    pub fn is_textured(&self) -> bool {
        !self.textures.is_empty()
    }

    /// The constant material this one is at `at`: each textured colour multiplied by its
    /// filtered texel (RGB; alpha is the textured-materials issue's). Untextured materials come
    /// back unchanged.
    pub fn at(&self, textures: &Assets<Texture>, at: &SurfaceUv) -> Material {
        if !self.is_textured() {
            return *self;
        }
        let look = |t: &TextureRef| t.lookup(textures, at.uv, at.duv_dx, at.duv_dy).truncate();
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
        out
    }
}
