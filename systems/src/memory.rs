//! Memory a render will need, estimated before any of it is allocated: a request over the
//! machine's memory is refused with the estimate and the option that lowers it, instead of an
//! allocation failure aborting the process halfway through.
//!
//! | item | bytes | lowered by |
//! |---|---|---|
//! | a camera's raster film and post buffers | w·h·(12 film + 12 post copy, + 8 motion + 12 history with TAA) | the camera's size (`--width`, `--height`) |
//! | a camera's traced film | w·h·(24 sums + 12 mean) | the camera's size |
//! | the rasterizer's per-frame vertices and triangles | Σ over mesh entities: vertices·`size_of::<VertexOut>()` + triangles·`TRIANGLE_BYTES` | fewer or simpler meshes |
//! | a light's shadow maps | resolution²·4 per map: 6 (point, area), 1 (spot), cascades × cameras (directional) | the light's `shadow.resolution` |
//! | a traced mesh's BVH | triangles·`BVH_BYTES_PER_TRIANGLE` (once per mesh: instances share it) | a simpler mesh |
//! | the textures | every level's texels (4 bytes each at 8 bits, 16 as float): `Texture::bytes`, once (raster and trace share them; on wgpu the pool is the same size again on the device) | smaller images |
//!
//! The per-triangle figures are upper estimates of the structures' sizes (the test
//! `tests/tests/hard_many_instances.rs` holds a measured render's peak under the total).

use std::collections::HashSet;

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::components::{
    AntiAliasing, AreaLight, Camera, CascadeSettings, DirectionalLight, Mesh3d, Name, PointLight, Reference,
    ShadowSettings, SpotLight, entity_label,
};
use candela_engine::frame::RenderMode;
use candela_engine::mesh::Mesh;
use candela_engine::texture::Texture;

/// The rasterizer's setup of one triangle (screen positions, edge functions, bins), bytes.
pub const TRIANGLE_BYTES: u64 = 96;
/// A traced mesh's acceleration structure and triangle packets, bytes per triangle.
pub const BVH_BYTES_PER_TRIANGLE: u64 = 96;
/// The rasterizer's transformed vertex, bytes.
pub const VERTEX_BYTES: u64 = crate::raster::cpu::VERTEX_BYTES as u64;

/// One thing the render allocates, and how to make it smaller.
#[derive(Clone, Debug, PartialEq)]
pub struct MemoryItem {
    pub what: String,
    pub bytes: u64,
    pub lowered_by: String,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct MemoryEstimate {
    pub items: Vec<MemoryItem>,
}

impl MemoryEstimate {
    pub fn total(&self) -> u64 {
        self.items.iter().map(|i| i.bytes).sum()
    }

    pub fn largest(&self) -> Option<&MemoryItem> {
        self.items.iter().max_by_key(|i| i.bytes)
    }

    /// What one frame of `world` allocates in the mode it is set to (`RenderMode`; none: raster).
    pub fn of(world: &mut World) -> MemoryEstimate {
        let mode = world.get_resource::<RenderMode>().copied().unwrap_or_default();
        let mut items = Vec::new();
        let mut item = |what: String, bytes: u64, lowered_by: &str| {
            if bytes > 0 {
                items.push(MemoryItem { what, bytes, lowered_by: lowered_by.into() });
            }
        };
        let size = "the camera's width and height (--width, --height)";
        let mut cameras = world.query::<(Entity, &Camera, Option<&Name>, Has<Reference>)>();
        let cameras: Vec<_> =
            cameras.iter(world).map(|(e, c, n, r)| (entity_label("camera", n, e), c.clone(), r)).collect();
        for (name, camera, reference) in &cameras {
            let pixels = camera.width as u64 * camera.height as u64;
            if mode.raster {
                let per_pixel = match camera.aa {
                    AntiAliasing::None => 12,
                    AntiAliasing::Fxaa => 24,
                    AntiAliasing::Taa { .. } => 44,
                };
                item(format!("raster film of {name}"), pixels * per_pixel, size);
            }
            if mode.trace.is_some() || *reference {
                item(format!("traced film of {name}"), pixels * 36, size);
            }
        }
        let tracing = mode.trace.is_some() || cameras.iter().any(|c| c.2);
        let handles: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
        let meshes = world.resource::<Assets<Mesh>>();
        let (mut vertices, mut triangles, mut unique) = (0u64, 0u64, HashSet::new());
        let mut bvh = 0u64;
        for handle in handles {
            let m = meshes.get(handle);
            vertices += m.positions().len() as u64;
            triangles += m.triangles().len() as u64;
            if unique.insert(handle) {
                bvh += m.triangles().len() as u64 * BVH_BYTES_PER_TRIANGLE;
            }
        }
        if mode.raster {
            item(
                "rasterizer's vertices and triangles (every mesh entity)".into(),
                vertices * VERTEX_BYTES + triangles * TRIANGLE_BYTES,
                "fewer or simpler meshes",
            );
        }
        if tracing {
            item("traced meshes' BVHs (one per mesh)".into(), bvh, "simpler meshes");
        }
        let texels: u64 = world.resource::<Assets<Texture>>().iter().map(|(_, t)| t.bytes()).sum();
        item("textures with their mip levels".into(), texels, "smaller texture images");
        let map = |settings: Option<&ShadowSettings>| {
            let resolution = settings.map_or(ShadowSettings::default().resolution, |s| s.resolution) as u64;
            resolution * resolution * 4
        };
        let shadow = "the light's shadow.resolution";
        if mode.raster {
            let mut lights = world.query::<(Entity, Option<&Name>, Option<&ShadowSettings>, LightShadows)>();
            for (entity, name, settings, kind) in lights.iter(world) {
                let maps = match kind {
                    (Some(p), _, _, _) if p.shadows => 6,
                    (_, Some(s), _, _) if s.shadows => 1,
                    (_, _, Some(a), _) if a.shadows => 6,
                    (_, _, _, Some(d)) if d.shadows => {
                        let cascades = settings.map_or(CascadeSettings::default().count, |s| s.cascades.count);
                        cascades as u64 * cameras.len() as u64
                    }
                    _ => 0,
                };
                item(format!("shadow maps of {}", entity_label("light", name, entity)), maps * map(settings), shadow);
            }
        }
        MemoryEstimate { items }
    }

    /// Refuses a render whose estimate exceeds `available` bytes, naming the total, the
    /// largest item and the option that lowers it.
    pub fn check(&self, available: u64) -> Result<(), crate::Error> {
        let total = self.total();
        match self.largest() {
            Some(largest) if total > available => Err(crate::Error::OutOfMemory {
                needed: total,
                available,
                largest: format!("{} ({}; lower {})", largest.what, gib(largest.bytes), largest.lowered_by),
            }),
            _ => Ok(()),
        }
    }
}

/// The light kinds that can cast shadows, as one query item.
type LightShadows = (
    Option<&'static PointLight>,
    Option<&'static SpotLight>,
    Option<&'static AreaLight>,
    Option<&'static DirectionalLight>,
);

/// Bytes as GiB with two decimals.
pub fn gib(bytes: u64) -> String {
    format!("{:.2} GiB", bytes as f64 / (1u64 << 30) as f64)
}

/// The memory the machine can give without swapping (Linux: `MemAvailable`), if known.
pub fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
}
