//! Fresnel reflectance for unpolarised light.

use glam::Vec3;

/// Dielectric interface. `cos_i` is the cosine on the incident side (negative: from inside);
/// `eta` = η_inside / η_outside. Returns (F, cos θ_t, η of this crossing) with cos θ_t signed
/// opposite to cos_i; F = 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> (f32, f32, f32) {
    let (cos_i_abs, eta_it) = if cos_i >= 0.0 { (cos_i, eta) } else { (-cos_i, 1.0 / eta) };
    let sin2_t = (1.0 - cos_i_abs * cos_i_abs).max(0.0) / (eta_it * eta_it);
    if sin2_t >= 1.0 {
        return (1.0, 0.0, eta_it);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i_abs - eta_it * cos_t) / (cos_i_abs + eta_it * cos_t);
    let rp = (eta_it * cos_i_abs - cos_t) / (eta_it * cos_i_abs + cos_t);
    let f = 0.5 * (rs * rs + rp * rp);
    (f, if cos_i >= 0.0 { -cos_t } else { cos_t }, eta_it)
}

/// Conductor with complex index η + ik, per channel (exact, e.g. pbrt-v4's `FrComplex`).
pub fn fresnel_conductor(cos_i: f32, eta: Vec3, k: Vec3) -> Vec3 {
    let c = cos_i.clamp(0.0, 1.0) as f64;
    let one = |eta: f32, k: f32| -> f32 {
        // With complex η̃ = η + ik: sin²θt = sin²θi/η̃², cos θt = √(1 − sin²θt).
        let (eta, k) = (eta as f64, k as f64);
        let sin2 = 1.0 - c * c;
        let (e2r, e2i) = (eta * eta - k * k, 2.0 * eta * k);
        let d = e2r * e2r + e2i * e2i;
        // 1 − sin²/η̃²
        let (zr, zi) = (1.0 - sin2 * e2r / d, sin2 * e2i / d);
        let modulus = (zr * zr + zi * zi).sqrt();
        let (tr, ti) = (((modulus + zr) * 0.5).sqrt(), (((modulus - zr) * 0.5).sqrt()).copysign(zi));
        // r_s = (cos i − η̃ cos t)/(cos i + η̃ cos t), r_p = (η̃ cos i − cos t)/(η̃ cos i + cos t)
        let (ect_r, ect_i) = (eta * tr - k * ti, eta * ti + k * tr);
        let rs = ((c - ect_r).powi(2) + ect_i.powi(2)) / ((c + ect_r).powi(2) + ect_i.powi(2));
        let (eci_r, eci_i) = (eta * c, k * c);
        let rp = ((eci_r - tr).powi(2) + (eci_i - ti).powi(2)) / ((eci_r + tr).powi(2) + (eci_i + ti).powi(2));
        (0.5 * (rs + rp)) as f32
    };
    Vec3::new(one(eta.x, k.x), one(eta.y, k.y), one(eta.z, k.z))
}

/// Schlick's approximation F0 + (1 − F0)(1 − cos)⁵ (glTF's choice).
pub fn fresnel_schlick(cos_i: f32, f0: Vec3) -> Vec3 {
    let m = (1.0 - cos_i.clamp(0.0, 1.0)).powi(5);
    f0 + (Vec3::ONE - f0) * m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dielectric_matches_known_values_and_total_internal_reflection() {
        // Normal incidence: ((η − 1)/(η + 1))² = 0.04 for η = 1.5, from either side.
        assert!((fresnel_dielectric(1.0, 1.5).0 - 0.04).abs() < 1e-6);
        assert!((fresnel_dielectric(-1.0, 1.5).0 - 0.04).abs() < 1e-6);
        // Grazing: F → 1.
        assert!(fresnel_dielectric(1e-4, 1.5).0 > 0.99);
        // Inside glass beyond the critical angle (41.8°): total internal reflection.
        assert_eq!(fresnel_dielectric(-(50f32.to_radians().cos()), 1.5).0, 1.0);
        // Snell: sin t = sin i / η.
        let (_, cos_t, _) = fresnel_dielectric(0.6, 1.5);
        assert!(((1.0 - cos_t * cos_t).sqrt() - 0.8 / 1.5).abs() < 1e-6);
    }

    #[test]
    fn conductor_reduces_to_dielectric_for_zero_k_and_matches_gold_at_normal_incidence() {
        for c in [1.0, 0.7, 0.2] {
            let d = fresnel_dielectric(c, 1.5).0;
            let k = fresnel_conductor(c, Vec3::splat(1.5), Vec3::ZERO).x;
            assert!((d - k).abs() < 1e-5, "cos {c}: {d} vs {k}");
        }
        // Normal incidence: ((η−1)² + k²)/((η+1)² + k²).
        let (eta, k) = (Vec3::new(0.143, 0.374, 1.442), Vec3::new(3.983, 2.385, 1.603));
        let f = fresnel_conductor(1.0, eta, k);
        let expected = ((eta - 1.0) * (eta - 1.0) + k * k) / ((eta + 1.0) * (eta + 1.0) + k * k);
        assert!((f - expected).abs().max_element() < 1e-5, "{f} vs {expected}");
        assert!(fresnel_conductor(0.0, eta, k).min_element() > 0.999);
    }
}
