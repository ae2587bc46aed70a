//! Lambertian reflection.
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `albedo` | RGB in [0, 1] | fraction of irradiance reflected |
//!
//! RON: `Diffuse(albedo: (0.885809, 0.698859, 0.666422))` or `Diffuse(albedo: 0.8)`.

use glam::{Vec2, Vec3};

use super::BsdfSample;
use crate::sampling::warp::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diffuse {
    pub albedo: Vec3,
}

impl Diffuse {
    /// f = albedo / π: integrating f·cosθ over the hemisphere gives the albedo.
    pub fn eval(&self) -> Vec3 {
        self.albedo * std::f32::consts::FRAC_1_PI
    }

    /// Local frame, z = n; zero below the surface (one-sidedness is the caller's frame choice).
    pub fn eval_local(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if wo.z <= 0.0 || wi.z <= 0.0 { Vec3::ZERO } else { self.eval() }
    }

    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if wo.z <= 0.0 { 0.0 } else { cosine_hemisphere_pdf(wi) }
    }

    /// Cosine-weighted: the weight f·cos/pdf is exactly the albedo.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> Option<BsdfSample> {
        if wo.z <= 0.0 {
            return None;
        }
        let wi = square_to_cosine_hemisphere(u);
        (wi.z > 0.0).then(|| BsdfSample {
            wi,
            weight: self.albedo,
            pdf: cosine_hemisphere_pdf(wi),
            delta: false,
            eta: 1.0,
        })
    }
}
