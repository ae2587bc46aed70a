//! The linear film and its output: EXR as plain linear radiance, PNG after exposure, tonemap and
//! the sRGB transfer curve; error metrics against a reference.

mod film;
mod metrics;
mod output;
mod tonemap;
mod trace_film;

pub use film::Film;
pub use metrics::{
    Comparison, FlipError, Metrics, compare, compare_displayed, compare_with_flip, display_srgb8, flip, flip_heatmap,
    psnr, rel_mse, rmse, ssim,
};
pub use output::{ImageWriteError, encode_png, read_image, write_exr, write_image, write_png, write_rgb8_png};
pub use tonemap::{display_rgb, luminance, srgb_encode};

/// The WGSL source of the display mapping (`tonemap.wgsl`); it needs `BSDF_WGSL` before it.
pub const TONEMAP_WGSL: &str = include_str!("tonemap.wgsl");

/// `TONEMAP_NONE` / `TONEMAP_ACES` in `tonemap.wgsl`.
pub fn tonemap_gpu_code(tonemap: crate::components::Tonemap) -> u32 {
    match tonemap {
        crate::components::Tonemap::None => 0,
        crate::components::Tonemap::Aces => 1,
    }
}
pub use trace_film::{FilmKey, TraceFilm, accumulate};
