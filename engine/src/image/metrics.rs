//! Image error metrics of a test image against a reference: on linear radiance RMSE and relMSE
//! (pbrt's), on the images as displayed PSNR, SSIM and FLIP (NVIDIA's perceptual difference,
//! through the `nv-flip` crate).
//!
//! `compare(&reference, &test)` gives them all at the default display (exposure 0, ACES);
//! `compare_displayed` takes the camera's.

use glam::Vec3;

use super::Film;
use super::tonemap::{display_rgb, luminance, srgb_encode};
use crate::components::Tonemap;

/// What a viewer sees: exposure, tonemap and sRGB encoding at 8 bits (as PNG output).
pub fn display_srgb8(film: &Film, exposure: f32, tonemap: Tonemap) -> Vec<u8> {
    quantized(&displayed(film, exposure, tonemap))
}

/// Displayed values at 8 bits per channel.
fn quantized(displayed: &[Vec3]) -> Vec<u8> {
    displayed.iter().flat_map(|c| c.to_array()).map(|c| (c * 255.0 + 0.5) as u8).collect()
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
    let (a, b) = (displayed(reference, exposure, tonemap), displayed(test, exposure, tonemap));
    flip_of_displayed(&a, &b, reference.width(), reference.height())
}

/// FLIP of two images already displayed (`displayed`), quantised to 8 bits as a viewer sees them.
fn flip_of_displayed(reference: &[Vec3], test: &[Vec3], w: u32, h: u32) -> FlipError {
    let a = nv_flip::FlipImageRgb8::with_data(w, h, &quantized(reference));
    let b = nv_flip::FlipImageRgb8::with_data(w, h, &quantized(test));
    let map = nv_flip::flip(a, b, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mean = nv_flip::FlipPool::from_image(&map).mean();
    FlipError { width: w, height: h, per_pixel: map.to_vec(), mean }
}

/// The mean over pixels and channels of `f(reference, test)` per pixel.
fn mean_per_channel(reference: &Film, test: &Film, what: &str, f: impl Fn(Vec3, Vec3) -> Vec3) -> f64 {
    assert_eq!((reference.width(), reference.height()), (test.width(), test.height()), "{what} needs equal sizes");
    let sum: f64 = reference
        .pixels()
        .iter()
        .zip(test.pixels())
        .map(|(r, t)| {
            let v = f(*r, *t);
            (v.x as f64) + (v.y as f64) + (v.z as f64)
        })
        .sum();
    sum / (3 * reference.pixels().len()).max(1) as f64
}

/// Root-mean-square difference of linear radiance over all pixels and channels.
pub fn rmse(reference: &Film, test: &Film) -> f32 {
    mean_per_channel(reference, test, "RMSE", |r, t| (t - r) * (t - r)).sqrt() as f32
}

/// pbrt's relative MSE: mean over pixels and channels of (test − ref)² / (ref² + 0.01); the
/// 0.01 keeps black reference pixels from dominating.
pub fn rel_mse(reference: &Film, test: &Film) -> f32 {
    mean_per_channel(reference, test, "relMSE", |r, t| (t - r) * (t - r) / (r * r + 0.01)) as f32
}

/// Display-referred values in [0, 1] after exposure, tonemap and sRGB encoding, unquantised.
fn displayed(film: &Film, exposure: f32, tonemap: Tonemap) -> Vec<Vec3> {
    film.pixels().iter().map(|&p| display_rgb(p, exposure, tonemap).map(srgb_encode)).collect()
}

/// Peak signal-to-noise ratio (dB) of displayed images with peak 1: 10·log₁₀(1 / MSE).
/// Identical images give +∞.
pub fn psnr(reference: &[Vec3], test: &[Vec3]) -> f32 {
    let mse: f64 = reference.iter().zip(test).map(|(a, b)| (*a - *b).length_squared() as f64).sum::<f64>()
        / (3 * reference.len()).max(1) as f64;
    (10.0 * (1.0 / mse).log10()) as f32
}

/// Mean structural similarity (Wang et al. 2004) of the displayed images' Rec.709 luma, with the
/// paper's constants: an 11×11 Gaussian window of σ = 1.5 (clamped at the borders),
/// C₁ = (0.01)², C₂ = (0.03)² for a dynamic range of 1.
pub fn ssim(reference: &[Vec3], test: &[Vec3], width: u32, height: u32) -> f32 {
    let (w, h) = (width as usize, height as usize);
    let luma = |img: &[Vec3]| -> Vec<f32> { img.iter().map(|&c| luminance(c)).collect() };
    let (a, b) = (luma(reference), luma(test));
    let kernel: Vec<f32> = {
        let k: Vec<f32> = (-5..=5).map(|i: i32| (-((i * i) as f32) / (2.0 * 1.5 * 1.5)).exp()).collect();
        let sum: f32 = k.iter().sum();
        k.into_iter().map(|v| v / sum).collect()
    };
    // Separable Gaussian blur with clamped borders.
    let blur = |img: &[f32]| -> Vec<f32> {
        let mut tmp = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                tmp[y * w + x] = (0..11)
                    .map(|k| kernel[k] * img[y * w + (x as i64 + k as i64 - 5).clamp(0, w as i64 - 1) as usize])
                    .sum();
            }
        }
        let mut out = vec![0.0; w * h];
        for y in 0..h {
            for x in 0..w {
                out[y * w + x] = (0..11)
                    .map(|k| kernel[k] * tmp[(y as i64 + k as i64 - 5).clamp(0, h as i64 - 1) as usize * w + x])
                    .sum();
            }
        }
        out
    };
    let product = |p: &[f32], q: &[f32]| -> Vec<f32> { p.iter().zip(q).map(|(x, y)| x * y).collect() };
    let (mu_a, mu_b) = (blur(&a), blur(&b));
    let (aa, bb, ab) = (blur(&product(&a, &a)), blur(&product(&b, &b)), blur(&product(&a, &b)));
    let (c1, c2) = (0.01f32 * 0.01, 0.03f32 * 0.03);
    let sum: f64 = (0..w * h)
        .map(|i| {
            let (ma, mb) = (mu_a[i], mu_b[i]);
            let (va, vb, cov) = (aa[i] - ma * ma, bb[i] - mb * mb, ab[i] - ma * mb);
            (((2.0 * ma * mb + c1) * (2.0 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2))) as f64
        })
        .sum();
    (sum / (w * h).max(1) as f64) as f32
}

/// Every metric of `test` against `reference`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Metrics {
    pub rmse: f32,
    pub rel_mse: f32,
    /// dB; +∞ for identical images (serialised as null).
    pub psnr: f32,
    pub ssim: f32,
    pub flip_mean: f32,
    pub flip_p95: f32,
    pub flip_max: f32,
}

/// `compare_displayed` at exposure 0 with the ACES tonemap (the default camera's display).
pub fn compare(reference: &Film, test: &Film) -> Metrics {
    compare_displayed(reference, test, 0.0, Tonemap::Aces)
}

/// All metrics, the displayed ones (PSNR, SSIM, FLIP) after `exposure` and `tonemap`.
pub fn compare_displayed(reference: &Film, test: &Film, exposure: f32, tonemap: Tonemap) -> Metrics {
    compare_with_flip(reference, test, exposure, tonemap).metrics
}

/// The metrics of a test image against a reference, and the FLIP error image they came from.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub metrics: Metrics,
    pub flip: FlipError,
}

/// The metrics and the FLIP error image they came from.
pub fn compare_with_flip(reference: &Film, test: &Film, exposure: f32, tonemap: Tonemap) -> Comparison {
    assert_eq!((reference.width(), reference.height()), (test.width(), test.height()), "metrics need equal sizes");
    let (a, b) = (displayed(reference, exposure, tonemap), displayed(test, exposure, tonemap));
    let f = flip_of_displayed(&a, &b, reference.width(), reference.height());
    let mut sorted = f.per_pixel.clone();
    sorted.sort_by(f32::total_cmp);
    let p95 = sorted.get(((sorted.len() as f32 * 0.95) as usize).min(sorted.len().saturating_sub(1))).copied();
    let metrics = Metrics {
        rmse: rmse(reference, test),
        rel_mse: rel_mse(reference, test),
        psnr: psnr(&a, &b),
        ssim: ssim(&a, &b, reference.width(), reference.height()),
        flip_mean: f.mean,
        flip_p95: p95.unwrap_or(0.0),
        flip_max: sorted.last().copied().unwrap_or(0.0),
    };
    Comparison { metrics, flip: f }
}

/// The FLIP error image coloured with FLIP's magma map, 8-bit RGB.
pub fn flip_heatmap(error: &FlipError) -> Vec<u8> {
    let image = nv_flip::FlipImageFloat::with_data(error.width, error.height, &error.per_pixel);
    image.apply_color_lut(&nv_flip::magma_lut()).to_vec()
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
        assert_eq!(compare(&a, &a).flip_max, 0.0);
        let b = film(64, 48, |x, y| if x > 32 { Vec3::ONE } else { a.get(x, y) });
        let e = flip(&a, &b, 0.0, Tonemap::None);
        assert!(e.mean > 0.1, "{}", e.mean);
        assert!(e.per_pixel[10] < e.per_pixel[60], "the error sits where the change is");
    }

    #[test]
    fn psnr_and_ssim_give_their_known_answers() {
        // Half the pixels black against white: MSE 0.5, PSNR 10·log₁₀ 2 = 3.0103 dB.
        let white = film(16, 16, |_, _| Vec3::ONE);
        let half = film(16, 16, |x, _| if x < 8 { Vec3::ZERO } else { Vec3::ONE });
        let m = compare_displayed(&white, &half, 0.0, Tonemap::None);
        assert!((m.psnr - 3.0103).abs() < 1e-3, "{}", m.psnr);
        assert_eq!(compare_displayed(&white, &white, 0.0, Tonemap::None).psnr, f32::INFINITY);
        // Constant images: SSIM = (2·μa·μb + C₁)/(μa² + μb² + C₁) (the contrast term is 1).
        // Displayed 0.5 and 0.25 are sRGB codes of these linear values.
        let (la, lb) = (0.214_041_14, 0.050_876_09);
        let a = film(32, 32, |_, _| Vec3::splat(la));
        let b = film(32, 32, |_, _| Vec3::splat(lb));
        let m = compare_displayed(&a, &b, 0.0, Tonemap::None);
        let expected = (2.0 * 0.5 * 0.25 + 1e-4) / (0.25 + 0.0625 + 1e-4);
        assert!((m.ssim - expected).abs() < 2e-4, "{} vs {expected}", m.ssim);
        assert!((compare(&a, &a).ssim - 1.0).abs() < 1e-6);
        // Noise lowers SSIM below 1 even at the same mean.
        let noisy = film(32, 32, |x, y| Vec3::splat(if (x + y) % 2 == 0 { 0.1 } else { 0.35 }));
        assert!(compare_displayed(&a, &noisy, 0.0, Tonemap::None).ssim < 0.5);
    }

    #[test]
    fn rel_mse_is_relative() {
        let a = film(4, 4, |_, _| Vec3::splat(10.0));
        let b = film(4, 4, |_, _| Vec3::splat(11.0));
        // (1)² / (100 + 0.01)
        assert!((rel_mse(&a, &b) - 1.0 / 100.01).abs() < 1e-7);
    }

    #[test]
    fn rmse_of_a_constant_offset_is_the_offset() {
        let a = film(8, 8, |_, _| Vec3::splat(0.25));
        let b = film(8, 8, |_, _| Vec3::splat(0.75));
        assert!((rmse(&a, &b) - 0.5).abs() < 1e-6);
    }
}
