//! The lights of one view, for both twins: punctual lights and emissive meshes with the
//! shadow maps the camera sees, and the ambient term. `cpu/shade.rs` lights a point with them;
//! the GPU twin writes them into its light tables.

use std::sync::Arc;

use candela_engine::light::{EmissiveTriangle, PunctualLight};
use candela_engine::shadow::LightShadow;
use glam::Vec3;

/// A point, spot or directional light with its shadow maps if it casts shadows.
#[derive(Debug)]
pub struct PunctualSource {
    pub light: PunctualLight,
    pub shadow: Option<Arc<LightShadow>>,
}

/// One emissive mesh as an area light.
#[derive(Debug, Default)]
pub struct AreaEmitter {
    pub triangles: Vec<EmissiveTriangle>,
    pub shadow: Option<Arc<LightShadow>>,
}

/// The lights of one view in world space.
#[derive(Debug, Default)]
pub struct Lighting {
    pub punctual: Vec<PunctualSource>,
    pub area: Vec<AreaEmitter>,
    pub ambient: Vec3,
}
