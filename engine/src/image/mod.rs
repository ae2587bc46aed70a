//! The linear film and its output: EXR as plain linear radiance, PNG after exposure, tonemap and
//! the sRGB transfer curve; error metrics against a reference.

mod film;
mod metrics;
mod output;
mod tonemap;

pub use film::Film;
pub use metrics::{FlipError, display_srgb8, flip, rmse};
pub use output::{ImageWriteError, write_exr, write_image, write_png};
pub use tonemap::{display_rgb, luminance, srgb_encode};
