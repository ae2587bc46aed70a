//! Texture files decoded with `image` (PNG, JPEG, Radiance HDR, OpenEXR). 8-bit images stay
//! 8-bit (their colour channels decoded through `color_space` at each fetch); 16-bit images
//! become f32 after decoding (sRGB ones through the curve, so the texture is then linear);
//! float images are linear f32 as stored.

use std::path::{Path, PathBuf};

use glam::Vec4;
use image::DynamicImage;

use super::color_space::{ColorSpace, srgb_decode};
use super::image::{Texture, TextureError};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextureLoadError {
    #[error("{}: {message}", path.display())]
    Decode { path: PathBuf, message: String },
    #[error("{}: {source}", path.display())]
    Invalid { path: PathBuf, source: TextureError },
}

/// Reads and decodes the image at `path`; `color_space` is how an 8- or 16-bit image's colour
/// channels are encoded (float images are linear whatever it says).
pub fn load_texture(path: &Path, color_space: ColorSpace) -> Result<Texture, TextureLoadError> {
    let decoded = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|e| TextureLoadError::Decode { path: path.to_owned(), message: e.to_string() })?
        .decode()
        .map_err(|e| TextureLoadError::Decode { path: path.to_owned(), message: e.to_string() })?;
    texture_from_image(decoded, color_space)
        .map_err(|source| TextureLoadError::Invalid { path: path.to_owned(), source })
}

/// A decoded image as a texture (see the module doc for which storage each kind gets).
pub fn texture_from_image(decoded: DynamicImage, color_space: ColorSpace) -> Result<Texture, TextureError> {
    let (width, height) = (decoded.width(), decoded.height());
    match decoded {
        DynamicImage::ImageLuma8(_)
        | DynamicImage::ImageLumaA8(_)
        | DynamicImage::ImageRgb8(_)
        | DynamicImage::ImageRgba8(_) => {
            let texels = decoded.into_rgba8().pixels().map(|p| p.0).collect();
            Texture::from_rgba8(width, height, texels, color_space)
        }
        DynamicImage::ImageRgb32F(_) | DynamicImage::ImageRgba32F(_) => {
            let texels = decoded.into_rgba32f().pixels().map(|p| Vec4::from_array(p.0)).collect();
            Texture::from_rgba_f32(width, height, texels)
        }
        // 16-bit and any other layout: through 16 bits a channel, decoded to linear floats.
        other => {
            let decode = |code: u16| {
                let v = code as f32 / 65535.0;
                if color_space == ColorSpace::Srgb { srgb_decode(v) } else { v }
            };
            let texels = other
                .into_rgba16()
                .pixels()
                .map(|p| Vec4::new(decode(p.0[0]), decode(p.0[1]), decode(p.0[2]), p.0[3] as f32 / 65535.0))
                .collect();
            Texture::from_rgba_f32(width, height, texels)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("candela-texture-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn png_stays_eight_bit_and_exr_is_float() {
        let png = temp("grey.png");
        image::GrayImage::from_raw(2, 1, vec![0, 188]).unwrap().save(&png).unwrap();
        let t = load_texture(&png, ColorSpace::Srgb).unwrap();
        assert_eq!(t.bytes(), 4 * 3);
        // sRGB code 188 is linear 0.503 (IEC 61966-2-1), alpha 1 where the file has none.
        assert!((t.texel(0, 1, 0).x - 0.503).abs() < 1e-3);
        assert_eq!(t.texel(0, 1, 0).w, 1.0);

        let exr = temp("hdr.exr");
        image::Rgb32FImage::from_raw(1, 1, vec![4.0, 0.5, 0.25]).unwrap().save(&exr).unwrap();
        let f = load_texture(&exr, ColorSpace::Srgb).unwrap();
        assert_eq!(f.color_space(), ColorSpace::Linear);
        assert_eq!(f.texel(0, 0, 0), Vec4::new(4.0, 0.5, 0.25, 1.0));
    }

    #[test]
    fn sixteen_bit_srgb_decodes_to_linear_floats() {
        let png = temp("deep.png");
        image::ImageBuffer::<image::Luma<u16>, _>::from_raw(1, 1, vec![32768u16]).unwrap().save(&png).unwrap();
        let t = load_texture(&png, ColorSpace::Srgb).unwrap();
        assert_eq!(t.color_space(), ColorSpace::Linear);
        assert!((t.texel(0, 0, 0).x - srgb_decode(32768.0 / 65535.0)).abs() < 1e-6);
    }

    #[test]
    fn unreadable_files_name_their_path() {
        let missing = temp("missing.png");
        let err = load_texture(&missing, ColorSpace::Srgb).unwrap_err().to_string();
        assert!(err.contains("missing.png"), "{err}");
        let junk = temp("junk.png");
        std::fs::write(&junk, b"not an image").unwrap();
        let err = load_texture(&junk, ColorSpace::Srgb).unwrap_err().to_string();
        assert!(err.contains("junk.png"), "{err}");
    }
}
