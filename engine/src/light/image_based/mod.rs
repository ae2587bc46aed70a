//! Image-based lighting for the rasterizers: an environment map turned into what a rasterizer
//! can read per pixel without tracing — diffuse irradiance as spherical harmonics of order 2
//! (`sh`), and specular reflection by the split sum (Karis 2013): the radiance prefiltered by
//! roughness into a ladder of levels (`prefilter`), times the lobe's directional albedo from a
//! table (`dfg`). The tracer never reads any of it: it samples the map itself.
//!
//! The ladder: level k holds perceptual roughness ρₖ = k/(LEVELS − 1); level 0 (a mirror) is the
//! map itself, the others `resolution` × `resolution`/2 halving per level down to 32 × 16 (a
//! rougher lobe is smoother). A roughness between two rungs blends their lookups linearly.
//!
//! A sun taken out of the map (`sun`) leaves level 0 too: the mirror's rung is the map with the
//! sun's texels black, and the rasterizers add the sun's glint as a disc of its solid angle and
//! mean radiance, averaged over the pixel's footprint (`SunDisc::glint`), so a sub-pixel sun in
//! a mirror keeps its energy instead of being hit or missed at the pixel's centre. The rougher
//! rungs keep the sun: their lobes already spread it over many texels.

mod dfg;
mod prefilter;
mod sh;
mod sun;

use std::f32::consts::PI;
use std::sync::Arc;

use glam::Vec3;

pub use dfg::{DFG_SIZE, dfg, dfg_integral, dfg_table};
pub use prefilter::prefiltered_level;
pub use sh::SphericalHarmonics9;
pub use sun::{ExtractedSun, SUN_RADIUS, SUN_SHARE, SUN_THRESHOLD, extract_sun};

use crate::light::{EnvironmentMap, MAP_WRAP, direction_to_uv};
use crate::texture::{Texture, bilinear};

/// Rungs of the roughness ladder, the map itself included.
pub const LEVELS: usize = 6;

/// The narrowest prefiltered level.
const MIN_WIDTH: u32 = 32;

/// How an environment map is prepared for the rasterizers (RON: an `Environment`'s
/// `image_based: (resolution: 128, samples: 64, multiscatter: false, sun: true)`). Resolution and samples
/// are the sweep's `ibl_res` and `ibl_samples` knobs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ImageBasedSettings {
    /// Width of the first prefiltered level (ρ = 1/5), in texels; 16…4096.
    pub resolution: u32,
    /// GGX samples per prefiltered texel; 1…4096.
    pub samples: u32,
    /// Filament's multiple-scattering compensation of the specular lobe, 1 + F0(1/(A+B) − 1):
    /// off by default, because the tracer's GGX is single-scattering and the raster answers to
    /// it; on, a rough F0 = 1 metal keeps all its energy, as a multiple-scattering one would.
    pub multiscatter: bool,
    /// Take a clear sun out of the map into a shadowed directional light (`sun`'s rule).
    pub sun: bool,
}

impl Default for ImageBasedSettings {
    fn default() -> Self {
        ImageBasedSettings { resolution: 128, samples: 64, multiscatter: false, sun: true }
    }
}

impl ImageBasedSettings {
    pub const RESOLUTIONS: std::ops::RangeInclusive<u32> = 16..=4096;
    pub const SAMPLES: std::ops::RangeInclusive<u32> = 1..=4096;

    /// The sun these settings take out of `map`: its clear sun, if it has one and `sun` is on.
    /// (The one rule for the rasterizers' directional light, the harmonics, the mirror rung and
    /// the report's shadowed lights.)
    pub fn sun_of<'m>(&self, map: &'m EnvironmentMap) -> Option<&'m ExtractedSun> {
        map.sun().filter(|_| self.sun)
    }
}

/// An environment map prepared for image-based lighting, in the map's frame.
#[derive(Clone, Debug)]
pub struct ImageBasedLight {
    settings: ImageBasedSettings,
    irradiance: SphericalHarmonics9,
    /// The map itself: the background, and the ladder's mirror rung unless the sun is out.
    map: Arc<EnvironmentMap>,
    /// Level 0 of the ladder where the sun is taken out: the map with the sun's texels black.
    sunless: Option<Texture>,
    /// The sun taken out, as a disc for the mirror rung's glint.
    sun: Option<SunDisc>,
    /// Rungs 1 … LEVELS − 1.
    prefiltered: Vec<Texture>,
}

impl ImageBasedLight {
    pub fn new(map: &Arc<EnvironmentMap>, settings: ImageBasedSettings) -> ImageBasedLight {
        let source = map.texture();
        let prefiltered = (1..LEVELS)
            .map(|k| {
                let width = (settings.resolution >> (k - 1)).max(MIN_WIDTH.min(settings.resolution));
                prefiltered_level(source, k as f32 / (LEVELS - 1) as f32, width, settings.samples)
            })
            .collect();
        // A sun taken out lights the diffuse part as a directional light: the irradiance leaves
        // its texels out, and the mirror rung too, which draws it as a disc instead.
        let extracted = settings.sun_of(map);
        let texels = extracted.map_or(&[][..], |s| &s.texels[..]);
        let irradiance =
            SphericalHarmonics9::irradiance_of(source, map.intensity(), |i| texels.binary_search(&i).is_ok());
        let sunless = extracted.map(|s| without_texels(source, &s.texels));
        let sun = extracted.map(SunDisc::of);
        ImageBasedLight { settings, irradiance, map: map.clone(), sunless, sun, prefiltered }
    }

    pub fn settings(&self) -> ImageBasedSettings {
        self.settings
    }

    pub fn irradiance_coefficients(&self) -> &SphericalHarmonics9 {
        &self.irradiance
    }

    /// The ladder's rungs above the mirror's (for the GPU's texture pool).
    pub fn prefiltered_levels(&self) -> &[Texture] {
        &self.prefiltered
    }

    /// The mirror's rung where it is not the map itself: the map without its sun (for the
    /// GPU's texture pool).
    pub fn sunless_map(&self) -> Option<&Texture> {
        self.sunless.as_ref()
    }

    /// The sun taken out of the mirror's rung, if any.
    pub fn sun(&self) -> Option<&SunDisc> {
        self.sun.as_ref()
    }

    pub fn intensity(&self) -> f32 {
        self.map.intensity()
    }

    /// Texels in the prefiltered levels (their own mip pyramids not counted).
    pub fn prefiltered_texels(&self) -> u64 {
        self.prefiltered.iter().map(|t| t.width() as u64 * t.height() as u64).sum()
    }

    /// Irradiance on a surface facing map-frame direction `n`.
    pub fn irradiance(&self, n: Vec3) -> Vec3 {
        self.irradiance.irradiance(n)
    }

    /// The map's radiance along map-frame direction `d`, its sun included: the background.
    pub fn background(&self, d: Vec3) -> Vec3 {
        self.map.radiance(d)
    }

    /// Radiance along map-frame direction `d` prefiltered by roughness `rho` ∈ [0, 1]; without
    /// the sun's glint where the sun is taken out (`mirror_share` of the sun's disc is the
    /// caller's to add).
    pub fn prefiltered(&self, d: Vec3, rho: f32) -> Vec3 {
        let x = rho.clamp(0.0, 1.0) * (LEVELS - 1) as f32;
        let below = (x.floor() as usize).min(LEVELS - 2);
        let t = x - below as f32;
        let uv = direction_to_uv(d);
        let rung = |k: usize| {
            let texture = match k {
                0 => self.sunless.as_ref().unwrap_or(self.map.texture()),
                _ => &self.prefiltered[k - 1],
            };
            bilinear(texture, 0, MAP_WRAP, uv).truncate()
        };
        let low = rung(below);
        let value = if t == 0.0 { low } else { low * (1.0 - t) + rung(below + 1) * t };
        value * self.map.intensity()
    }
}

/// The share of the mirror's rung in a lookup at roughness `rho`: 1 at 0, falling linearly to
/// 0 at the first prefiltered rung (the ladder's blend).
pub fn mirror_share(rho: f32) -> f32 {
    (1.0 - rho.max(0.0) * (LEVELS - 1) as f32).max(0.0)
}

/// `texture` with the texels `texels` (row-major) black.
fn without_texels(texture: &Texture, texels: &[usize]) -> Texture {
    let (w, h) = (texture.width(), texture.height());
    let mut values: Vec<glam::Vec4> = (0..w * h).map(|i| texture.texel(0, i % w, i / w)).collect();
    for &i in texels {
        values[i] = glam::Vec4::new(0.0, 0.0, 0.0, values[i].w);
    }
    Texture::from_rgba_f32(w, h, values).expect("the map's size and values are valid")
}

/// A sun taken out of the mirror's rung, as a disc: its direction (map frame), its solid angle
/// (its texels') and its mean radiance over them (irradiance / solid angle, intensity included).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunDisc {
    pub direction: Vec3,
    pub solid_angle: f32,
    pub radiance: Vec3,
}

impl SunDisc {
    fn of(sun: &ExtractedSun) -> SunDisc {
        SunDisc { direction: sun.direction, solid_angle: sun.solid_angle, radiance: sun.irradiance / sun.solid_angle }
    }

    /// The sun's radiance averaged over a pixel whose lookup directions sweep a disc of solid
    /// angle `footprint` (sr, ≥ 0) around the map-frame unit direction `d`: radiance × the
    /// share of that disc the sun's covers (both as flat discs: small angles). A footprint
    /// inside the sun gives its radiance; a sun inside the footprint its radiance × the ratio
    /// of their solid angles — over the directions a footprint can be centred on, the glint
    /// integrates to the sun's Σ L·dω whatever the footprint, as the traced pixel's does.
    pub fn glint(&self, d: Vec3, footprint: f32) -> Vec3 {
        // The angle by atan2 of the cross and dot products: acos of a dot near 1 (glam's
        // `angle_between`) loses a sun's scale.
        let angle = d.cross(self.direction).length().atan2(d.dot(self.direction));
        self.radiance * disc_coverage(angle, footprint, self.solid_angle)
    }
}

/// The share of a flat disc of area `a_area` (radius ra) that a disc of area `b_area` (rb) with
/// its centre `distance` away covers: the lens of the two over πra², with the lens's closed form
/// for two circles; 1 or 0 where one disc is inside or apart from the other. `a_area` = 0 is the
/// limit of a point: 1 inside the other disc, else 0.
pub fn disc_coverage(distance: f32, a_area: f32, b_area: f32) -> f32 {
    let (ra, rb, d) = ((a_area / PI).sqrt(), (b_area / PI).sqrt(), distance);
    if d >= ra + rb {
        return 0.0;
    }
    if d + ra <= rb {
        return 1.0;
    }
    if d + rb <= ra {
        return b_area / a_area;
    }
    // The lens: each circle's segment beyond the chord, the circles crossing.
    let (ra2, rb2, d2) = (ra * ra, rb * rb, d * d);
    let alpha = ((d2 + ra2 - rb2) / (2.0 * d * ra)).clamp(-1.0, 1.0).acos();
    let beta = ((d2 + rb2 - ra2) / (2.0 * d * rb)).clamp(-1.0, 1.0).acos();
    let kite = ((-d + ra + rb) * (d + ra - rb) * (d - ra + rb) * (d + ra + rb)).max(0.0).sqrt();
    ((ra2 * alpha + rb2 * beta - 0.5 * kite) / a_area).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The glint keeps the sun's energy: summed over footprint centres on a fine grid around
    /// the sun, coverage × the grid cell's area gives the sun's solid angle for footprints
    /// from a tenth of the sun to a hundred times it; a sum that forgot the footprint's own
    /// area (coverage × footprint / sun) — the negative control — is off by the ratio.
    #[test]
    fn the_glint_keeps_the_suns_energy_over_any_footprint() {
        let sun = 0.002f32; // sr: a disc of 1.45° radius.
        for ratio in [0.1f32, 1.0, 7.0, 100.0] {
            let footprint = sun * ratio;
            let reach = ((footprint / PI).sqrt() + (sun / PI).sqrt()) * 1.05;
            let steps = 400;
            let cell = (2.0 * reach / steps as f32).powi(2);
            let mut sum = 0.0f64;
            for i in 0..steps {
                for j in 0..steps {
                    let x = -reach + (i as f32 + 0.5) * 2.0 * reach / steps as f32;
                    let y = -reach + (j as f32 + 0.5) * 2.0 * reach / steps as f32;
                    sum += (disc_coverage((x * x + y * y).sqrt(), footprint, sun) * cell) as f64;
                }
            }
            let kept = sum as f32 / sun;
            eprintln!("footprint {ratio}× the sun: kept {kept}, forgetting the footprint {}", kept * ratio);
            // The grid sum's error against the discs' edges: measured 6.4e-6 at worst (100×),
            // about a third of this bound.
            assert!((kept - 1.0).abs() < 2e-5, "footprint {ratio}× the sun keeps {kept} of its energy");
            // Derived: forgetting the footprint is off by |ratio − 1|, at least 0.9 here (0.1×);
            // at 1× the two sums are the same.
            let forgot = kept * ratio;
            assert!(ratio == 1.0 || (forgot - 1.0).abs() > 0.5, "the control passes at {ratio}×");
        }
        assert_eq!(disc_coverage(0.0, 0.0, sun), 1.0);
        assert_eq!(disc_coverage(0.1, 0.0, sun), 0.0);
    }
}
