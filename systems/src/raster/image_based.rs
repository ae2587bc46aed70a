//! Image-based lighting in the rasterizers: what an environment map reflects from a surface
//! point towards the eye, read from the map's prepared form (`engine::light::image_based`), and
//! the background pixels that see the map itself. The tracer samples the map instead; these
//! kernels are the approximations `candela compare` measures against it (docs/environment.md).
//!
//! Per surface model:
//! - the Lambertian part: albedo/π times the irradiance of the order-2 spherical harmonics,
//!   times the occlusion map;
//! - a GGX lobe (rough conductor, glTF metallic-roughness, rough dielectric's reflection): the
//!   split sum, (F0·A + B) times the radiance prefiltered at the reflected direction and the
//!   lobe's roughness, with F0 the conductor's exact normal-incidence Fresnel (Schlick's curve
//!   elsewhere: a few percent at grazing angles for gold) and, behind `multiscatter`,
//!   Filament's compensation; an occlusion map darkens it by Lagarde's specular occlusion;
//! - a mirror: its exact Fresnel times the map along the reflected direction;
//! - a smooth dielectric: Fresnel's share reflected, the rest refracted in, across and out once
//!   (internal reflections dropped), through a ball of the surface's curvature (exact for a
//!   sphere, whose vertex normals give its radius exactly) or, where the surface is flat or
//!   concave, through a thin slab that leaves the direction unchanged; a rough one reads both
//!   at its roughness;
//! - Blinn-Phong: its specular colour times the radiance prefiltered at the GGX roughness of the
//!   same lobe width (α = √(2/(n + 2))), an approximation with no Fresnel, like the model;
//! - a sun taken out of the map's mirror rung comes back in that rung's share of each lookup as
//!   its glint (`SunDisc::glint`): the sun's disc averaged over the directions a pixel's lookup
//!   sweeps — the shading normal moved across the pixel by the surface's curvature, reflected
//!   or refracted as the lookup is — so a sub-pixel sun in a mirror keeps its energy. The view
//!   direction's own change across the pixel (|dp|/distance; a seventh of the normal's on the
//!   shipped scenes) is left out.

use std::f32::consts::PI;
use std::sync::Arc;

use bevy_ecs::prelude::*;
use candela_engine::assets::{Assets, Handle};
use candela_engine::frame::{FrameReport, PassId, PassTimer};
use candela_engine::light::image_based::{ImageBasedLight, ImageBasedSettings, LEVELS, dfg, dfg_table, mirror_share};
use candela_engine::light::{Environment, SceneLights};
use candela_engine::material::Surface;
use candela_engine::material::fresnel::{fresnel_conductor, fresnel_dielectric};
use candela_engine::material::microfacet::{Ggx, reflect};
use candela_engine::texture::Texture;
use glam::{Quat, Vec3};

/// The WGSL twin (`image_based.wgsl`).
pub const IMAGE_BASED_WGSL: &str = include_str!("image_based.wgsl");

/// An environment map as the raster pass lights with it.
#[derive(Clone, Debug)]
pub struct ImageBasedSource {
    pub light: Arc<ImageBasedLight>,
    /// Turns world directions into the map's frame.
    pub map_from_world: Quat,
    mean_radiance: Vec3,
    /// The texture assets the GPU reads it from: the ladder's rungs (the map's own image first)
    /// and the DFG table; `None` for a map that is no asset.
    pub textures: Option<([Handle<Texture>; LEVELS], Handle<Texture>)>,
}

/// A shading point as image-based lighting needs it, in world space.
#[derive(Clone, Copy, Debug)]
pub struct IblPoint {
    /// Unit shading normal, on the viewer's side.
    pub n: Vec3,
    /// Unit direction towards the eye.
    pub wo: Vec3,
    /// The surface's normal curvature (1/radius, > 0 convex), for refraction (module doc).
    pub curvature: f32,
    /// The occlusion map's value (1: none).
    pub occlusion: f32,
    /// The world position's change per pixel step along x and along y (the rasterizers'
    /// analytic derivatives): the pixel's footprint for a sun's glint.
    pub dp: (Vec3, Vec3),
}

impl ImageBasedSource {
    /// `light`, prepared from a map whose mean radiance is `mean_radiance`, placed so that
    /// `map_from_world` turns world directions into its frame; `textures` its assets, if any.
    pub fn new(
        light: Arc<ImageBasedLight>,
        map_from_world: Quat,
        mean_radiance: Vec3,
        textures: Option<([Handle<Texture>; LEVELS], Handle<Texture>)>,
    ) -> ImageBasedSource {
        ImageBasedSource { light, map_from_world, mean_radiance, textures }
    }

    /// The map's mean radiance: what the wgpu rasterizer lights with, as ambient light, where
    /// the map is no texture asset.
    pub fn mean_radiance(&self) -> Vec3 {
        self.mean_radiance
    }

    /// The map's radiance along world direction `d` (unit): the background.
    pub fn background(&self, d: Vec3) -> Vec3 {
        self.light.background(self.map_from_world * d)
    }

    fn prefiltered(&self, d: Vec3, rho: f32) -> Vec3 {
        self.light.prefiltered(self.map_from_world * d, rho)
    }

    /// Radiance the environment reflects (and a dielectric transmits) from the point towards
    /// the eye (module doc).
    pub fn reflected(&self, surface: &Surface, at: IblPoint) -> Vec3 {
        let IblPoint { n, wo, curvature, occlusion, dp } = at;
        let mu = n.dot(wo);
        if mu <= 0.0 {
            return Vec3::ZERO;
        }
        let r = reflect(wo, n);
        let diffuse = surface.ambient_albedo() / PI * self.light.irradiance(self.map_from_world * n) * occlusion;
        // Each model gives the weight and roughness of its reflection, and of its transmission
        // (along a direction) if it has one; the map is read once for each, after the match
        // (so the WGSL twin, which llvmpipe inlines call by call, reads it at two sites only).
        let (reflection, rho, transmission, ior) = match surface {
            Surface::Black | Surface::Diffuse(_) => (Vec3::ZERO, 0.0, None, 1.0),
            Surface::Conductor(c) if c.ggx.is_smooth() => (fresnel_conductor(mu, c.eta, c.k) * c.tint, 0.0, None, 1.0),
            Surface::Conductor(c) => {
                let rho = perceptual(&c.ggx);
                (c.tint * self.split_sum(fresnel_conductor(1.0, c.eta, c.k), mu, rho, occlusion), rho, None, 1.0)
            }
            Surface::Pbr(p) => (self.split_sum(p.f0(), mu, p.roughness, occlusion), p.roughness, None, 1.0),
            Surface::BlinnPhong(b) => (b.specular, (2.0 / (b.shininess + 2.0)).sqrt().sqrt(), None, 1.0),
            Surface::Dielectric(d) => {
                let rho = if d.is_specular() { 0.0 } else { perceptual(&d.ggx) };
                let fresnel = fresnel_dielectric(mu, d.ior).0;
                let through = (1.0 - fresnel) * (1.0 - fresnel) * d.tint;
                (Vec3::splat(fresnel), rho, Some((through, refracted_through(n, wo, d.ior, curvature))), d.ior)
            }
        };
        let mut specular = reflection * self.prefiltered(dominant_direction(n, r, rho), rho);
        if let Some((weight, direction)) = transmission {
            specular += weight * self.prefiltered(direction, rho);
        }
        // The sun taken out of the mirror rung, in that rung's share, along both lookups.
        let share = mirror_share(rho);
        if let Some(sun) = self.light.sun().filter(|_| share > 0.0 && reflection != Vec3::ZERO) {
            let moved = (moved_normal(n, curvature, dp.0), moved_normal(n, curvature, dp.1));
            let footprint = reflection_footprint(r, wo, moved);
            let mut glint = reflection * sun.glint(self.map_from_world * r, footprint);
            if let Some((weight, direction)) = transmission {
                let footprint = refraction_footprint(direction, wo, ior, curvature, moved);
                glint += weight * sun.glint(self.map_from_world * direction, footprint);
            }
            specular += glint * share;
        }
        diffuse + specular
    }
}

/// The normal one pixel step `step` (world) away on a surface of curvature `curvature`: n
/// moved by κ times the step's tangential part (exact to first order on a sphere).
fn moved_normal(n: Vec3, curvature: f32, step: Vec3) -> Vec3 {
    (n + (step - n * n.dot(step)) * curvature).normalize()
}

/// The solid angle of the parallelogram that unit directions `d`, `dx`, `dy` span (small).
fn swept(d: Vec3, dx: Vec3, dy: Vec3) -> f32 {
    (dx - d).cross(dy - d).length()
}

/// The solid angle a pixel's reflected directions sweep: `r` about the normal at the pixel's
/// centre, and the reflections about the normals `moved` one step along x and along y.
fn reflection_footprint(r: Vec3, wo: Vec3, moved: (Vec3, Vec3)) -> f32 {
    swept(r, reflect(wo, moved.0), reflect(wo, moved.1))
}

/// The same for the directions refracted through a ball of the surface's curvature: `t` at the
/// pixel's centre.
fn refraction_footprint(t: Vec3, wo: Vec3, ior: f32, curvature: f32, moved: (Vec3, Vec3)) -> f32 {
    swept(t, refracted_through(moved.0, wo, ior, curvature), refracted_through(moved.1, wo, ior, curvature))
}

impl ImageBasedSource {
    /// The split sum's scale for a GGX lobe of perceptual roughness `rho` and Schlick `f0` at view
    /// cosine `mu` — F0·A + B, with Filament's compensation behind `multiscatter` — darkened by
    /// the specular occlusion of `occlusion`.
    fn split_sum(&self, f0: Vec3, mu: f32, rho: f32, occlusion: f32) -> Vec3 {
        let ab = dfg(mu, rho);
        let mut scale = f0 * ab.x + Vec3::splat(ab.y);
        if self.light.settings().multiscatter && ab.x + ab.y > 0.0 {
            scale *= Vec3::ONE + f0 * (1.0 / (ab.x + ab.y) - 1.0);
        }
        scale * specular_occlusion(mu, occlusion, rho * rho)
    }
}

/// Where a GGX lobe of perceptual roughness `rho` reflecting about the unit normal `n` points
/// most: from the mirror direction `r` toward `n` as the lobe widens (its off-specular peak),
/// by Lagarde and de Rousiers' fit (2014, "Moving Frostbite to PBR", §4.9.3) — the prefiltered
/// ladder is averaged about its lookup direction, and r alone reads it too near the horizon
/// at grazing views. ρ = 0 gives r.
pub fn dominant_direction(n: Vec3, r: Vec3, rho: f32) -> Vec3 {
    let alpha = rho * rho;
    let smoothness = (1.0 - alpha).clamp(0.0, 1.0);
    n.lerp(r, smoothness * (smoothness.sqrt() + alpha)).normalize()
}

/// ρ = √α of an isotropic-equivalent lobe (the geometric mean of an anisotropic one's α).
fn perceptual(ggx: &Ggx) -> f32 {
    (ggx.alpha_x * ggx.alpha_y).sqrt().sqrt()
}

/// Lagarde & de Rousiers 2014 (Moving Frostbite to PBR, eq. 24): the share of the specular lobe
/// an ambient occlusion `ao` leaves, at view cosine `mu` and GGX `alpha`; 1 where ao = 1.
fn specular_occlusion(mu: f32, ao: f32, alpha: f32) -> f32 {
    if ao >= 1.0 {
        return 1.0;
    }
    ((mu + ao).powf((-16.0 * alpha - 1.0).exp2()) - 1.0 + ao).clamp(0.0, 1.0)
}

/// The direction light leaves a dielectric of index `ior` in, having entered at a point with
/// normal `n` seen from `wo` (module doc): through a ball of radius 1/`curvature`, or a thin
/// slab where the curvature is not positive. By a ball's symmetry the exit meets the surface at
/// the entry's refracted angle, so it always refracts out (no total internal reflection).
pub fn refracted_through(n: Vec3, wo: Vec3, ior: f32, curvature: f32) -> Vec3 {
    let incoming = -wo;
    let Some(t) = refract(incoming, n, 1.0 / ior) else { return incoming };
    if curvature <= 0.0 {
        return incoming;
    }
    let radius = 1.0 / curvature;
    // The ball is tangent at the entry: centre at −n·R; the chord along t has length 2R(−n·t).
    let exit = t * (2.0 * radius * -n.dot(t));
    let outward = (exit + n * radius) / radius;
    refract(t, -outward, ior).unwrap_or(t)
}

/// Snell's law: `d` (unit, travelling) refracted at a surface whose unit normal `n` faces it
/// (n·d < 0), with `eta` = η_from/η_to; `None` under total internal reflection.
fn refract(d: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = -n.dot(d);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    (sin2_t < 1.0).then(|| (eta * d + (eta * cos_i - (1.0 - sin2_t).sqrt()) * n).normalize())
}

/// The scene's map prepared for image-based lighting, kept while the map and its settings stay:
/// the prefiltering is the costly part (docs/environment.md measures it). Its levels and the
/// DFG table are texture assets, so the GPU reads them from the texture pool.
#[derive(Resource, Debug, Default)]
pub struct PreparedImageBased {
    /// What the light was prepared from: the map's address and the settings.
    key: Option<(usize, ImageBasedSettings)>,
    light: Option<Arc<ImageBasedLight>>,
    /// The prefiltered levels' texture assets, reused when the map or settings change.
    levels: Vec<Handle<Texture>>,
    /// The mirror rung's asset where the sun is taken out of it (`ImageBasedLight::sunless_map`).
    sunless: Option<Handle<Texture>>,
    dfg: Option<Handle<Texture>>,
}

impl PreparedImageBased {
    /// The light prepared for `lights`' map, if it has one.
    pub fn for_lights(&self, lights: &SceneLights) -> Option<ImageBasedSource> {
        let Some(Environment::Map(placed)) = &lights.environment else { return None };
        let light = self.light.clone()?;
        let mean_radiance = placed.map.mean_radiance();
        let textures = match (placed.texture, self.dfg) {
            (Some(map), Some(dfg)) if self.levels.len() == LEVELS - 1 => {
                let mirror = if light.sunless_map().is_some() { self.sunless } else { Some(map) };
                mirror.map(|m| (std::array::from_fn(|k| if k == 0 { m } else { self.levels[k - 1] }), dfg))
            }
            _ => None,
        };
        Some(ImageBasedSource::new(light, placed.world_from_map.inverse(), mean_radiance, textures))
    }
}

/// Prepares the scene's environment map for the raster pass when it or its settings changed.
pub fn prepare_image_based_light(
    lights: Res<SceneLights>,
    mut prepared: ResMut<PreparedImageBased>,
    mut textures: ResMut<Assets<Texture>>,
    mut report: ResMut<FrameReport>,
) {
    let Some(Environment::Map(placed)) = &lights.environment else {
        prepared.light = None;
        prepared.key = None;
        return;
    };
    let key = (Arc::as_ptr(&placed.map) as usize, placed.image_based);
    if prepared.key == Some(key) {
        return;
    }
    let timer = PassTimer::start();
    let light = ImageBasedLight::new(&placed.map, placed.image_based);
    if prepared.dfg.is_none() {
        prepared.dfg = Some(textures.add(dfg_table().clone()));
    }
    for (k, level) in light.prefiltered_levels().iter().enumerate() {
        match prepared.levels.get(k) {
            Some(&h) => *textures.get_mut(h) = level.clone(),
            None => {
                let h = textures.add(level.clone());
                prepared.levels.push(h);
            }
        }
    }
    if let Some(sunless) = light.sunless_map() {
        match prepared.sunless {
            Some(h) => *textures.get_mut(h) = sunless.clone(),
            None => prepared.sunless = Some(textures.add(sunless.clone())),
        }
    }
    let texels = light.prefiltered_texels();
    prepared.light = Some(Arc::new(light));
    prepared.key = Some(key);
    report.ran(PassId::Raster, timer.ms(), &[("ibl_prefiltered", 1), ("ibl_prefiltered_texels", texels)]);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exit direction of a ray through a glass ball of radius `radius` at the origin,
    /// traced: enter, cross to the far side by intersecting the sphere, leave.
    fn traced_through_ball(origin: Vec3, d: Vec3, radius: f32, ior: f32) -> Vec3 {
        let hit = |o: Vec3, d: Vec3, far: bool| {
            let b = o.dot(d);
            let disc = (b * b - (o.length_squared() - radius * radius)).sqrt();
            o + d * if far { -b + disc } else { -b - disc }
        };
        let p = hit(origin, d, false);
        let t = refract(d, p / radius, 1.0 / ior).unwrap();
        let q = hit(p, t, true);
        refract(t, -q / radius, ior).unwrap()
    }

    #[test]
    fn refraction_through_a_ball_of_the_surfaces_curvature_is_exact_for_a_sphere() {
        let eye = Vec3::new(0.0, 0.0, 5.0);
        for (x, y) in [(0.0, 0.0), (0.3, 0.1), (-0.5, 0.4), (0.1, -0.85)] {
            let d = (Vec3::new(x, y, 0.0) - eye).normalize();
            let b = eye.dot(d);
            let p = eye + d * (-b - (b * b - (eye.length_squared() - 4.0)).sqrt());
            let n = p / 2.0;
            let ours = refracted_through(n, -d, 1.5, 0.5);
            let traced = traced_through_ball(eye, d, 2.0, 1.5);
            // f32 rounding of two refractions and a chord (measured ≤ 3e-7).
            assert!((ours - traced).length() < 1e-5, "({x}, {y}): {ours} vs {traced}");
        }
        // A flat surface (curvature 0) leaves the direction unchanged (a thin slab).
        let d = Vec3::new(0.3, 0.0, -1.0).normalize();
        assert!((refracted_through(Vec3::Z, -d, 1.5, 0.0) - d).length() < 1e-6);
    }
}
