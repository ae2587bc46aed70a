//! Image error metrics: FLIP (NVIDIA's perceptual difference, through the `nv-flip` crate) on
//! the images as displayed, and RMSE on linear radiance.

use glam::Vec3;

use super::Film;
use super::tonemap::{display_rgb, srgb_encode};
use crate::components::Tonemap;

/// What a viewer sees: exposure, tonemap and sRGB encoding at 8 bits (as PNG output).
pub fn display_srgb8(film: &Film, exposure: f32, tonemap: Tonemap) -> Vec<u8> {
    film.pixels()
        .iter()
        .flat_map(|&p| display_rgb(p, exposure, tonemap).to_array())
        .map(|c| (srgb_encode(c) * 255.0 + 0.5) as u8)
        .collect()
}

/// A FLIP error image, one value in [0, 1] per pixel, and its mean.
#[derive(Clone, Debug)]
pub struct FlipError {
    pub width: u32,
    pub height: u32,
    pub per_pixel: Vec<f32>,
    pub mean: f32,
}

/// LDR-FLIP of `test` against `reference`, both displayed with `exposure` and `tonemap`, at
/// FLIP's default viewing conditions (0.7 m from a 0.7 m wide 4K monitor: 67 pixels per degree).
///
/// Panics if the sizes differ (a caller's bug, not bad input).
pub fn flip(reference: &Film, test: &Film, exposure: f32, tonemap: Tonemap) -> FlipError {
    assert_eq!((reference.width(), reference.height()), (test.width(), test.height()), "FLIP needs equal sizes");
    let (w, h) = (reference.width(), reference.height());
    let a = nv_flip::FlipImageRgb8::with_data(w, h, &display_srgb8(reference, exposure, tonemap));
    let b = nv_flip::FlipImageRgb8::with_data(w, h, &display_srgb8(test, exposure, tonemap));
    let map = nv_flip::flip(a, b, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&map).mean();
    FlipError { width: w, height: h, per_pixel: map.to_vec(), mean }
}

/// Root-mean-square difference of linear radiance over all pixels and channels.
pub fn rmse(reference: &Film, test: &Film) -> f32 {
    assert_eq!((reference.width(), reference.height()), (test.width(), test.height()), "RMSE needs equal sizes");
    let sum: f64 = reference
        .pixels()
        .iter()
        .zip(test.pixels())
        .map(|(a, b)| {
            let d: Vec3 = *a - *b;
            d.length_squared() as f64
        })
        .sum();
    (sum / (3 * reference.pixels().len()).max(1) as f64).sqrt() as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film(w: u32, h: u32, f: impl Fn(u32, u32) -> Vec3) -> Film {
        let mut film = Film::new(w, h);
        for y in 0..h {
            for x in 0..w {
                film.pixels_mut()[(y * w + x) as usize] = f(x, y);
            }
        }
        film
    }

    #[test]
    fn identical_images_have_zero_flip_and_a_changed_one_does_not() {
        let a = film(64, 48, |x, y| Vec3::new(x as f32 / 64.0, y as f32 / 48.0, 0.3));
        assert_eq!(flip(&a, &a, 0.0, Tonemap::None).mean, 0.0);
        let b = film(64, 48, |x, y| if x > 32 { Vec3::ONE } else { a.get(x, y) });
        let e = flip(&a, &b, 0.0, Tonemap::None);
        assert!(e.mean > 0.1, "{}", e.mean);
        assert!(e.per_pixel[10] < e.per_pixel[60], "the error sits where the change is");
    }

    #[test]
    fn rmse_of_a_constant_offset_is_the_offset() {
        let a = film(8, 8, |_, _| Vec3::splat(0.25));
        let b = film(8, 8, |_, _| Vec3::splat(0.75));
        assert!((rmse(&a, &b) - 0.5).abs() < 1e-6);
    }
}
