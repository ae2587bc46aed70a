//! The lights of one view, for both twins: punctual lights and emissive meshes with the
//! shadow maps the camera sees, and the ambient term; and what one light reflects towards the
//! eye (`punctual_reflected`, `area_reflected`), the binding-free kernels of the raster's
//! shading, whose WGSL twins are `lighting.wgsl`'s. `cpu/shade.rs` lights a point with them;
//! the GPU twin writes the lights into its tables and loops over them in `raster.wgsl`.

use std::sync::Arc;

use candela_engine::light::{EmissiveTriangle, PunctualLight, polygon_projected_solid_angle};
use candela_engine::material::Surface;
use candela_engine::shadow::LightShadow;
use glam::Vec3;

use super::image_based::ImageBasedSource;

/// The WGSL twin of this file's kernels; needs `BSDF` and `LIGHTS` before it.
pub const LIGHTING_WGSL: &str = include_str!("lighting.wgsl");

/// A point, spot or directional light with its shadow maps if it casts shadows.
#[derive(Debug)]
pub struct PunctualSource {
    pub light: PunctualLight,
    pub shadow: Option<Arc<LightShadow>>,
    /// An environment map's sun: it lights the Lambertian part alone (its glint stays in the
    /// prefiltered map, `image_based`).
    pub diffuse_only: bool,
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
    /// The environment map, lit by (`image_based`).
    pub image_based: Option<ImageBasedSource>,
}

/// Radiance `light` reflects from `p` (unit shading normal `n`) towards `wo`, before its
/// shadow: zero where it sends nothing to `p` or arrives from below the surface. With
/// `diffuse_only`, by the Lambertian part of the BRDF alone (an environment map's sun).
pub fn punctual_reflected(
    surface: &Surface,
    p: Vec3,
    n: Vec3,
    wo: Vec3,
    light: &PunctualLight,
    diffuse_only: bool,
) -> Vec3 {
    let Some(incident) = light.incident(p) else { return Vec3::ZERO };
    let cos = n.dot(incident.wi);
    if cos <= 0.0 || n.dot(wo) <= 0.0 && diffuse_only {
        return Vec3::ZERO;
    }
    let f = if diffuse_only { surface.diffuse_brdf() } else { surface.eval(n, wo, incident.wi) };
    f * incident.irradiance * cos
}

/// Radiance the emissive `triangle` reflects from `p` towards `wo`, unoccluded. The Lambertian
/// part is exact (Lambert's polygon formula); the glossy part uses one representative
/// direction, towards the centroid of the light's part above the horizon, times the same
/// projected solid angle — exact as the light shrinks, and a documented over-smoothing of
/// highlights from large lights.
pub fn area_reflected(surface: &Surface, p: Vec3, n: Vec3, wo: Vec3, triangle: &EmissiveTriangle) -> Vec3 {
    if !triangle.faces(p) {
        return Vec3::ZERO;
    }
    let Some((projected_solid_angle, wi)) = polygon_projected_solid_angle(p, n, &triangle.vertices) else {
        return Vec3::ZERO;
    };
    (surface.diffuse_brdf() + surface.glossy_eval(n, wo, wi)) * triangle.radiance * projected_solid_angle
}
