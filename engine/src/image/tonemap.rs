use glam::Vec3;

use crate::components::Tonemap;

/// Exposure (stops) then the tonemap curve: display-referred linear RGB in [0, 1].
pub fn display_rgb(radiance: Vec3, exposure: f32, tonemap: Tonemap) -> Vec3 {
    let x = radiance * exposure.exp2();
    match tonemap {
        Tonemap::None => x.clamp(Vec3::ZERO, Vec3::ONE),
        // Narkowicz 2015, "ACES Filmic Tone Mapping Curve": a rational fit of the ACES RRT+ODT.
        Tonemap::Aces => ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(Vec3::ZERO, Vec3::ONE),
    }
}

/// Rec.709 luminance of linear RGB.
pub fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The sRGB transfer function (IEC 61966-2-1), linear [0, 1] → encoded [0, 1].
pub fn srgb_encode(linear: f32) -> f32 {
    if linear <= 0.003_130_8 { 12.92 * linear } else { 1.055 * linear.powf(1.0 / 2.4) - 0.055 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_hit_their_end_points() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-6);
        assert_eq!(display_rgb(Vec3::splat(2.0), 0.0, Tonemap::None), Vec3::ONE);
        assert_eq!(display_rgb(Vec3::splat(0.25), 1.0, Tonemap::None), Vec3::splat(0.5));
        assert!(display_rgb(Vec3::splat(1e6), 0.0, Tonemap::Aces).abs_diff_eq(Vec3::ONE, 1e-6));
        assert!(display_rgb(Vec3::ZERO, 0.0, Tonemap::Aces).abs_diff_eq(Vec3::ZERO, 1e-6));
    }
}
