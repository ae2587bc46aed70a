//! A texture: an image with its mip pyramid, in linear values once fetched. 8-bit images stay
//! 8 bits a channel in memory (4 bytes a texel at every level, sRGB codes for colour textures);
//! float images (HDR, EXR) keep f32 channels. Every image is held as RGBA: grey and RGB sources
//! are widened when decoded, alpha 1 where they have none.

use glam::Vec4;

use super::color_space::ColorSpace;
use super::mip;

/// The largest width or height accepted: 16384 is what every wgpu adapter offers for a 2D
/// texture (`max_texture_dimension_2d`), and an image past it is almost surely a mistake.
pub const MAX_TEXTURE_SIZE: u32 = 16384;

/// One level's texels, row-major from the top row (uv (0, 0) is the image's top-left corner,
/// as in glTF).
#[derive(Clone, Debug, PartialEq)]
pub enum Texels {
    Rgba8(Vec<[u8; 4]>),
    RgbaF32(Vec<Vec4>),
}

/// One level of the pyramid.
#[derive(Clone, Debug, PartialEq)]
pub struct MipLevel {
    pub width: u32,
    pub height: u32,
    pub texels: Texels,
}

/// A texture asset: its levels (0 is the full image) and the encoding of its colour channels.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Shared, so a copy of the texture (a tracer's scene, a GPU upload) costs a pointer.
    levels: std::sync::Arc<[MipLevel]>,
    color_space: ColorSpace,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextureError {
    #[error("the image is {width}×{height}; a texture needs at least one texel")]
    Empty { width: u32, height: u32 },
    #[error("the image is {width}×{height}, past the largest texture side of {MAX_TEXTURE_SIZE}")]
    TooLarge { width: u32, height: u32 },
    #[error("{got} texels given for a {width}×{height} image")]
    LengthMismatch { got: usize, width: u32, height: u32 },
    #[error("texel ({x}, {y}) is not finite")]
    NonFinite { x: u32, y: u32 },
}

fn check_size(width: u32, height: u32, got: usize) -> Result<(), TextureError> {
    if width == 0 || height == 0 {
        return Err(TextureError::Empty { width, height });
    }
    if width > MAX_TEXTURE_SIZE || height > MAX_TEXTURE_SIZE {
        return Err(TextureError::TooLarge { width, height });
    }
    if got != width as usize * height as usize {
        return Err(TextureError::LengthMismatch { got, width, height });
    }
    Ok(())
}

impl Texture {
    /// An 8-bit texture; `color_space` says how its RGB codes decode (alpha is linear).
    pub fn from_rgba8(
        width: u32,
        height: u32,
        texels: Vec<[u8; 4]>,
        color_space: ColorSpace,
    ) -> Result<Texture, TextureError> {
        check_size(width, height, texels.len())?;
        let linear: Vec<Vec4> = texels.iter().map(|&t| decode8(t, color_space)).collect();
        let mut levels = vec![MipLevel { width, height, texels: Texels::Rgba8(texels) }];
        let quantise = |values: Vec<Vec4>| Texels::Rgba8(values.into_iter().map(|v| encode8(v, color_space)).collect());
        build_levels(&mut levels, linear, quantise);
        Ok(Texture { levels: levels.into(), color_space })
    }

    /// A float texture (linear values; HDR radiance may exceed 1).
    pub fn from_rgba_f32(width: u32, height: u32, texels: Vec<Vec4>) -> Result<Texture, TextureError> {
        check_size(width, height, texels.len())?;
        if let Some(i) = texels.iter().position(|t| !t.is_finite()) {
            return Err(TextureError::NonFinite { x: i as u32 % width, y: i as u32 / width });
        }
        let mut levels = vec![MipLevel { width, height, texels: Texels::RgbaF32(texels.clone()) }];
        build_levels(&mut levels, texels, Texels::RgbaF32);
        Ok(Texture { levels: levels.into(), color_space: ColorSpace::Linear })
    }

    pub fn width(&self) -> u32 {
        self.levels[0].width
    }

    pub fn height(&self) -> u32 {
        self.levels[0].height
    }

    pub fn color_space(&self) -> ColorSpace {
        self.color_space
    }

    /// The pyramid, level 0 first, down to 1×1.
    pub fn levels(&self) -> &[MipLevel] {
        &self.levels
    }

    /// Level `level`'s texel (x, y) as linear RGBA. Preconditions: the level exists and the
    /// texel is inside it (wrap modes resolve coordinates before this).
    pub fn texel(&self, level: usize, x: u32, y: u32) -> Vec4 {
        let l = &self.levels[level];
        debug_assert!(x < l.width && y < l.height, "texel ({x}, {y}) outside {}×{}", l.width, l.height);
        let i = (y * l.width + x) as usize;
        match &l.texels {
            Texels::Rgba8(t) => decode8(t[i], self.color_space),
            Texels::RgbaF32(t) => t[i],
        }
    }

    /// Bytes the texels take, every level (what the memory estimate and the GPU pool count).
    pub fn bytes(&self) -> u64 {
        self.levels
            .iter()
            .map(|l| match &l.texels {
                Texels::Rgba8(t) => 4 * t.len() as u64,
                Texels::RgbaF32(t) => 16 * t.len() as u64,
            })
            .sum()
    }
}

fn decode8(t: [u8; 4], space: ColorSpace) -> Vec4 {
    Vec4::new(space.decode8(t[0]), space.decode8(t[1]), space.decode8(t[2]), t[3] as f32 / 255.0)
}

fn encode8(v: Vec4, space: ColorSpace) -> [u8; 4] {
    [space.encode8(v.x), space.encode8(v.y), space.encode8(v.z), ColorSpace::Linear.encode8(v.w)]
}

/// Appends levels 1.. to `levels`, reducing `linear` (level 0's values) down to 1×1 and storing
/// each level through `store`.
fn build_levels(levels: &mut Vec<MipLevel>, linear: Vec<Vec4>, store: impl Fn(Vec<Vec4>) -> Texels) {
    let (mut width, mut height, mut values) = (levels[0].width, levels[0].height, linear);
    while width > 1 || height > 1 {
        (width, height, values) = mip::reduce(width, height, &values);
        levels.push(MipLevel { width, height, texels: store(values.clone()) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_images_are_refused() {
        assert!(matches!(Texture::from_rgba8(0, 4, vec![], ColorSpace::Srgb), Err(TextureError::Empty { .. })));
        assert!(matches!(
            Texture::from_rgba8(2, 2, vec![[0; 4]; 3], ColorSpace::Srgb),
            Err(TextureError::LengthMismatch { got: 3, .. })
        ));
        let mut t = vec![Vec4::ONE; 4];
        t[3].x = f32::NAN;
        assert_eq!(Texture::from_rgba_f32(2, 2, t), Err(TextureError::NonFinite { x: 1, y: 1 }));
        assert!(matches!(
            Texture::from_rgba8(MAX_TEXTURE_SIZE + 1, 1, vec![[0; 4]; MAX_TEXTURE_SIZE as usize + 1], ColorSpace::Srgb),
            Err(TextureError::TooLarge { .. })
        ));
    }

    /// A 0/255 checker's last level is its linear mean, 0.5, because levels average decoded
    /// values; the one-code error bound is the sRGB step at linear 0.5 (code 188 of 255):
    /// d(linear)/d(code) ≈ 1.52/255 = 0.006, half of which rounding can add.
    #[test]
    fn an_srgb_checker_averages_in_linear() {
        let texels = (0..64).map(|i| if (i % 8 + i / 8) % 2 == 0 { [0, 0, 0, 255] } else { [255; 4] }).collect();
        let t = Texture::from_rgba8(8, 8, texels, ColorSpace::Srgb).unwrap();
        assert_eq!(t.levels().len(), 4);
        let top = t.texel(3, 0, 0);
        // Derived: half an sRGB code step at linear 0.5 (0.006 / 2, see above).
        assert!((top.x - 0.5).abs() < 0.003, "{top}");
        assert_eq!(top.w, 1.0);
        // The same codes read as data average to code 128 (0.502).
        let data = (0..64).map(|i| if (i % 8 + i / 8) % 2 == 0 { [0, 0, 0, 255] } else { [255; 4] }).collect();
        let d = Texture::from_rgba8(8, 8, data, ColorSpace::Linear).unwrap();
        // Derived: code 128 reads 0.50196, half a linear step (1/510 = 0.002) from 0.5; 0.003 as above.
        assert!((d.texel(3, 0, 0).x - 0.5).abs() < 0.003);
    }

    #[test]
    fn bytes_count_every_level() {
        let t = Texture::from_rgba8(4, 4, vec![[1; 4]; 16], ColorSpace::Srgb).unwrap();
        assert_eq!(t.bytes(), 4 * (16 + 4 + 1));
        let f = Texture::from_rgba_f32(2, 1, vec![Vec4::ONE; 2]).unwrap();
        assert_eq!(f.bytes(), 16 * 3);
    }
}
