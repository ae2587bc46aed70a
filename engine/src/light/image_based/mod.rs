//! Image-based lighting for the rasterizers: an environment map turned into what a rasterizer
//! can read per pixel without tracing — diffuse irradiance as spherical harmonics of order 2
//! (`sh`), and specular reflection by the split sum (Karis 2013): the radiance prefiltered by
//! roughness into a ladder of levels (`prefilter`), times the lobe's directional albedo from a
//! table (`dfg`). The tracer never reads any of it: it samples the map itself.
//!
//! The ladder: level k holds perceptual roughness ρₖ = k/(LEVELS − 1); level 0 (a mirror) is the
//! map itself, the others `resolution` × `resolution`/2 halving per level down to 32 × 16 (a
//! rougher lobe is smoother). A roughness between two rungs blends their lookups linearly.

mod dfg;
mod prefilter;
mod sh;
mod sun;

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
}

/// An environment map prepared for image-based lighting, in the map's frame.
#[derive(Clone, Debug)]
pub struct ImageBasedLight {
    settings: ImageBasedSettings,
    irradiance: SphericalHarmonics9,
    /// The map's image (level 0 of the ladder).
    source: Texture,
    /// Rungs 1 … LEVELS − 1.
    prefiltered: Vec<Texture>,
    intensity: f32,
}

impl ImageBasedLight {
    pub fn new(map: &EnvironmentMap, settings: ImageBasedSettings) -> ImageBasedLight {
        let source = map.texture().clone();
        let prefiltered = (1..LEVELS)
            .map(|k| {
                let width = (settings.resolution >> (k - 1)).max(MIN_WIDTH.min(settings.resolution));
                prefiltered_level(&source, k as f32 / (LEVELS - 1) as f32, width, settings.samples)
            })
            .collect();
        // A sun taken out lights the diffuse part as a directional light: the irradiance leaves
        // its texels out.
        let sun = map.sun().filter(|_| settings.sun).map_or(&[][..], |s| &s.texels[..]);
        let irradiance =
            SphericalHarmonics9::irradiance_of(&source, map.intensity(), |i| sun.binary_search(&i).is_ok());
        ImageBasedLight { settings, irradiance, source, prefiltered, intensity: map.intensity() }
    }

    pub fn settings(&self) -> ImageBasedSettings {
        self.settings
    }

    pub fn irradiance_coefficients(&self) -> &SphericalHarmonics9 {
        &self.irradiance
    }

    /// The ladder's rungs above the map itself (for the GPU's texture pool).
    pub fn prefiltered_levels(&self) -> &[Texture] {
        &self.prefiltered
    }

    pub fn intensity(&self) -> f32 {
        self.intensity
    }

    /// Texels in the prefiltered levels (their own mip pyramids not counted).
    pub fn prefiltered_texels(&self) -> u64 {
        self.prefiltered.iter().map(|t| t.width() as u64 * t.height() as u64).sum()
    }

    /// Irradiance on a surface facing map-frame direction `n`.
    pub fn irradiance(&self, n: Vec3) -> Vec3 {
        self.irradiance.irradiance(n)
    }

    /// Radiance along map-frame direction `d` prefiltered by roughness `rho` ∈ [0, 1].
    pub fn prefiltered(&self, d: Vec3, rho: f32) -> Vec3 {
        let x = rho.clamp(0.0, 1.0) * (LEVELS - 1) as f32;
        let below = (x.floor() as usize).min(LEVELS - 2);
        let t = x - below as f32;
        let uv = direction_to_uv(d);
        let rung = |k: usize| {
            let texture = if k == 0 { &self.source } else { &self.prefiltered[k - 1] };
            bilinear(texture, 0, MAP_WRAP, uv).truncate()
        };
        let low = rung(below);
        let value = if t == 0.0 { low } else { low * (1.0 - t) + rung(below + 1) * t };
        value * self.intensity
    }
}
