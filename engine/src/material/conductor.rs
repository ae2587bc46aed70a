//! Metals: a smooth mirror or rough GGX reflection with exact complex-IOR Fresnel.
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `eta`, `k` | RGB | complex index of refraction η + ik per channel |
//! | `alpha` or `roughness` | number, or `alpha_x`/`alpha_y` | GGX α (α = roughness²); 0 is a mirror |
//!
//! RON: `Conductor(eta: (0.143, 0.374, 1.442), k: (3.983, 2.385, 1.603), alpha: 0.2)`.

use glam::{Vec2, Vec3};

use super::BsdfSample;
use super::fresnel::fresnel_conductor;
use super::microfacet::{Ggx, reflect};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conductor {
    pub eta: Vec3,
    pub k: Vec3,
    pub ggx: Ggx,
}

impl Conductor {
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if self.ggx.is_smooth() || wo.z <= 0.0 || wi.z <= 0.0 {
            return Vec3::ZERO;
        }
        let Some(h) = (wo + wi).try_normalize() else { return Vec3::ZERO };
        let f = fresnel_conductor(wo.dot(h), self.eta, self.k);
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
            return Some(BsdfSample {
                wi,
                weight: fresnel_conductor(wo.z, self.eta, self.k),
                pdf: 1.0,
                delta: true,
                eta: 1.0,
            });
        }
        let h = self.ggx.sample_visible(wo, u)?;
        let wi = reflect(wo, h);
        if wi.z <= 0.0 {
            return None;
        }
        let pdf = self.ggx.visible_pdf(wo, h) / (4.0 * wo.dot(h));
        // f·cos/pdf with visible-normal sampling collapses to F·G1(wi).
        let weight = fresnel_conductor(wo.dot(h), self.eta, self.k) * self.ggx.g1(wi, h);
        (pdf > 0.0).then_some(BsdfSample { wi, weight, pdf, delta: false, eta: 1.0 })
    }
}
