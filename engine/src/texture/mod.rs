//! Textures: images decoded once (`load`), their mip pyramids (`mip`), and the filters every
//! renderer reads them through (`filter`, `ewa`), from a surface's uv and its footprint.
//!
//! One Rust definition of each filter lives here; the GPU twin mirrors it and is tested
//! against it. Colour textures are sRGB-decoded before filtering (`color_space`). Solid
//! textures (`solid`) are functions of the object-space point instead of images.
//!
//! A texture reference in a scene (RON):
//!
//! ```ron
//! albedo: Texture((file: "textures/checker.png", filter: Anisotropic, wrap: (u: Repeat, v: Clamp),
//!                  transform: (scale: (8, 8), rotation: 0, offset: (0, 0)), uv_set: Uv0)),
//! ```

mod color_space;
mod ewa;
mod filter;
mod footprint;
pub mod gpu;
mod image;
mod load;
pub mod mip;
mod reference;
pub mod solid;
mod uv_transform;
mod wrap;

#[cfg(test)]
mod tests;

pub use color_space::{ColorSpace, srgb_decode};
pub use ewa::ewa;
pub use filter::{
    DEFAULT_MAX_ANISOTROPY, Sampler, TextureFilter, anisotropic, bilinear, level_size, nearest, sample, trilinear,
    wrapped_texel,
};
pub use footprint::Footprint;
pub use image::{MAX_TEXTURE_SIZE, MipLevel, Texels, Texture, TextureError};
pub use load::{TextureLoadError, load_texture, texture_from_image};
pub use reference::{Channel, TextureRef, TextureSource, UvSet};
pub use solid::{SolidKind, SolidTexture};
pub use uv_transform::UvTransform;
pub use wrap::{Wrap, WrapMode};
