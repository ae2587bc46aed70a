//! Lighting a surface point for the raster pass: emission, ambient, every punctual light and
//! every area light, through the materials' shared BRDF `eval`, each light attenuated by its
//! shadow maps where it has them.

use candela_engine::material::Material;
use glam::Vec3;

use crate::raster::image_based::IblPoint;
use crate::raster::{Eye, Lighting, PunctualSource, area_reflected, punctual_reflected};

/// A surface point to shade, in world space.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    pub position: Vec3,
    /// Unit shading normal, on the viewer's side for two-sided surfaces.
    pub normal: Vec3,
    /// Unit normal of the surface's plane (the triangle's), for shadow lookups.
    pub geometric_normal: Vec3,
    /// The surface's normal curvature across the triangle (`triangle_curvature`), for refraction
    /// of the environment map.
    pub curvature: f32,
    /// The position's change per pixel step along x and y (zero where no image-based light
    /// needs it): the footprint of a sun's glint.
    pub dp: (Vec3, Vec3),
}

impl SurfacePoint {
    /// A point lit with `normal` as its plane's too, with no curvature and no footprint: a
    /// vertex (Gouraud) or a triangle's centroid (flat shading).
    pub fn flat(position: Vec3, normal: Vec3) -> SurfacePoint {
        SurfacePoint { position, normal, geometric_normal: normal, curvature: 0.0, dp: (Vec3::ZERO, Vec3::ZERO) }
    }
}

/// The mean normal curvature of a triangle along its edges, (nⱼ − nᵢ)·(pⱼ − pᵢ)/|pⱼ − pᵢ|²:
/// exactly 1/R on a sphere of radius R with exact vertex normals, 0 on a flat one, negative
/// where it is concave. Degenerate edges are left out.
pub fn triangle_curvature(positions: [Vec3; 3], normals: [Vec3; 3]) -> f32 {
    let (mut sum, mut edges) = (0.0, 0.0);
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        let d = positions[j] - positions[i];
        let length2 = d.length_squared();
        if length2 > 0.0 {
            sum += (normals[j] - normals[i]).dot(d) / length2;
            edges += 1.0;
        }
    }
    if edges > 0.0 { sum / edges } else { 0.0 }
}

impl Lighting {
    /// Outgoing radiance at `s` towards the eye.
    ///
    /// Each light's reflection is `punctual_reflected` or the sum of `area_reflected` over an
    /// emitter's triangles. Shadowed lights multiply it by the visibility their (filtered) maps
    /// give — for area lights the usual separation of visibility from the unoccluded integral,
    /// exact for a fully lit or fully hidden light and approximate in penumbrae.
    pub fn radiance(&self, material: &Material, s: SurfacePoint, eye: Eye) -> Vec3 {
        let (p, n) = (s.position, s.normal);
        let wo = match eye {
            Eye::Point(e) => (e - p).normalize_or_zero(),
            Eye::Direction(d) => d,
        };
        let surface = &material.surface;
        let mut radiance = material.emission + self.ambient * surface.ambient_albedo() * material.occlusion;
        if let Some(image_based) = &self.image_based {
            let at = IblPoint { n, wo, curvature: s.curvature, occlusion: material.occlusion, dp: s.dp };
            radiance += image_based.reflected(surface, at);
        }
        for PunctualSource { light, shadow, diffuse_only } in &self.punctual {
            let reflected = punctual_reflected(surface, p, n, wo, light, *diffuse_only);
            if reflected != Vec3::ZERO {
                radiance += reflected * shadow.as_ref().map_or(1.0, |sh| sh.visibility(p, s.geometric_normal));
            }
        }
        if n.dot(wo) > 0.0 {
            for emitter in &self.area {
                let unoccluded: Vec3 = emitter.triangles.iter().map(|t| area_reflected(surface, p, n, wo, t)).sum();
                if unoccluded != Vec3::ZERO {
                    let visible = emitter.shadow.as_ref().map_or(1.0, |sh| sh.visibility(p, s.geometric_normal));
                    radiance += unoccluded * visible;
                }
            }
        }
        radiance
    }
}
