//! Metals: a smooth mirror or rough GGX reflection with exact complex-IOR Fresnel.
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `eta`, `k` | RGB | complex index of refraction η + ik per channel |
//! | `alpha` or `roughness` | number, or `alpha_x`/`alpha_y` | GGX α (α = roughness²); 0 is a mirror |
//! | `tint` | colour (default 1) | multiplies the reflection (Mitsuba's `specular_reflectance`) |
//!
//! RON: `Conductor(eta: (0.143, 0.374, 1.442), k: (3.983, 2.385, 1.603), alpha: 0.2)`.
//!
//! The tint is not physics (a metal's colour is its η and k); it is the artist's knob Mitsuba and
//! pbrt-v3 give, and where a texture or vertex colour paints a metal (the base-colour slot).

use glam::{Vec2, Vec3};

use super::BsdfSample;
use super::fresnel::fresnel_conductor;
use super::microfacet::{Ggx, reflect};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    pub eta: Vec3,
    pub k: Vec3,
    pub ggx: Ggx,
    /// Multiplies the Fresnel reflectance: 1 is the bare metal.
    pub tint: Vec3,
}

impl Conductor {
    /// The tinted Fresnel reflectance at a micro-normal making `cos_i` with wo.
    fn reflectance(&self, cos_i: f32) -> Vec3 {
        fresnel_conductor(cos_i, self.eta, self.k) * self.tint
    }

    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if self.ggx.is_smooth() || wo.z <= 0.0 || wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        let Some(h) = (wo + wi).try_normalize() else { return Vec3::ZERO };
        let f = self.reflectance(wo.dot(h));
        f * (self.ggx.d(h) * self.ggx.g1(wo, h) * self.ggx.g1(wi, h) / (4.0 * wo.z * wi.z))
    }

    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.ggx.is_smooth() || wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let Some(h) = (wo + wi).try_normalize() else { return 0.0 };
        self.ggx.visible_pdf(wo, h) / (4.0 * wo.dot(h))
    }

    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        if self.ggx.is_smooth() {
            let wi = Vec3::new(-wo.x, -wo.y, wo.z);
            return Some(BsdfSample { wi, weight: self.reflectance(wo.z), pdf: 1.0, delta: true, eta: 1.0 });
        }
        let h = self.ggx.sample_visible(wo, u)?;
        let wi = reflect(wo, h);
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.ggx.visible_pdf(wo, h) / (4.0 * wo.dot(h));
        // f·cos/pdf with visible-normal sampling collapses to F·G1(wi).
        let weight = self.reflectance(wo.dot(h)) * self.ggx.g1(wi, h);
        (pdf > 0.0).then_some(BsdfSample { wi, weight, pdf, delta: false, eta: 1.0 })
    }
}
