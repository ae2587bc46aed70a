//! A material parameter's texture: which image (or solid texture), which uv set, the uv
//! transform and the sampler. Lookups turn a surface's uv and its screen (or ray) derivatives into the texture's
//! own footprint here, in one place for every renderer.

use glam::{Vec2, Vec3, Vec4, Vec4Swizzles};
use serde::{Deserialize, Serialize};

use super::filter::{Sampler, sample};
use super::footprint::Footprint;
use super::image::Texture;
use super::solid::SolidTexture;
use super::uv_transform::UvTransform;
use crate::assets::{Assets, Handle};
use crate::material::SurfaceUv;

/// A mesh's uv set (glTF `TEXCOORD_0` / `TEXCOORD_1`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum UvSet {
    #[default]
    Uv0,
    Uv1,
}

impl UvSet {
    /// This set's uv (or derivative) of a pair written as `mesh::uv_pair` writes it: set 0 in
    /// xy, set 1 in zw.
    pub fn of(self, pair: Vec4) -> Vec2 {
        match self {
            UvSet::Uv0 => pair.xy(),
            UvSet::Uv1 => pair.zw(),
        }
    }

    /// A uv pair moving this set by `shift` and the other not at all.
    pub fn shift(self, shift: Vec2) -> Vec4 {
        match self {
            UvSet::Uv0 => Vec4::new(shift.x, shift.y, 0.0, 0.0),
            UvSet::Uv1 => Vec4::new(0.0, 0.0, shift.x, shift.y),
        }
    }
}

/// The channel a scalar parameter reads (glTF packs occlusion in R, roughness in G, metallic
/// in B); colour parameters read RGB and ignore it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Channel {
    #[default]
    R,
    G,
    B,
    A,
}

/// What a reference reads: an image through the mesh's uvs, or a solid texture at the
/// object-space point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TextureSource {
    Image(Handle<Texture>),
    Solid(SolidTexture),
}

/// A material parameter's texture. The uv set, transform and sampler are an image's; a solid
/// ignores them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureRef {
    pub source: TextureSource,
    pub uv_set: UvSet,
    pub transform: UvTransform,
    pub sampler: Sampler,
    pub channel: Channel,
}

impl TextureRef {
    /// `texture` through uv set 0, untransformed, with the default sampler and channel R.
    pub fn new(texture: Handle<Texture>) -> TextureRef {
        TextureRef::of(TextureSource::Image(texture))
    }

    /// The solid texture `solid` (channel R).
    pub fn solid(solid: SolidTexture) -> TextureRef {
        TextureRef::of(TextureSource::Solid(solid))
    }

    fn of(source: TextureSource) -> TextureRef {
        TextureRef {
            source,
            uv_set: UvSet::Uv0,
            transform: UvTransform::IDENTITY,
            sampler: Sampler::default(),
            channel: Channel::R,
        }
    }

    /// The image it reads, if it reads one.
    pub fn image(&self) -> Option<Handle<Texture>> {
        match self.source {
            TextureSource::Image(h) => Some(h),
            TextureSource::Solid(_) => None,
        }
    }
}

impl TextureRef {
    /// The footprint in the texture's uv space of a surface point with mesh uv `uv` and uv
    /// derivatives per pixel step `duv_dx`, `duv_dy`.
    pub fn footprint(&self, uv: Vec2, duv_dx: Vec2, duv_dy: Vec2) -> Footprint {
        let t = &self.transform;
        Footprint { uv: t.apply(uv), duv_dx: t.apply_vector(duv_dx), duv_dy: t.apply_vector(duv_dy) }
    }

    /// The filtered texel (linear RGBA) at a surface point, read through this reference's uv set
    /// (a solid's value at the point's object-space position, alpha 1).
    pub fn lookup(&self, textures: &Assets<Texture>, at: &SurfaceUv) -> Vec4 {
        match &self.source {
            TextureSource::Image(image) => {
                let set = self.uv_set;
                let footprint = self.footprint(set.of(at.uv), set.of(at.duv_dx), set.of(at.duv_dy));
                sample(textures.get(*image), &self.sampler, &footprint)
            }
            TextureSource::Solid(solid) => Vec3::splat(solid.value(at.object)).extend(1.0),
        }
    }
}
