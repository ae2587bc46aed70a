//! glTF 2.0 metallic-roughness: a Lambertian base under a GGX specular lobe with Schlick Fresnel
//! (F0 = 0.04 for dielectrics, base colour for metals, mixed by `metallic`).
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `base_color` | RGB | albedo (dielectric) or F0 (metal) |
//! | `metallic` | [0, 1] | |
//! | `roughness` | [0, 1] | perceptual; GGX α = roughness² |
//!
//! RON: `Pbr(base_color: (0.9, 0.6, 0.2), metallic: 1, roughness: 0.4)`.

use std::f32::consts::FRAC_1_PI;

use glam::{Vec2, Vec3};

use super::BsdfSample;
use super::fresnel::fresnel_schlick;
use super::microfacet::{Ggx, reflect};
use crate::image::luminance;
use crate::sampling::warp::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pbr {
    pub base_color: Vec3,
    pub metallic: f32,
    /// Perceptual roughness (α = roughness², floored so the lobe stays resolvable).
    pub roughness: f32,
}

/// The α floor: glTF allows roughness 0, which would be a delta lobe this model does not sample.
const MIN_ALPHA: f32 = 1e-3;

impl Pbr {
    fn ggx(&self) -> Ggx {
        let a = (self.roughness * self.roughness).max(MIN_ALPHA);
        Ggx { alpha_x: a, alpha_y: a }
    }

    /// Schlick's F0: 0.04 for the dielectric base, the base colour for metal, mixed.
    pub fn f0(&self) -> Vec3 {
        Vec3::splat(0.04).lerp(self.base_color, self.metallic)
    }

    pub fn diffuse_albedo(&self) -> Vec3 {
        self.base_color * (1.0 - self.metallic)
    }

    /// Probability of sampling the specular lobe, by the lobes' rough energy at this wo.
    fn specular_probability(&self, wo: Vec3) -> f32 {
        let s = luminance(fresnel_schlick(wo.z, self.f0()));
        let d = luminance(self.diffuse_albedo());
        if s + d <= 0.0 { 1.0 } else { (s / (s + d)).clamp(0.05, 1.0) }
    }

    pub fn specular_eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        let Some(h) = (wo + wi).try_normalize() else { return Vec3::ZERO };
        let g = self.ggx();
        fresnel_schlick(wo.dot(h), self.f0()) * (g.d(h) * g.g1(wo, h) * g.g1(wi, h) / (4.0 * wo.z * wi.z))
    }

    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        self.diffuse_albedo() * FRAC_1_PI + self.specular_eval(wo, wi)
    }

    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let ps = self.specular_probability(wo);
        let spec = match (wo + wi).try_normalize() {
            Some(h) => self.ggx().visible_pdf(wo, h) / (4.0 * wo.dot(h)),
            None => 0.0,
        };
        ps * spec + (1.0 - ps) * cosine_hemisphere_pdf(wi)
    }

    pub fn sample(&self, wo: Vec3, u1: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = if u1 < self.specular_probability(wo) {
            reflect(wo, self.ggx().sample_visible(wo, u)?)
        } else {
            square_to_cosine_hemisphere(u)
        };
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.pdf(wo, wi);
        (pdf > 0.0).then(|| BsdfSample { wi, weight: self.eval(wo, wi) * wi.z / pdf, pdf, delta: false, eta: 1.0 })
    }
}
