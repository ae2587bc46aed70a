//! A map's sun, taken out for the rasterizers: the brightest small region becomes a directional
//! light with a shadow map, so an outdoor scene rasterizes shadowed (a prefiltered map casts no
//! shadows). The tracer never uses it: it samples the map, sun included.
//!
//! The rule: find the brightest texel; the sun is every texel within `SUN_RADIUS` (5°) of it
//! whose luminance is at least `SUN_THRESHOLD` (100) times the map's median. It counts — the map
//! "has a clear sun" — if those texels carry at least `SUN_SHARE` (20%) of the map's power
//! (∫ luminance dω) and their region is no wider than the cap, so a studio's soft boxes (12° and
//! more across, tens of times the median) are no sun, and a sky's sun (1.5°, 10⁴ times its sky)
//! is. The directional light travels against the texels' power-weighted mean direction with
//! their irradiance at normal incidence, Σ L·dω (RGB).
//!
//! What it carries in raster is the sun's diffuse light, shadowed; the rasterizers' irradiance
//! (spherical harmonics) leaves the sun's texels out; its specular reflection stays in the
//! prefiltered rungs and, for the mirror rung, comes back as a footprint-averaged glint
//! (`image_based::SunDisc`), both unshadowed (a sun's glint in a shadowed metal is a stated
//! error).

use std::f32::consts::PI;

use glam::Vec3;

use crate::image::luminance;
use crate::light::texel_direction;
use crate::texture::Texture;

/// The cap on the sun's angular radius around its brightest texel.
pub const SUN_RADIUS: f32 = 5.0 * PI / 180.0;
/// How much brighter than the map's median a sun texel is.
pub const SUN_THRESHOLD: f32 = 100.0;
/// The least share of the map's power a sun carries.
pub const SUN_SHARE: f32 = 0.2;

/// The sun found in a map, in the map's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtractedSun {
    /// Unit direction towards the sun.
    pub direction: Vec3,
    /// Irradiance at normal incidence, Σ L·dω over its texels (times the map's intensity).
    pub irradiance: Vec3,
    /// The solid angle of its texels, sr.
    pub solid_angle: f32,
    /// Its texels, row-major, sorted.
    pub texels: Vec<usize>,
}

/// The sun of equirectangular `texture` (level 0) scaled by `intensity`, by the module's rule.
pub fn extract_sun(texture: &Texture, intensity: f32) -> Option<ExtractedSun> {
    let (w, h) = (texture.width() as usize, texture.height() as usize);
    let cell = (2.0 * PI / w as f32) * (PI / h as f32);
    let texel = |i: usize| texture.texel(0, (i % w) as u32, (i / w) as u32).truncate() * intensity;
    let direction = |i: usize| texel_direction(w as u32, h as u32, (i % w) as u32, (i / w) as u32);
    let lum: Vec<f32> = (0..w * h).map(|i| luminance(texel(i)).max(0.0)).collect();
    let brightest = (0..w * h).max_by(|&a, &b| lum[a].total_cmp(&lum[b]))?;
    let mut sorted = lum.clone();
    let median = *sorted.select_nth_unstable_by(lum.len() / 2, f32::total_cmp).1;
    let centre = direction(brightest).0;
    let cos_cap = SUN_RADIUS.cos();
    let mut total = 0.0f64;
    let (mut power, mut irradiance, mut solid_angle, mut weighted) = (0.0f64, Vec3::ZERO, 0.0f32, Vec3::ZERO);
    let mut texels = Vec::new();
    for (i, &l) in lum.iter().enumerate() {
        let (d, sin_theta) = direction(i);
        let area = cell * sin_theta;
        total += (l * area) as f64;
        if l > 0.0 && l >= SUN_THRESHOLD * median && d.dot(centre) >= cos_cap {
            power += (l * area) as f64;
            irradiance += texel(i) * area;
            solid_angle += area;
            weighted += d * (l * area);
            texels.push(i);
        }
    }
    let clear = total > 0.0 && power >= SUN_SHARE as f64 * total;
    (clear && !texels.is_empty()).then(|| ExtractedSun {
        direction: weighted.normalize_or(centre),
        irradiance,
        solid_angle,
        texels,
    })
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;

    /// A sky of 0.3 with a disc of `radius` and radiance `sun` towards `towards`.
    fn sky(towards: Vec3, radius: f32, sun: f32) -> Texture {
        let (w, h) = (256u32, 128u32);
        let texels = (0..w * h)
            .map(|i| {
                let inside = texel_direction(w, h, i % w, i / w).0.dot(towards) >= radius.cos();
                Vec4::new(0.3, 0.3, 0.3, 1.0) + Vec4::new(sun, sun, sun, 0.0) * inside as u8 as f32
            })
            .collect();
        Texture::from_rgba_f32(w, h, texels).unwrap()
    }

    #[test]
    fn a_small_bright_disc_is_a_sun_and_a_soft_box_is_not() {
        let towards = Vec3::new(0.5, 0.6, 0.62).normalize();
        let radius = 2f32.to_radians();
        let sun = extract_sun(&sky(towards, radius, 5e3), 1.0).expect("a clear sun");
        // Its irradiance is the disc's 5000·Ω plus the sky's 0.3·Ω, Ω = 2π(1 − cos r).
        let omega = 2.0 * PI * (1.0 - radius.cos());
        let expected = 5000.3 * omega;
        let off = sun.direction.angle_between(towards).to_degrees();
        eprintln!("sun: {off}° off its disc's centre, irradiance {} of the disc's", sun.irradiance.x / expected);
        // Derived: the texels' mean direction is within a texel (1.4° at 256 × 128) of the
        // disc's centre (measured 0.095°).
        assert!(off < 1.4, "{}", sun.direction);
        // The texel sum approximates the disc's edge: measured 0.42% off at 2°, 256 × 128; the
        // bound is about 3× that.
        assert!((sun.irradiance.x / expected - 1.0).abs() < 0.015, "{} vs {expected}", sun.irradiance.x);
        // A studio's soft box: 15° across, 40 times its walls: no sun (too wide, not bright enough).
        assert_eq!(extract_sun(&sky(towards, 15f32.to_radians(), 12.0), 1.0), None);
        // A dim disc carrying a small share of the power: no clear sun.
        assert_eq!(extract_sun(&sky(towards, radius, 40.0), 1.0), None);
    }
}
