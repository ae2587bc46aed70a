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
pub use trace_film::{FilmKey, TraceFilm, accumulate};
