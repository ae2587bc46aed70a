//! Light from the world: an equirectangular environment map (latitude-longitude, +y up), its
//! radiance Le(ω) bilinearly filtered, and its importance sampling by a piecewise-constant 2D
//! distribution over the image with the sin θ factor (Mitsuba 3's choice: the image's own grid,
//! so a sun one texel wide is one cell, where an equal-area remap would resample it).
//!
//! The map's frame: direction d ↦ θ = acos(d.y) from +y, φ = atan2(d.x, −d.z), image
//! coordinates u = ½ + φ/2π, v = θ/π. The image's centre is −z (where a camera looks by
//! default), +x a quarter to its right, +y its top row; seen from inside, the panorama is not
//! mirrored. The entity's rotation turns the map's frame into the world.
//!
//! The distribution's cell weights (`EnvironmentSampling::Luminance`) are the exact integrals
//! over each cell of the bilinearly filtered luminance (a tent (⅛, ¾, ⅛) over each axis's
//! neighbours: a cell spans half a texel either side of its texel's centre), times sin θ at
//! the cell's centre, so the pdf is > 0 wherever the filtered Le is, including beside a lone
//! bright texel; at the poles sin θ → 0 and directions there (sin θ = 0 exactly) are given pdf
//! 0 and never sampled. `Uniform` weighs cells by sin θ alone (the baseline it is measured
//! against); `Compensated` subtracts the sphere's mean luminance first (pbrt-v4's and
//! Mitsuba's MIS compensation, Karlík et al. 2019), leaving what is darker than the mean to
//! BSDF sampling — unbiased only where the integrator weighs both by MIS (the path and direct
//! integrators do); an estimator that samples lights alone (Whitted) draws by luminance from
//! the map's second distribution (`sample_without_mis`).

use std::f32::consts::PI;
use std::sync::Arc;

/// The WGSL twin (`environment.wgsl`); the shader declares `environment_word`.
pub const ENVIRONMENT_WGSL: &str = include_str!("environment.wgsl");

/// The WGSL twin of `direction_to_uv` and `uv_to_direction` (`environment_frame.wgsl`).
pub const ENVIRONMENT_FRAME_WGSL: &str = include_str!("environment_frame.wgsl");

use glam::{Quat, Vec2, Vec3};

use crate::assets::Handle;
use crate::gpu_bytes::GpuBytes;
use crate::image::luminance;
use crate::sampling::Distribution2D;
use crate::texture::{Texture, Wrap, WrapMode, bilinear};

/// The map's lookups: u wraps around the horizon, v stops at the poles.
pub const MAP_WRAP: Wrap = Wrap { u: WrapMode::Repeat, v: WrapMode::Clamp };

/// How an environment map's directions are drawn (module doc).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
pub enum EnvironmentSampling {
    Uniform,
    #[default]
    Luminance,
    Compensated,
}

#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    texture: Texture,
    /// Radiance scale.
    intensity: f32,
    distribution: Option<Distribution2D>,
    /// With `Compensated` sampling, the luminance distribution, for estimators without MIS
    /// (`sample_without_mis`); `None` otherwise, where `distribution` serves them too.
    without_mis: Option<Distribution2D>,
    /// ∫ Le dω / 4π: the constant environment of the same power.
    mean: Vec3,
    /// Its sun, if it has a clear one (`image_based::sun`), for the rasterizers.
    sun: Option<super::image_based::ExtractedSun>,
}

impl EnvironmentMap {
    /// `texture` (linear radiance, W·sr⁻¹·m⁻²) scaled by `intensity`, drawn by `sampling`.
    pub fn new(texture: Texture, intensity: f32, sampling: EnvironmentSampling) -> EnvironmentMap {
        let (w, h) = (texture.width() as usize, texture.height() as usize);
        let lum: Vec<f32> =
            (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| texel_luminance(&texture, x, y)).collect();
        let at = |x: i64, y: i64| lum[y.clamp(0, h as i64 - 1) as usize * w + x.rem_euclid(w as i64) as usize];
        const TENT: [f32; 3] = [0.125, 0.75, 0.125];
        let sin_theta = |y: usize| (PI * (y as f32 + 0.5) / h as f32).sin();
        // Each cell's integral of the filtered luminance, per unit of uv area.
        let mut integrals = vec![0.0f32; w * h];
        let mut mean = glam::DVec3::ZERO;
        for y in 0..h {
            for x in 0..w {
                let mut integral = 0.0;
                for (dy, ty) in TENT.iter().enumerate() {
                    for (dx, tx) in TENT.iter().enumerate() {
                        integral += ty * tx * at(x as i64 + dx as i64 - 1, y as i64 + dy as i64 - 1);
                    }
                }
                integrals[y * w + x] = integral;
                let texel = texture.texel(0, x as u32, y as u32).truncate();
                mean += (texel * sin_theta(y)).as_dvec3();
            }
        }
        let weight = |floor: f32| -> Vec<f32> {
            (0..w * h).map(|i| (integrals[i] - floor).max(0.0) * sin_theta(i / w)).collect()
        };
        let weights = match sampling {
            EnvironmentSampling::Uniform => (0..w * h).map(|i| sin_theta(i / w)).collect(),
            EnvironmentSampling::Luminance => weight(0.0),
            EnvironmentSampling::Compensated => {
                // The sphere's mean of the cells' luminance (weighted by their solid angles).
                let sum: f64 = (0..w * h).map(|i| (integrals[i] * sin_theta(i / w)) as f64).sum();
                let total: f64 = (0..h).map(|y| sin_theta(y) as f64 * w as f64).sum();
                let compensated = weight((sum / total) as f32);
                // A constant map has nothing above its mean: it is drawn by luminance.
                if compensated.iter().any(|&c| c > 0.0) { compensated } else { weight(0.0) }
            }
        };
        // ∫ Le dω = Σ Le sin θ · (2π/w)(π/h); over 4π.
        let mean = (mean * (2.0 * std::f64::consts::PI * std::f64::consts::PI / (w * h) as f64)
            / (4.0 * std::f64::consts::PI))
            .as_vec3()
            * intensity;
        let lit = intensity > 0.0;
        let distribution = if lit { Distribution2D::new(&weights, w, h) } else { None };
        let compensated = sampling == EnvironmentSampling::Compensated;
        let without_mis = if lit && compensated { Distribution2D::new(&weight(0.0), w, h) } else { None };
        let sun = super::image_based::extract_sun(&texture, intensity);
        EnvironmentMap { texture, intensity, distribution, without_mis, mean, sun }
    }

    pub fn texture(&self) -> &Texture {
        &self.texture
    }

    pub fn intensity(&self) -> f32 {
        self.intensity
    }

    /// The map's sun, in its frame, if it has a clear one (`image_based::sun`).
    pub fn sun(&self) -> Option<&super::image_based::ExtractedSun> {
        self.sun.as_ref()
    }

    /// The constant environment of the same power: ∫ Le dω / 4π.
    pub fn mean_radiance(&self) -> Vec3 {
        self.mean
    }

    /// Le arriving from the map-frame direction `d` (unit).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        bilinear(&self.texture, 0, MAP_WRAP, direction_to_uv(d)).truncate() * self.intensity
    }

    /// A map-frame direction drawn with density ∝ Le sin θ per cell, with its solid-angle
    /// density; `None` for a black map, or a draw at a pole.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        draw(self.distribution.as_ref()?, u)
    }

    /// `sample` for an estimator that samples lights alone, without MIS: by luminance under
    /// `Compensated` sampling too, so no direction with light has pdf 0.
    pub fn sample_without_mis(&self, u: Vec2) -> Option<(Vec3, f32)> {
        draw(self.without_mis.as_ref().or(self.distribution.as_ref())?, u)
    }

    /// The solid-angle density with which `sample` draws the map-frame direction `d`.
    pub fn pdf(&self, d: Vec3) -> f32 {
        let Some(distribution) = &self.distribution else { return 0.0 };
        let sin_theta = Vec2::new(d.x, d.z).length();
        if sin_theta == 0.0 {
            return 0.0;
        }
        distribution.pdf(direction_to_uv(d)) / (2.0 * PI * PI * sin_theta)
    }

    pub fn distribution(&self) -> Option<&Distribution2D> {
        self.distribution.as_ref()
    }

    /// The table `environment.wgsl` reads (its layout is written there): the header, turned by
    /// `world_from_map`, naming the image's level-0 record `texture_first` in the texture pool,
    /// then the distribution's tables.
    pub fn gpu_table(&self, world_from_map: Quat, texture_first: u32) -> GpuBytes {
        const HEADER_WORDS: u32 = 20;
        let mut out = GpuBytes::new();
        let (w, h) = (self.texture.width(), self.texture.height());
        let tables = self.distribution.as_ref().map(Distribution2D::tables);
        let (marginal, conditional, pdf) = tables.unwrap_or((&[], &[], &[]));
        let marginal_at = HEADER_WORDS;
        let conditional_at = marginal_at + marginal.len() as u32;
        let pdf_at = conditional_at + conditional.len() as u32;
        out.u32s(&[w, h, texture_first, tables.is_some() as u32, marginal_at, conditional_at, pdf_at]);
        out.f32s(&[self.intensity]);
        out.f32s(&glam::Mat3::from_quat(world_from_map).to_cols_array());
        out.u32s(&[0; 3]);
        debug_assert_eq!(out.len(), HEADER_WORDS as usize * 4);
        out.f32s(marginal).f32s(conditional).f32s(pdf);
        out
    }
}

/// A map-frame direction drawn from `distribution` over the image, with its solid-angle density.
fn draw(distribution: &Distribution2D, u: Vec2) -> Option<(Vec3, f32)> {
    let (uv, pdf_uv) = distribution.sample(u);
    let (d, sin_theta) = uv_to_direction(uv);
    (sin_theta > 0.0 && pdf_uv > 0.0).then(|| (d, pdf_uv / (2.0 * PI * PI * sin_theta)))
}

fn texel_luminance(texture: &Texture, x: usize, y: usize) -> f32 {
    luminance(texture.texel(0, x as u32, y as u32).truncate()).max(0.0)
}

/// The map's image coordinates of the unit direction `d` (module doc).
/// (θ by atan2 of sin θ = |d.xz| and cos θ = d.y: acos loses precision at the poles, where
/// the map's rows are narrowest.)
pub fn direction_to_uv(d: Vec3) -> Vec2 {
    let phi = d.x.atan2(-d.z);
    let theta = Vec2::new(d.x, d.z).length().atan2(d.y);
    Vec2::new(0.5 + phi / (2.0 * PI), theta / PI)
}

/// The unit direction at image coordinates `uv`, and its sin θ.
pub fn uv_to_direction(uv: Vec2) -> (Vec3, f32) {
    let phi = (uv.x - 0.5) * 2.0 * PI;
    let theta = uv.y * PI;
    let (sin_theta, cos_theta) = theta.sin_cos();
    let (sin_phi, cos_phi) = phi.sin_cos();
    (Vec3::new(sin_theta * sin_phi, cos_theta, -sin_theta * cos_phi), sin_theta)
}

/// The unit direction through the centre of texel (x, y) of a `width` × `height` map, and its
/// sin θ (the texel's solid angle is (2π/width)·(π/height)·sin θ).
pub fn texel_direction(width: u32, height: u32, x: u32, y: u32) -> (Vec3, f32) {
    uv_to_direction(Vec2::new((x as f32 + 0.5) / width as f32, (y as f32 + 0.5) / height as f32))
}

/// An environment map placed in the world: `world_from_map` turns its frame into the world's.
#[derive(Clone, Debug)]
pub struct PlacedEnvironment {
    pub map: Arc<EnvironmentMap>,
    pub world_from_map: Quat,
    /// The map's image as a texture asset (the GPU reads it from the texture pool).
    pub texture: Option<Handle<Texture>>,
    /// How the rasterizers prepare it.
    pub image_based: super::image_based::ImageBasedSettings,
}

impl PartialEq for PlacedEnvironment {
    /// The same map (one load is one `Arc`), placed alike: the frame's lights are compared every
    /// frame, and comparing the maps' texels would cost what loading them did.
    fn eq(&self, other: &PlacedEnvironment) -> bool {
        Arc::ptr_eq(&self.map, &other.map)
            && self.world_from_map == other.world_from_map
            && self.texture == other.texture
            && self.image_based == other.image_based
    }
}

impl PlacedEnvironment {
    /// Le arriving from the world direction `d` (unit).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.map.radiance(self.world_from_map.inverse() * d)
    }

    /// A world direction and its density (`EnvironmentMap::sample`).
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, f32)> {
        self.map.sample(u).map(|(d, pdf)| (self.world_from_map * d, pdf))
    }

    /// `EnvironmentMap::sample_without_mis`, in the world.
    pub fn sample_without_mis(&self, u: Vec2) -> Option<(Vec3, f32)> {
        self.map.sample_without_mis(u).map(|(d, pdf)| (self.world_from_map * d, pdf))
    }

    pub fn pdf(&self, d: Vec3) -> f32 {
        self.map.pdf(self.world_from_map.inverse() * d)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec4;

    use super::*;
    use crate::sampling::chi2::{Chi2Config, sphere_test};

    /// A 48×24 map: a sky brightening to the horizon, a black ground, a bright 2×2-texel sun
    /// and one lone bright texel in the top (polar) row, all scaled by `sun`.
    fn map(sun: f32, sampling: EnvironmentSampling) -> EnvironmentMap {
        let (w, h) = (48u32, 24u32);
        let texels = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let v = (y as f32 + 0.5) / h as f32;
                let mut c = if v < 0.5 { Vec3::new(0.2, 0.3, 0.6) * (1.0 + 2.0 * v) } else { Vec3::ZERO };
                if (30..32).contains(&x) && (7..9).contains(&y) {
                    c = Vec3::new(1.0, 0.9, 0.7) * 50.0 * sun;
                }
                if (x, y) == (5, 0) {
                    c = Vec3::splat(20.0);
                }
                c.extend(1.0)
            })
            .collect::<Vec<Vec4>>();
        EnvironmentMap::new(Texture::from_rgba_f32(w, h, texels).unwrap(), 1.5, sampling)
    }

    /// Each sampling's draws fit its own pdf (χ², 10⁶ draws, 20×40 cells, α = 10⁻³ per test),
    /// turned by a placement too; no draw is non-finite, and none lands where the pdf is 0. The
    /// pdf a draw returns is the one `pdf` gives its direction, but for draws a rounding away
    /// from a cell's edge (the direction's round trip through the turn and the trigonometry
    /// lands in the neighbour): at most 1 in 10³ of them, and within 5% (neighbouring cells'
    /// weights of a smooth map).
    #[test]
    fn draws_fit_their_pdf() {
        for sampling in [EnvironmentSampling::Uniform, EnvironmentSampling::Luminance, EnvironmentSampling::Compensated]
        {
            let placed = PlacedEnvironment {
                map: Arc::new(map(1.0, sampling)),
                world_from_map: Quat::from_rotation_x(0.7) * Quat::from_rotation_y(-1.2),
                texture: None,
                image_based: Default::default(),
            };
            let r = sphere_test(&Chi2Config::default(), |_, u| placed.sample(u).map(|(d, _)| d), |d| placed.pdf(d));
            assert!(r.passes(1e-3), "{sampling:?}: {r:?}");
            let mut elsewhere = 0;
            for i in 0..10_000u32 {
                let u = Vec2::new((i as f32 + 0.5) / 10_000.0, ((i * 7919) % 10_000) as f32 / 10_000.0);
                if let Some((d, pdf)) = placed.sample(u) {
                    assert!(d.is_finite() && pdf.is_finite() && pdf > 0.0, "{sampling:?}: {d} {pdf}");
                    let again = placed.pdf(d);
                    assert!((again - pdf).abs() <= 0.05 * pdf, "{sampling:?}: {again} against {pdf}");
                    // Beyond the two sin θ's roundings (sin of θ, and |d.xz|): 1e-4.
                    elsewhere += ((again - pdf).abs() > 1e-4 * pdf) as u32;
                }
            }
            assert!(elsewhere <= 10, "{sampling:?}: {elsewhere} draws of 10⁴ change cells");
        }
    }

    /// The negative control: draws from the map whose sun is 10% brighter are rejected
    /// against this map's pdf.
    #[test]
    fn a_sun_a_tenth_brighter_is_rejected() {
        let (drawn, claimed) = (map(1.1, EnvironmentSampling::Luminance), map(1.0, EnvironmentSampling::Luminance));
        let r = sphere_test(&Chi2Config::default(), |_, u| drawn.sample(u).map(|(d, _)| d), |d| claimed.pdf(d));
        assert!(!r.passes(1e-3), "{r:?}");
    }

    /// The pdf is > 0 wherever the filtered radiance is (beside the lone texel too), and the
    /// luminance draws' pdf is proportional to Le where Le varies slowly: in the sky's middle,
    /// pdf / lum(Le) agrees across directions within 5% (cells against the bilinear filter).
    #[test]
    fn the_pdf_covers_the_filtered_radiance() {
        let m = map(1.0, EnvironmentSampling::Luminance);
        for y in 0..240 {
            for x in 0..480 {
                let (d, sin_theta) = uv_to_direction(Vec2::new((x as f32 + 0.5) / 480.0, (y as f32 + 0.5) / 240.0));
                if sin_theta > 1e-3 && luminance(m.radiance(d)) > 0.0 {
                    assert!(m.pdf(d) > 0.0, "pdf 0 at {d} where Le = {}", m.radiance(d));
                }
            }
        }
        let ratio = |u: f32, v: f32| {
            let (d, _) = uv_to_direction(Vec2::new(u, v));
            m.pdf(d) / luminance(m.radiance(d))
        };
        let (a, b) = (ratio(0.1, 0.3), ratio(0.9, 0.35));
        assert!((a / b - 1.0).abs() < 0.05, "{a} against {b}");
    }

    /// The mean radiance is the map's integral over 4π: a map of 1 everywhere has mean 1 (to
    /// the sum's rounding), scaled by the intensity.
    #[test]
    fn a_constant_map_has_its_value_as_mean() {
        let texels = vec![Vec4::ONE; 64 * 32];
        let m =
            EnvironmentMap::new(Texture::from_rgba_f32(64, 32, texels).unwrap(), 2.0, EnvironmentSampling::Luminance);
        // Σ sin θ over the rows, times the cells' solid angle: the midpoint rule's 1e-3.
        assert!((m.mean_radiance() - Vec3::splat(2.0)).abs().max_element() < 2e-3, "{}", m.mean_radiance());
    }

    /// The mapping's inverse: uv → direction → uv is the identity away from the poles.
    #[test]
    fn uv_and_direction_invert_each_other() {
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.75, 0.4), (0.99, 0.9)] {
            let (d, _) = uv_to_direction(Vec2::new(u, v));
            let back = direction_to_uv(d);
            assert!((back - Vec2::new(u, v)).abs().max_element() < 1e-5, "{u} {v}: {back}");
        }
        assert!((direction_to_uv(Vec3::NEG_Z) - Vec2::new(0.5, 0.5)).length() < 1e-6);
        assert!((direction_to_uv(Vec3::X) - Vec2::new(0.75, 0.5)).length() < 1e-6);
    }
}
