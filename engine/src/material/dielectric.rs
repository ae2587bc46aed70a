//! Glass-like interfaces: smooth (exact Fresnel, Snell refraction, total internal reflection; R
//! or T chosen with probability F) and rough GGX (Walter et al. 2007, in pbrt-v4's form).
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | `ior` | number > 0 | η_inside / η_outside (outside is the side the normal points to) |
//! | `alpha` or `roughness` | number | GGX α (α = roughness²); 0 is smooth |
//! | `tint` | colour (default 1) | multiplies the transmission (Mitsuba's `specular_transmittance`) |
//!
//! RON: `Dielectric(ior: 1.5)`. Transmitted radiance is scaled by 1/η² of each crossing
//! (radiance, not importance, is transported). The tint colours light at each crossing, not by
//! the distance it travels inside (that is a medium's absorption, which Candela does not have);
//! the reflection stays untinted, as on real coloured glass. R or T is still chosen with
//! probability F, so the tint lands in the sample's weight.

use glam::{Vec2, Vec3};

use super::BsdfSample;
use super::fresnel::fresnel_dielectric;
use super::microfacet::{Ggx, reflect};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    pub ior: f32,
    pub ggx: Ggx,
    /// Multiplies the transmission: 1 is clear glass.
    pub tint: Vec3,
}

/// Refracts `w` through the micro-normal `n` (same side as `w`); `eta` = η_t/η_i of the crossing.
fn refract(w: Vec3, n: Vec3, eta: f32) -> Option<Vec3> {
    let cos_i = w.dot(n);
    let sin2_t = (1.0 - cos_i * cos_i).max(0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(-w / eta + (cos_i / eta - cos_t) * n)
}

impl Dielectric {
    /// Whether the interface scatters only into the mirror and refraction directions: a smooth
    /// surface, or an index-matched one (η = 1), which a rough microfacet model cannot express —
    /// refraction with η = 1 does not bend, so every micro-normal sends light straight on, the
    /// generalised half vector of that direction is zero and the BTDF is a delta (as pbrt-v4).
    /// Any η ≠ 1 keeps the rough lobe, however narrow (1 ± 1e-4 is measured in `scenes/hard/`).
    pub fn is_specular(&self) -> bool {
        self.ggx.is_smooth() || self.ior == 1.0
    }

    /// The crossing's relative index for a pair of directions, and the generalised half vector.
    fn half_vector(&self, wo: Vec3, wi: Vec3) -> Option<(Vec3, f32, bool)> {
        let reflect = wo.z * wi.z > 0.0;
        let etap = if reflect {
            1.0
        } else if wo.z > 0.0 {
            self.ior
        } else {
            1.0 / self.ior
        };
        let wm = wi * etap + wo;
        if wi.z == 0.0 || wo.z == 0.0 || wm.length_squared() == 0.0 {
            return None;
        }
        let wm = wm.normalize();
        let wm = if wm.z < 0.0 { -wm } else { wm };
        // Micro-normals seen from behind by either direction contribute nothing.
        if wm.dot(wi) * wi.z < 0.0 || wm.dot(wo) * wo.z < 0.0 {
            return None;
        }
        Some((wm, etap, reflect))
    }

    /// Visible-normal density for w on either side (|w| reflected into the upper hemisphere).
    fn visible_pdf(&self, w: Vec3, h: Vec3) -> f32 {
        let up = if w.z < 0.0 { -w } else { w };
        self.ggx.visible_pdf(up, h)
    }

    /// Separable Smith shadowing; `half_vector` has already rejected back-facing micro-normals.
    fn g(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.ggx.smith_g1(wo) * self.ggx.smith_g1(wi)
    }

    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        if self.is_specular() {
            return Vec3::ZERO;
        }
        let Some((wm, etap, is_reflection)) = self.half_vector(wo, wi) else { return Vec3::ZERO };
        let (f, _, _) = fresnel_dielectric(wo.dot(wm), self.ior);
        let d = self.ggx.d(wm);
        let g = self.g(wo, wi);
        if is_reflection {
            Vec3::splat(d * g * f / (4.0 * wi.z * wo.z).abs())
        } else {
            let denom = (wi.dot(wm) + wo.dot(wm) / etap).powi(2) * wi.z * wo.z;
            let ft = d * (1.0 - f) * g * (wi.dot(wm) * wo.dot(wm) / denom).abs();
            self.tint * (ft / (etap * etap))
        }
    }

    pub fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.is_specular() {
            return 0.0;
        }
        let Some((wm, etap, is_reflection)) = self.half_vector(wo, wi) else { return 0.0 };
        let (f, _, _) = fresnel_dielectric(wo.dot(wm), self.ior);
        let dm = self.visible_pdf(wo, wm);
        if is_reflection {
            dm / (4.0 * wo.dot(wm).abs()) * f
        } else {
            let denom = (wi.dot(wm) + wo.dot(wm) / etap).powi(2);
            dm * wi.dot(wm).abs() / denom * (1.0 - f)
        }
    }

    pub fn sample(&self, wo: Vec3, u1: f32, u: Vec2) -> Option<BsdfSample> {
        if wo.z == 0.0 {
            return None;
        }
        if self.is_specular() {
            let (f, cos_t, eta_crossing) = fresnel_dielectric(wo.z, self.ior);
            return Some(if u1 < f {
                BsdfSample { wi: Vec3::new(-wo.x, -wo.y, wo.z), weight: Vec3::ONE, pdf: f, delta: true, eta: 1.0 }
            } else {
                let s = 1.0 / eta_crossing;
                let wi = Vec3::new(-wo.x * s, -wo.y * s, cos_t);
                BsdfSample { wi, weight: self.tint * (s * s), pdf: 1.0 - f, delta: true, eta: eta_crossing }
            });
        }
        let up = if wo.z < 0.0 { -wo } else { wo };
        let wm = self.ggx.sample_visible(up, u)?;
        let (f, _, _) = fresnel_dielectric(wo.dot(wm), self.ior);
        let wi = if u1 < f {
            let wi = reflect(wo, wm);
            if wi.z * wo.z <= 0.0 {
                return None;
            }
            wi
        } else {
            let eta = if wo.dot(wm) > 0.0 { self.ior } else { 1.0 / self.ior };
            let n = if wo.dot(wm) > 0.0 { wm } else { -wm };
            let wi = refract(wo, n, eta)?;
            if wi.z * wo.z >= 0.0 {
                return None;
            }
            wi
        };
        let pdf = self.pdf(wo, wi);
        if pdf <= 0.0 || !pdf.is_finite() {
            return None;
        }
        let weight = self.eval(wo, wi) * wi.z.abs() / pdf;
        let eta = if wi.z * wo.z < 0.0 { if wo.z > 0.0 { self.ior } else { 1.0 / self.ior } } else { 1.0 };
        weight.is_finite().then_some(BsdfSample { wi, weight, pdf, delta: false, eta })
    }
}
