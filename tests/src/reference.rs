//! Published scattering formulas in f64, written from the papers and independent of the
//! renderer's code, so tests can check the renderer against them instead of against itself.

use std::f64::consts::PI;

use glam::DVec3;

/// GGX with separable Smith masking, anisotropic roughness α_x, α_y.
#[derive(Clone, Copy, Debug)]
pub struct Microfacet {
    pub ax: f64,
    pub ay: f64,
}

impl Microfacet {
    /// Trowbridge–Reitz / GGX normal distribution, anisotropic (Walter et al. 2007, eq. 33
    /// generalised by Heitz 2014, eq. 85).
    pub fn d(&self, m: DVec3) -> f64 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let cos2 = m.z * m.z;
        let tan2_term = (m.x * m.x) / (self.ax * self.ax) + (m.y * m.y) / (self.ay * self.ay);
        let denom = cos2 + tan2_term;
        1.0 / (PI * self.ax * self.ay * denom * denom)
    }

    /// Smith masking for GGX: G1 = 2 / (1 + √(1 + α² tan²θ)), α projected on w's azimuth
    /// (Heitz 2014, eq. 86), with the side test χ⁺(w·m / w·n).
    pub fn g1(&self, w: DVec3, m: DVec3) -> f64 {
        if w.dot(m) * w.z <= 0.0 {
            return 0.0;
        }
        let sin2 = w.x * w.x + w.y * w.y;
        if sin2 == 0.0 {
            return 1.0;
        }
        let alpha2 = (self.ax * self.ax * w.x * w.x + self.ay * self.ay * w.y * w.y) / sin2;
        let tan2 = sin2 / (w.z * w.z);
        2.0 / (1.0 + (1.0 + alpha2 * tan2).sqrt())
    }
}

/// Unpolarised Fresnel reflectance of a dielectric interface; `eta` = η_t / η_i.
pub fn fresnel_dielectric(cos_i: f64, eta: f64) -> f64 {
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// Unpolarised Fresnel reflectance of a conductor n + ik (Born & Wolf), through complex
/// arithmetic: r_s = (cos i − ñ cos t)/(cos i + ñ cos t), r_p = (ñ cos i − cos t)/(ñ cos i +
/// cos t), ñ cos t = √(ñ² − sin² i).
pub fn fresnel_conductor(cos_i: f64, n: f64, k: f64) -> f64 {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: C, b: C| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let sqrt = |a: C| {
        let r = (a.0 * a.0 + a.1 * a.1).sqrt();
        (((r + a.0) / 2.0).sqrt(), ((r - a.0) / 2.0).sqrt().copysign(a.1))
    };
    let norm2 = |a: C| a.0 * a.0 + a.1 * a.1;
    let eta: C = (n, k);
    let eta2 = mul(eta, eta);
    let sin2 = 1.0 - cos_i * cos_i;
    let eta_cos_t = sqrt((eta2.0 - sin2, eta2.1)); // ñ cos t
    let c: C = (cos_i, 0.0);
    let rs = div((c.0 - eta_cos_t.0, -eta_cos_t.1), (c.0 + eta_cos_t.0, eta_cos_t.1));
    // r_p = (ñ² cos i − ñ cos t) / (ñ² cos i + ñ cos t), multiplying through by ñ.
    let e2c = (eta2.0 * cos_i, eta2.1 * cos_i);
    let rp = div((e2c.0 - eta_cos_t.0, e2c.1 - eta_cos_t.1), (e2c.0 + eta_cos_t.0, e2c.1 + eta_cos_t.1));
    0.5 * (norm2(rs) + norm2(rp))
}

/// Walter et al. 2007: the rough dielectric BSDF for radiance, `ior` = η_inside/η_outside,
/// normal +z on the outside. Reflection eq. 20; transmission eq. 21, then divided by η_t²/η_i²
/// (radiance, not importance: Veach 1997, §5.2).
pub fn rough_dielectric(mf: &Microfacet, ior: f64, wo: DVec3, wi: DVec3) -> f64 {
    let (eta_o, eta_i) = if wo.z > 0.0 { (1.0, ior) } else { (ior, 1.0) }; // wo's side, far side
    if wo.z * wi.z > 0.0 {
        let h = (wo + wi).normalize();
        let h = if h.z < 0.0 { -h } else { h };
        let f = fresnel_dielectric(wo.dot(h).abs(), if wo.dot(h) * wo.z > 0.0 { eta_i / eta_o } else { eta_o / eta_i });
        f * mf.d(h) * mf.g1(wo, h) * mf.g1(wi, h) / (4.0 * wo.z.abs() * wi.z.abs())
    } else {
        // Generalised half vector h = −(η_o wo + η_i wi), on the outside.
        let h = -(wo * eta_o + wi * eta_i);
        if h.length_squared() == 0.0 {
            return 0.0;
        }
        let h = h.normalize();
        let h = if h.z < 0.0 { -h } else { h };
        let (oh, ih) = (wo.dot(h), wi.dot(h));
        if oh * wo.z <= 0.0 || ih * wi.z <= 0.0 {
            return 0.0;
        }
        let f = fresnel_dielectric(oh.abs(), eta_i / eta_o);
        let denom = eta_o * oh + eta_i * ih;
        let importance =
            (ih * oh / (wi.z * wo.z)).abs() * eta_i * eta_i * (1.0 - f) * mf.d(h) * mf.g1(wo, h) * mf.g1(wi, h)
                / (denom * denom);
        importance * (eta_o * eta_o) / (eta_i * eta_i)
    }
}

/// ∫ g(wi) |cos θi| dωi over the sphere (or the upper hemisphere), midpoint rule in (θ, φ).
/// Steps: 1/1600 of π in θ and 1/800 of 2π in φ, fine enough for the narrowest lobe tested
/// (α = 0.1: a lobe ~0.2 rad wide spans ~100 θ cells); the rule's error there is below 1e-4.
pub fn quadrature(sphere: bool, mut g: impl FnMut(DVec3) -> f64) -> f64 {
    let (nt, np) = (if sphere { 3200 } else { 1600 }, 800);
    let t_max = if sphere { PI } else { PI / 2.0 };
    let (dt, dp) = (t_max / nt as f64, 2.0 * PI / np as f64);
    let mut sum = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) * dt;
        let (s, c) = t.sin_cos();
        let mut ring = 0.0;
        for j in 0..np {
            let p = (j as f64 + 0.5) * dp;
            ring += g(DVec3::new(s * p.cos(), s * p.sin(), c));
        }
        sum += ring * s * c.abs();
    }
    sum * dt * dp
}
