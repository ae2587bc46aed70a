//! Lambertian reflection.
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `albedo` | RGB in [0, 1] | fraction of irradiance reflected |
//!
//! RON: `Diffuse(albedo: (0.885809, 0.698859, 0.666422))` or `Diffuse(albedo: 0.8)`.

use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diffuse {
    pub albedo: Vec3,
}

impl Diffuse {
    /// f = albedo / π: integrating f·cosθ over the hemisphere gives the albedo.
    pub fn eval(&self) -> Vec3 {
        self.albedo * std::f32::consts::FRAC_1_PI
    }
}
