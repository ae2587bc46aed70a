//! A material parameter's texture: which texture, which uv set, the uv transform and the
//! sampler. Lookups turn a surface's uv and its screen (or ray) derivatives into the texture's
//! own footprint here, in one place for every renderer.

use glam::{Vec2, Vec4};
use serde::{Deserialize, Serialize};

use super::filter::{Sampler, sample};
use super::footprint::Footprint;
use super::image::Texture;
use super::uv_transform::UvTransform;
use crate::assets::{Assets, Handle};

/// A mesh's uv set (glTF `TEXCOORD_0` / `TEXCOORD_1`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum UvSet {
    #[default]
    Uv0,
    Uv1,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureRef {
    pub texture: Handle<Texture>,
    pub uv_set: UvSet,
    pub transform: UvTransform,
    pub sampler: Sampler,
}

impl TextureRef {
    /// The footprint in the texture's uv space of a surface point with mesh uv `uv` and uv
    /// derivatives per pixel step `duv_dx`, `duv_dy`.
    pub fn footprint(&self, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> Footprint {
        let t = &self.transform;
        Footprint { uv: t.apply(uv), duv_dx: t.apply_vector(duv_dx), duv_dy: t.apply_vector(duv_dy) }
    }

    /// The filtered texel (linear RGBA) at that surface point.
    pub fn lookup(&self, textures: &Assets<Texture>, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> Vec4 {
        sample(textures.get(self.texture), &self.sampler, &self.footprint(uv, duv_dx, duv_dy))
    }
}
