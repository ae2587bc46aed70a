use std::path::{Path, PathBuf};

use super::Film;
use crate::components::Tonemap;

#[derive(Debug, thiserror::Error)]
pub enum ImageWriteError {
    #[error("{path}: {message}")]
    Write { path: PathBuf, message: String },
    #[error("{path}: unknown image extension (expected .png or .exr)")]
    UnknownFormat { path: PathBuf },
    #[error("{path}: {message}")]
    Read { path: PathBuf, message: String },
}

/// 8-bit RGB pixels as a PNG file.
pub fn write_rgb8_png(data: &[u8], width: u32, height: u32, path: &Path) -> Result<(), ImageWriteError> {
    let image = ::image::RgbImage::from_raw(width, height, data.to_vec()).expect("buffer matches size");
    save(::image::DynamicImage::ImageRgb8(image), path)
}

/// 8-bit RGB pixels encoded as PNG in memory (for pages that inline their images).
pub fn encode_png(data: &[u8], width: u32, height: u32) -> Vec<u8> {
    use ::image::ImageEncoder;
    let mut out = Vec::new();
    ::image::codecs::png::PngEncoder::new(&mut out)
        .write_image(data, width, height, ::image::ExtendedColorType::Rgb8)
        .expect("encoding to memory cannot fail for a matching buffer");
    out
}

/// A linear-radiance image (EXR, or any format the image crate reads, taken as linear).
pub fn read_image(path: &Path) -> Result<Film, ImageWriteError> {
    let image =
        ::image::open(path).map_err(|e| ImageWriteError::Read { path: path.to_owned(), message: e.to_string() })?;
    let rgb = image.to_rgb32f();
    let mut film = Film::new(rgb.width(), rgb.height());
    for (dst, src) in film.pixels_mut().iter_mut().zip(rgb.pixels()) {
        *dst = glam::Vec3::from_array(src.0);
    }
    Ok(film)
}

/// Writes the film as PNG or EXR, chosen by the file extension.
pub fn write_image(film: &Film, path: &Path, exposure: f32, tonemap: Tonemap) -> Result<(), ImageWriteError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("png") => write_png(film, path, exposure, tonemap),
        Some("exr") => write_exr(film, path),
        _ => Err(ImageWriteError::UnknownFormat { path: path.to_owned() }),
    }
}

/// Linear radiance, 32-bit float RGB.
pub fn write_exr(film: &Film, path: &Path) -> Result<(), ImageWriteError> {
    let data: Vec<f32> = film.pixels().iter().flat_map(|p| p.to_array()).collect();
    let image = ::image::Rgb32FImage::from_raw(film.width(), film.height(), data).expect("buffer matches size");
    save(::image::DynamicImage::ImageRgb32F(image), path)
}

/// Exposure → tonemap → sRGB, 8 bits per channel.
pub fn write_png(film: &Film, path: &Path, exposure: f32, tonemap: Tonemap) -> Result<(), ImageWriteError> {
    write_rgb8_png(&super::display_srgb8(film, exposure, tonemap), film.width(), film.height(), path)
}

fn save(image: ::image::DynamicImage, path: &Path) -> Result<(), ImageWriteError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| ImageWriteError::Write { path: path.to_owned(), message: e.to_string() })?;
    }
    let write_error = |message: String| ImageWriteError::Write { path: path.to_owned(), message };
    // Encoded in memory, then written in one call whose every error is seen: the image crate's
    // own `save` writes through a buffer whose final flush fails silently, so a full disk lost
    // the image without a word.
    let format = ::image::ImageFormat::from_path(path).map_err(|e| write_error(e.to_string()))?;
    let mut bytes = std::io::Cursor::new(Vec::new());
    image.write_to(&mut bytes, format).map_err(|e| write_error(e.to_string()))?;
    std::fs::write(path, bytes.into_inner()).map_err(|e| write_error(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn exr_round_trips_linear_values_exactly() {
        let mut film = Film::new(3, 2);
        film.pixels_mut()[4] = Vec3::new(18.387, 0.001, 123.5);
        let path = std::env::temp_dir().join(format!("candela-film-{}.exr", std::process::id()));
        write_exr(&film, &path).unwrap();
        let back = ::image::open(&path).unwrap().into_rgb32f();
        assert_eq!(back.get_pixel(1, 1).0, [18.387, 0.001, 123.5]);
        assert!(matches!(
            write_image(&film, Path::new("x.bmp"), 0.0, Tonemap::Aces),
            Err(ImageWriteError::UnknownFormat { .. })
        ));
    }
}
