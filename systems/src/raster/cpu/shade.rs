//! Lighting a surface point for the raster pass: emission + ambient + every punctual light
//! + every area light, through the materials' shared BRDF `eval`.

use candela_engine::light::{EmissiveTriangle, PunctualLight, polygon_projected_solid_angle};
use candela_engine::material::Material;
use glam::Vec3;

/// Where the viewer is, for the outgoing direction wo.
#[derive(Clone, Copy, Debug)]
pub enum Eye {
    Point(Vec3),
    /// Orthographic: wo is the same everywhere (towards the camera).
    Direction(Vec3),
}

/// The lights of the frame in world space.
#[derive(Debug, Default)]
pub struct Lighting {
    pub punctual: Vec<PunctualLight>,
    pub area: Vec<EmissiveTriangle>,
    pub ambient: Vec3,
}

impl Lighting {
    /// Outgoing radiance at `p` towards the eye, for unit shading normal `n` (on the viewer's
    /// side for two-sided surfaces).
    ///
    /// Area lights: the Lambertian part is exact and unoccluded (Lambert's polygon formula); the
    /// glossy part uses one representative direction, towards the centroid of the light's part
    /// above the horizon, times the same projected solid angle — exact as the light shrinks,
    /// and a documented over-smoothing of highlights from large lights.
    pub fn radiance(&self, material: &Material, p: Vec3, n: Vec3, eye: Eye) -> Vec3 {
        let wo = match eye {
            Eye::Point(e) => (e - p).normalize_or_zero(),
            Eye::Direction(d) => d,
        };
        let surface = &material.surface;
        let mut radiance = material.emission + self.ambient * surface.ambient_albedo();
        for light in &self.punctual {
            if let Some(incident) = light.incident(p) {
                let cos = n.dot(incident.wi);
                if cos > 0.0 {
                    radiance += surface.eval(n, wo, incident.wi) * incident.irradiance * cos;
                }
            }
        }
        if n.dot(wo) > 0.0 {
            for light in &self.area {
                if !light.faces(p) {
                    continue;
                }
                if let Some((projected_solid_angle, wi)) = polygon_projected_solid_angle(p, n, &light.vertices) {
                    let f = surface.diffuse_brdf() + surface.glossy_eval(n, wo, wi);
                    radiance += f * light.radiance * projected_solid_angle;
                }
            }
        }
        radiance
    }
}
