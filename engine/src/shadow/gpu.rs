//! Shadow maps as the GPU reads them: the `ShadowLight` and `ShadowMap` records of
//! `filter.wgsl`, every map's depths in one array and every light's tap pattern in another.
//!
//! Depths are linear (metres), as on the CPU. `f32::INFINITY` marks texels no caster covers;
//! WGSL may assume no infinities, so they go up as `f32::MAX`, which compares the same way
//! against every finite receiver depth.

use std::sync::Arc;

use super::{DepthMap, LightShadow, MapLayout, ShadowProjection};
use crate::components::ShadowFilter;
use crate::gpu_bytes::GpuBytes;

/// The WGSL source of the lookups (`filter.wgsl`); it needs `BSDF_WGSL` before it.
pub const SHADOW_FILTER_WGSL: &str = include_str!("filter.wgsl");

pub const GPU_SHADOW_LIGHT_SIZE: usize = 96;
pub const GPU_SHADOW_MAP_SIZE: usize = 176;

/// A light's maps (absent where no caster was seen), each with the view depths it covers
/// (cascades; zero for the others).
type MapsWithRanges<'a> = Vec<(Option<&'a DepthMap>, [f32; 2])>;

/// One view's shadow tables: record i of `lights` is the i-th light's maps and filter.
#[derive(Debug, Default)]
pub struct ShadowTables {
    pub lights: GpuBytes,
    pub maps: GpuBytes,
    pub depths: GpuBytes,
    pub pattern: GpuBytes,
    light_count: usize,
    map_count: u32,
    depth_count: u32,
    tap_count: u32,
}

impl ShadowTables {
    /// The tables of `shadows`, in order.
    pub fn new(shadows: &[Arc<LightShadow>]) -> ShadowTables {
        let mut tables = ShadowTables::default();
        for shadow in shadows {
            tables.add(shadow);
        }
        tables
    }

    fn add(&mut self, shadow: &LightShadow) {
        let (layout, origin, eye, forward, blend, maps): (u32, _, _, _, f32, MapsWithRanges) = match &shadow.layout {
            MapLayout::Spot { position, map } => {
                (0, *position, glam::Vec3::ZERO, glam::Vec3::ZERO, 0.0, vec![(map.as_ref(), [0.0; 2])])
            }
            MapLayout::Cube { position, faces } => (
                1,
                *position,
                glam::Vec3::ZERO,
                glam::Vec3::ZERO,
                0.0,
                faces.iter().map(|f| (f.as_ref(), [0.0; 2])).collect(),
            ),
            MapLayout::Cascades { direction, eye, forward, splits, maps, blend } => (
                2,
                *direction,
                *eye,
                *forward,
                *blend,
                maps.iter().enumerate().map(|(i, m)| (m.as_ref(), [splits[i], splits[i + 1]])).collect(),
            ),
        };
        let (filter, pcf_radius) = match shadow.filter {
            ShadowFilter::Hard => (0, 0.0),
            ShadowFilter::Pcf { radius, .. } => (1, radius),
            ShadowFilter::Pcss { .. } => (2, 0.0),
        };
        let pattern = shadow.pattern();
        self.lights.u32s(&[layout, filter, self.map_count, maps.len() as u32, self.tap_count, pattern.len() as u32]);
        self.lights.f32s(&[pcf_radius]).u32s(&[0]);
        self.lights.f32s(&[origin.x, origin.y, origin.z, 0.0]);
        self.lights.f32s(&[eye.x, eye.y, eye.z, blend]);
        self.lights.f32s(&[forward.x, forward.y, forward.z, 0.0]);
        let b = shadow.bias;
        self.lights.f32s(&[b.constant, b.slope, b.normal, shadow.light_size]);
        for o in pattern {
            self.pattern.f32s(&[o.x, o.y]);
        }
        self.tap_count += pattern.len() as u32;
        for (map, range) in maps {
            self.write_map(map, range);
        }
        self.light_count += 1;
        debug_assert_eq!(self.lights.len(), self.light_count * GPU_SHADOW_LIGHT_SIZE);
        debug_assert_eq!(self.maps.len(), self.map_count as usize * GPU_SHADOW_MAP_SIZE);
    }

    fn write_map(&mut self, map: Option<&DepthMap>, range: [f32; 2]) {
        self.map_count += 1;
        let Some(map) = map else {
            // Matrices and parameters are never read for an absent map; its range is.
            self.maps.u32s(&[0; 4]).f32s(&[0.0; 36]).f32s(&[range[0], range[1], 0.0, 0.0]);
            return;
        };
        let view = &map.view;
        let (projection, size, near, far) = match view.projection {
            ShadowProjection::Orthographic { half_size, near, far } => (0, half_size, near, far),
            ShadowProjection::Perspective { tan_half_fov, near, far } => (1, tan_half_fov, near, far),
        };
        self.maps.u32s(&[1, view.resolution, self.depth_count, projection]);
        self.maps.mat4(&glam::Mat4::from(view.view_from_world));
        self.maps.mat4(&glam::Mat4::from(view.world_from_view));
        self.maps.f32s(&[size, near, far, finite(map.nearest)]);
        self.maps.f32s(&[range[0], range[1], 0.0, 0.0]);
        let depths: Vec<f32> = map.depth.iter().map(|&d| finite(d)).collect();
        self.depths.f32s(&depths);
        self.depth_count += depths.len() as u32;
    }
}

/// ∞ (no caster) as the largest finite f32.
fn finite(depth: f32) -> f32 {
    if depth.is_finite() { depth } else { f32::MAX }
}
