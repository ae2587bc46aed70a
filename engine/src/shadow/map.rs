//! Shadow maps as the shadow pass leaves them for the passes that shade: rendered depth
//! (`DepthMap`) and every light's maps of the frame (`ShadowMaps`). Plain data: any backend
//! that renders depth fills them, and the lookups in `filter` read them.

use std::collections::HashMap;
use std::sync::Arc;

use bevy_ecs::entity::Entity;
use bevy_ecs::resource::Resource;

use super::filter::LightShadow;
use super::view::ShadowView;

/// A rendered shadow map.
#[derive(Clone, Debug)]
pub struct DepthMap {
    pub view: ShadowView,
    /// Row-major; `f32::INFINITY` where no caster is.
    pub depth: Vec<f32>,
    /// The smallest depth stored (∞ if none): where the nearest blocker can be, for PCSS.
    pub nearest: f32,
    pub triangles: u64,
}

impl DepthMap {
    pub fn at(&self, i: u32, j: u32) -> f32 {
        self.depth[j as usize * self.view.resolution as usize + i as usize]
    }
}

/// Whose maps: a light, and for directional lights the camera its cascades follow.
pub type MapKey = (Entity, Option<Entity>);

/// This frame's shadow maps. Spot, point and area lights have one set for every camera;
/// directional lights one per camera (cascades follow the view). Each set keeps the signature
/// of what it was rendered from — the light, its settings, every caster's mesh and transform,
/// and for cascades the camera — and is reused while that does not change, so a static scene
/// renders its shadow maps once.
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
