//! Shadow maps as the GPU reads them: the `ShadowLight` and `ShadowMap` records of
//! `filter.wgsl`, every map's depths in one array and every light's tap pattern in another.
//!
//! Depths are linear (metres), as on the CPU, in the words of `encode_depth` (0 where no caster
//! is), each map's texels followed by its nearest depth: the form the GPU shadow pass renders,
//! so a map rendered on the device is copied into the array there, and only host maps are
//! uploaded. (`decode_depth` in `filter.wgsl` reads "no caster" as `f32::MAX`, which compares
//! as ∞ does against every finite receiver depth: WGSL may assume no infinities.)

use std::sync::Arc;

use super::{DepthMap, LightShadow, MapLayout, ShadowProjection, encode_depth};
use crate::backend::GpuContext;
use crate::components::ShadowFilter;
use crate::gpu_bytes::GpuBytes;

/// The WGSL source of the lookups (`filter.wgsl`); it needs `BSDF_WGSL` before it.
pub const SHADOW_FILTER_WGSL: &str = include_str!("filter.wgsl");

pub const GPU_SHADOW_LIGHT_SIZE: usize = 96;
pub const GPU_SHADOW_MAP_SIZE: usize = 176;

/// A light's maps (absent where no caster was seen), each with the view depths it covers
/// (cascades; zero for the others).
type MapsWithRanges<'a> = Vec<(Option<&'a DepthMap>, [f32; 2])>;

/// Where one map's words of the depth array come from.
#[derive(Debug)]
pub enum DepthWords {
    /// A host map's, encoded here.
    Host(GpuBytes),
    /// A device map's buffer, to be copied on the device (`DeviceDepth`'s layout is the
    /// array's).
    Device(wgpu::Buffer),
}

/// One view's shadow tables: record i of `lights` is the i-th light's maps and filter.
#[derive(Debug, Default)]
pub struct ShadowTables {
    pub lights: GpuBytes,
    pub maps: GpuBytes,
    /// The depth array's pieces, each with its first word, in order and without gaps.
    pub depths: Vec<(u32, DepthWords)>,
    pub pattern: GpuBytes,
    light_count: usize,
    map_count: u32,
    depth_count: u32,
    tap_count: u32,
}

impl ShadowTables {
    /// Words in the depth array.
    pub fn depth_words(&self) -> u32 {
        self.depth_count
    }

    /// The whole depth array, where every map is in host memory (for tests that bind it).
    pub fn host_depths(&self) -> Option<GpuBytes> {
        let mut all = GpuBytes::new();
        for (_, words) in &self.depths {
            let DepthWords::Host(bytes) = words else { return None };
            all.0.extend_from_slice(&bytes.0);
        }
        Some(all)
    }

    /// The tables of `shadows`, in order, for `device`: its own maps are copied there, the
    /// others' depths (host maps, or another device's read back) are written here.
    pub fn new(shadows: &[Arc<LightShadow>], device: Option<&Arc<GpuContext>>) -> ShadowTables {
        let mut tables = ShadowTables::default();
        for shadow in shadows {
            tables.add(shadow, device);
        }
        tables
    }

    fn add(&mut self, shadow: &LightShadow, device: Option<&Arc<GpuContext>>) {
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
            self.write_map(map, range, device);
        }
        self.light_count += 1;
        debug_assert_eq!(self.lights.len(), self.light_count * GPU_SHADOW_LIGHT_SIZE);
        debug_assert_eq!(self.maps.len(), self.map_count as usize * GPU_SHADOW_MAP_SIZE);
    }

    fn write_map(&mut self, map: Option<&DepthMap>, range: [f32; 2], device: Option<&Arc<GpuContext>>) {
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
        // The nearest depth is the word after the texels (a device map's is computed there).
        self.maps.f32s(&[size, near, far, 0.0]);
        self.maps.f32s(&[range[0], range[1], 0.0, 0.0]);
        let first = self.depth_count;
        self.depth_count = self.depth_count.saturating_add(map.texels() as u32 + 1);
        let here = map.device().filter(|d| device.is_some_and(|gpu| Arc::ptr_eq(gpu, &d.gpu)));
        let words = match here {
            Some(on_device) => DepthWords::Device(on_device.buffer.clone()),
            None => {
                let mut words = GpuBytes::with_capacity(4 * (map.texels() as usize + 1));
                for &d in map.depths() {
                    words.u32s(&[encode_depth(d)]);
                }
                words.u32s(&[encode_depth(map.nearest())]);
                DepthWords::Host(words)
            }
        };
        self.depths.push((first, words));
    }
}
