//! Lighting a surface point for the raster pass: emission, ambient, every punctual light and
//! every area light, through the materials' shared BRDF `eval`, each light attenuated by its
//! shadow maps where it has them.

use candela_engine::light::polygon_projected_solid_angle;
use candela_engine::material::Material;
use glam::Vec3;

use crate::raster::{Eye, Lighting, PunctualSource};

/// A surface point to shade, in world space.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    pub position: Vec3,
    /// Unit shading normal, on the viewer's side for two-sided surfaces.
    pub normal: Vec3,
    /// Unit normal of the surface's plane (the triangle's), for shadow lookups.
    pub geometric_normal: Vec3,
}

impl Lighting {
    /// Outgoing radiance at `s` towards the eye.
    ///
    /// Area lights: the Lambertian part is exact and unoccluded (Lambert's polygon formula); the
    /// glossy part uses one representative direction, towards the centroid of the light's part
    /// above the horizon, times the same projected solid angle — exact as the light shrinks,
    /// and a documented over-smoothing of highlights from large lights. Shadowed emitters
    /// multiply both by the visibility their (PCSS-filtered) cube map gives — the usual
    /// separation of visibility from the unoccluded integral, exact for a fully lit or fully
    /// hidden light and approximate in penumbrae.
    pub fn radiance(&self, material: &Material, s: SurfacePoint, eye: Eye) -> Vec3 {
        let (p, n) = (s.position, s.normal);
        let wo = match eye {
            Eye::Point(e) => (e - p).normalize_or_zero(),
            Eye::Direction(d) => d,
        };
        let surface = &material.surface;
        let mut radiance = material.emission + self.ambient * surface.ambient_albedo();
        for PunctualSource { light, shadow } in &self.punctual {
            if let Some(incident) = light.incident(p) {
                let cos = n.dot(incident.wi);
                if cos > 0.0 {
                    let visible = shadow.as_ref().map_or(1.0, |sh| sh.visibility(p, s.geometric_normal));
                    if visible > 0.0 {
                        radiance += surface.eval(n, wo, incident.wi) * incident.irradiance * (cos * visible);
                    }
                }
            }
        }
        if n.dot(wo) > 0.0 {
            for emitter in &self.area {
                let mut unoccluded = Vec3::ZERO;
                for light in &emitter.triangles {
                    if !light.faces(p) {
                        continue;
                    }
                    if let Some((projected_solid_angle, wi)) = polygon_projected_solid_angle(p, n, &light.vertices) {
                        let f = surface.diffuse_brdf() + surface.glossy_eval(n, wo, wi);
                        unoccluded += f * light.radiance * projected_solid_angle;
                    }
                }
                if unoccluded != Vec3::ZERO {
                    let visible = emitter.shadow.as_ref().map_or(1.0, |sh| sh.visibility(p, s.geometric_normal));
                    radiance += unoccluded * visible;
                }
            }
        }
        radiance
    }
}
