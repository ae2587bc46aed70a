//! Shadow maps as the shadow pass leaves them for the passes that shade: rendered depth
//! (`DepthMap`) and every light's maps of the frame (`ShadowMaps`). A map lives where it was
//! rendered: in host memory (the CPU's), or on the device (wgpu's), where the GPU raster pass
//! copies it into its tables without a round trip through the host. The CPU lookups in
//! `filter` read host depths; a device map is read back for them once, on first use.

use std::collections::HashMap;
use std::sync::{Arc, OnceLock};

use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;

use super::filter::LightShadow;
use super::view::ShadowView;
use crate::backend::GpuContext;

/// A rendered shadow map.
#[derive(Clone, Debug)]
pub struct DepthMap {
    pub view: ShadowView,
    texels: Texels,
    pub triangles: u64,
}

#[derive(Clone, Debug)]
enum Texels {
    Host(Arc<HostDepth>),
    Device(Arc<DeviceDepth>),
}

/// A map's depths in host memory.
#[derive(Debug)]
struct HostDepth {
    /// Row-major; `f32::INFINITY` where no caster is.
    depth: Vec<f32>,
    /// The smallest depth stored (∞ if none): where the nearest blocker can be, for PCSS.
    nearest: f32,
}

/// A map's depths on a device: `resolution² + 1` words in `encode_depth`'s form, row-major,
/// then the nearest depth.
#[derive(Debug)]
pub struct DeviceDepth {
    pub gpu: Arc<GpuContext>,
    pub buffer: wgpu::Buffer,
    /// Read back on the first host lookup.
    host: OnceLock<HostDepth>,
}

/// A depth as maps on the device store it: 0 where no caster is, else `u32::MAX − bits(t)`.
/// Non-negative floats order as their bits do, so an atomic maximum of these words keeps the
/// nearest depth exactly (`depth.wgsl`), and one more maximum over a map gives its nearest.
pub fn encode_depth(t: f32) -> u32 {
    if t.is_finite() { u32::MAX - t.max(0.0).to_bits() } else { 0 }
}

/// `encode_depth`'s inverse (its WGSL twin is `decode_depth` in `filter.wgsl`).
pub fn decode_depth(word: u32) -> f32 {
    if word == 0 { f32::INFINITY } else { f32::from_bits(u32::MAX - word) }
}

impl DepthMap {
    /// A map rendered into host memory; `nearest` is `depth`'s minimum.
    pub fn in_host_memory(view: ShadowView, depth: Vec<f32>, nearest: f32, triangles: u64) -> DepthMap {
        assert_eq!(depth.len(), view.resolution as usize * view.resolution as usize, "one depth per texel");
        DepthMap { view, texels: Texels::Host(Arc::new(HostDepth { depth, nearest })), triangles }
    }

    /// A map rendered on `gpu` into `buffer` (`DeviceDepth`'s layout).
    pub fn on_device(view: ShadowView, gpu: Arc<GpuContext>, buffer: wgpu::Buffer, triangles: u64) -> DepthMap {
        let depth = DeviceDepth { gpu, buffer, host: OnceLock::new() };
        DepthMap { view, texels: Texels::Device(Arc::new(depth)), triangles }
    }

    /// The device copy, for maps rendered on one.
    pub fn device(&self) -> Option<&DeviceDepth> {
        match &self.texels {
            Texels::Device(d) => Some(d),
            Texels::Host(_) => None,
        }
    }

    fn host(&self) -> &HostDepth {
        match &self.texels {
            Texels::Host(h) => h,
            Texels::Device(d) => d.host.get_or_init(|| d.read_back(self.view.resolution)),
        }
    }

    /// Row-major depths (`f32::INFINITY` where no caster is), read back from the device on
    /// first use.
    pub fn depths(&self) -> &[f32] {
        &self.host().depth
    }

    /// The smallest depth stored (∞ if none).
    pub fn nearest(&self) -> f32 {
        self.host().nearest
    }

    pub fn at(&self, i: u32, j: u32) -> f32 {
        self.depths()[j as usize * self.view.resolution as usize + i as usize]
    }

    /// Texels per map.
    pub fn texels(&self) -> u64 {
        self.view.resolution as u64 * self.view.resolution as u64
    }
}

impl DeviceDepth {
    /// Whether the depths were brought to the host (by a host lookup).
    pub fn was_read_back(&self) -> bool {
        self.host.get().is_some()
    }

    /// The depths in host memory. A device lost meanwhile leaves no depths to read: the map
    /// then reads as holding no caster. (The engine's passes never meet this: a map is reused
    /// only on the backend that rendered it, see `ShadowMaps`, so only tools read maps back.)
    fn read_back(&self, resolution: u32) -> HostDepth {
        let texels = resolution as usize * resolution as usize;
        let words = self.gpu.copy_and_read(&self.buffer).unwrap_or_default();
        if words.len() <= texels {
            return HostDepth { depth: vec![f32::INFINITY; texels], nearest: f32::INFINITY };
        }
        HostDepth {
            depth: words[..texels].iter().map(|&w| decode_depth(w)).collect(),
            nearest: decode_depth(words[texels]),
        }
    }
}

/// Whose maps: a light, and for directional lights the camera its cascades follow.
pub type MapKey = (Entity, Option<Entity>);

/// This frame's shadow maps. Spot, point and area lights have one set for every camera;
/// directional lights one per camera (cascades follow the view). Each set keeps the signature
/// of what it was rendered from — the light, its settings, every caster's mesh and transform,
/// and for cascades the camera — and is reused while that does not change, so a static scene
/// renders its shadow maps once. (The shadow pass signs where a map lives too — host memory or
/// which device — so a backend never reuses maps another rendered.)
#[derive(Resource, Debug)]
pub struct ShadowMaps {
    maps: HashMap<MapKey, (u64, Arc<LightShadow>)>,
    /// Whether unchanged maps are reused (default). Benchmarks turn it off to time the frame of
    /// a scene whose shadows change every frame.
    pub reuse: bool,
}

impl Default for ShadowMaps {
    fn default() -> Self {
        ShadowMaps { maps: HashMap::new(), reuse: true }
    }
}

impl ShadowMaps {
    /// The maps of `light` as `camera` uses them.
    pub fn get(&self, light: Entity, camera: Entity) -> Option<Arc<LightShadow>> {
        self.maps.get(&(light, None)).or_else(|| self.maps.get(&(light, Some(camera)))).map(|(_, m)| m.clone())
    }

    /// Last frame's maps for `key` if they were made from the same `signature`.
    pub fn unchanged(&self, key: MapKey, signature: u64) -> Option<Arc<LightShadow>> {
        self.maps.get(&key).filter(|(s, _)| *s == signature).map(|(_, m)| m.clone())
    }

    /// Stores `maps` for `key`, made from (or reused for) `signature`.
    pub fn insert(&mut self, key: MapKey, signature: u64, maps: Arc<LightShadow>) {
        self.maps.insert(key, (signature, maps));
    }

    /// Starts a frame: this set is emptied, and last frame's maps come back as candidates for
    /// reuse (none when `reuse` is off).
    pub fn begin_frame(&mut self) -> ShadowMaps {
        let previous = std::mem::take(&mut self.maps);
        ShadowMaps { maps: if self.reuse { previous } else { HashMap::new() }, reuse: self.reuse }
    }
}
