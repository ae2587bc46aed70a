//! Lights as the GPU reads them: the `Punctual`, `EmissiveTriangle` and `Emitter` records of
//! `lights.wgsl`, written field by field (see `gpu_bytes`).

use super::{EmissiveTriangle, PunctualLight};
use crate::gpu_bytes::GpuBytes;

/// The WGSL source of light arrival (`lights.wgsl`); it needs `BSDF_WGSL` before it.
pub const LIGHTS_WGSL: &str = include_str!("lights.wgsl");

pub const GPU_PUNCTUAL_SIZE: usize = 64;
pub const GPU_EMISSIVE_TRIANGLE_SIZE: usize = 80;
pub const GPU_EMITTER_SIZE: usize = 16;

/// `NO_SHADOW` in `lights.wgsl`: a light without shadow maps.
pub const NO_SHADOW: u32 = u32::MAX;

/// Appends a `Punctual` record; `shadow` indexes the light's maps (or `NO_SHADOW`);
/// `diffuse_only` marks an environment map's sun (`raster::PunctualSource::diffuse_only`).
pub fn write_punctual(out: &mut GpuBytes, light: &PunctualLight, shadow: u32, diffuse_only: bool) {
    let (kind, position, direction, power, cos_inner, cos_outer, range) = match *light {
        PunctualLight::Point { position, intensity, range } => {
            (0, position, glam::Vec3::ZERO, intensity, 0.0, 0.0, range)
        }
        PunctualLight::Spot { position, direction, intensity, cos_inner, cos_outer, range } => {
            (1, position, direction, intensity, cos_inner, cos_outer, range)
        }
        PunctualLight::Directional { direction, irradiance } => {
            (2, glam::Vec3::ZERO, direction, irradiance, 0.0, 0.0, f32::INFINITY)
        }
    };
    // An infinite range is written 0 (WGSL may assume no infinities).
    let range = if range.is_finite() { range } else { 0.0 };
    out.u32s(&[kind, shadow, range.to_bits(), diffuse_only as u32]);
    out.f32s(&[position.x, position.y, position.z, cos_inner]);
    out.f32s(&[direction.x, direction.y, direction.z, cos_outer]);
    out.f32s(&[power.x, power.y, power.z, 0.0]);
}

/// Appends an `EmissiveTriangle` record.
pub fn write_emissive_triangle(out: &mut GpuBytes, t: &EmissiveTriangle) {
    let [a, b, c] = t.vertices;
    out.f32s(&[a.x, a.y, a.z, if t.two_sided { 1.0 } else { 0.0 }]);
    out.f32s(&[b.x, b.y, b.z, 0.0]);
    out.f32s(&[c.x, c.y, c.z, 0.0]);
    out.f32s(&[t.radiance.x, t.radiance.y, t.radiance.z, 0.0]);
    out.f32s(&[t.normal.x, t.normal.y, t.normal.z, 0.0]);
}

/// Appends an `Emitter` record: triangles `first .. first + count`, shadow maps `shadow`.
pub fn write_emitter(out: &mut GpuBytes, first: u32, count: u32, shadow: u32) {
    out.u32s(&[first, count, shadow, 0]);
}
