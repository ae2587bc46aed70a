//! How a texture's stored numbers map to linear values: colour textures (albedo, base colour,
//! emission) are sRGB-encoded and decoded **before** any filtering, so a minified checker of
//! black and white averages to linear 0.5, not to sRGB 0.5 (linear 0.214); data textures
//! (normal, roughness/metallic, occlusion, height) are linear as stored.

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::image::srgb_encode;

/// The encoding of a texture's colour channels (alpha is always linear).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ColorSpace {
    /// sRGB transfer curve (IEC 61966-2-1): colour textures.
    #[default]
    Srgb,
    /// Stored values are linear: data textures and float (HDR, EXR) images.
    Linear,
}

/// The sRGB decoding curve, encoded [0, 1] → linear [0, 1].
pub fn srgb_decode(encoded: f32) -> f32 {
    if encoded <= 0.040_45 { encoded / 12.92 } else { ((encoded + 0.055) / 1.055).powf(2.4) }
}

/// Linear values of the 256 8-bit sRGB codes: an 8-bit colour texel decodes by lookup.
static SRGB8_TO_LINEAR: LazyLock<[f32; 256]> = LazyLock::new(|| std::array::from_fn(|i| srgb_decode(i as f32 / 255.0)));

impl ColorSpace {
    /// The linear value of one 8-bit colour channel.
    pub fn decode8(self, code: u8) -> f32 {
        match self {
            ColorSpace::Srgb => SRGB8_TO_LINEAR[code as usize],
            ColorSpace::Linear => code as f32 / 255.0,
        }
    }

    /// The nearest 8-bit code of a linear value (clamped to [0, 1]).
    pub fn encode8(self, linear: f32) -> u8 {
        let v = linear.clamp(0.0, 1.0);
        let encoded = match self {
            ColorSpace::Srgb => srgb_encode(v),
            ColorSpace::Linear => v,
        };
        (encoded * 255.0).round() as u8
    }

    /// The table of `decode8` for every code (what a GPU twin uploads).
    pub fn decode8_table(self) -> [f32; 256] {
        std::array::from_fn(|i| self.decode8(i as u8))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_codes_round_trip() {
        for code in 0..=255u8 {
            assert_eq!(ColorSpace::Srgb.encode8(ColorSpace::Srgb.decode8(code)), code);
            assert_eq!(ColorSpace::Linear.encode8(ColorSpace::Linear.decode8(code)), code);
        }
    }

    #[test]
    fn srgb_decode_inverts_encode() {
        for i in 0..=100 {
            let x = i as f32 / 100.0;
            // 1e-6: f32 powf round trip near 1.
            assert!((srgb_decode(srgb_encode(x)) - x).abs() < 1e-6, "{x}");
        }
        // The curve's mid-grey: sRGB 0.5 is linear 0.214 (IEC 61966-2-1).
        assert!((srgb_decode(0.5) - 0.214_041).abs() < 1e-5);
    }
}
