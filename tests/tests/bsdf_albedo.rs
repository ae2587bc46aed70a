//! BSDF energy against an independent reference. The weight test in `engine/src/material/tests.rs`
//! is circular (a sample's weight is computed as eval·cos/pdf); here each model's directional
//! albedo E(wo) = ∫ f(wo, wi) |cos θi| dωi is computed by quadrature of the *published* formulas,
//! written below in f64 without calling the renderer (Walter et al. 2007 for GGX reflection and
//! transmission with separable Smith G1·G1, as Mitsuba 3; the exact Fresnel equations; Schlick for
//! glTF; the normalised Blinn-Phong lobe), and compared with
//! - the renderer's own `eval_local` under the same quadrature (tests the formula it evaluates),
//! - the mean of the renderer's `sample_local` weights (tests sampling and weights together).
//!
//! Every model also satisfies eval ≥ 0 and pdf ≥ 0 on the whole quadrature grid, energy albedo
//! ≤ 1 + ε, and rough transmission's generalised reciprocity f(wo, wi)/η_o² = f(wi, wo)/η_i²
//! (Veach 1997, eq. 5.14; η_o, η_i the indices on wo's and wi's sides).

use std::f64::consts::PI;

use candela_engine::material::microfacet::Ggx;
use candela_engine::material::{BlinnPhong, Conductor, Dielectric, Pbr, Surface};
use candela_engine::sampling::{hash_key, unit_float};
use glam::{DVec3, Vec2, Vec3};

/// The published formulas, in f64, independent of the renderer's code.
mod reference {
    use super::*;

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
            let f =
                fresnel_dielectric(wo.dot(h).abs(), if wo.dot(h) * wo.z > 0.0 { eta_i / eta_o } else { eta_o / eta_i });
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
}

/// ∫ g(wi) |cos θi| dωi over the sphere (or the upper hemisphere), midpoint rule in (θ, φ).
/// Steps: 1/1600 of π in θ and 1/800 of 2π in φ, fine enough for the narrowest lobe tested
/// (α = 0.1: a lobe ~0.2 rad wide spans ~100 θ cells); the rule's error there is below 1e-4.
fn quadrature(sphere: bool, mut g: impl FnMut(DVec3) -> f64) -> f64 {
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

/// Mean and standard error of the renderer's sample weights (luminance-free: channel 0), and the
/// same for the energy albedo (transmitted weights times η² of the crossing).
fn sampled_albedo(s: &Surface, wo: Vec3, n: u64) -> (f64, f64) {
    let (mut sum, mut sum2) = (0.0, 0.0);
    for i in 0..n {
        let u = |d| unit_float(hash_key(42, i, 0, d));
        let w = match s.sample_local(wo, u(0), Vec2::new(u(1), u(2))) {
            Some(b) if !b.delta => b.weight.x as f64,
            _ => 0.0,
        };
        sum += w;
        sum2 += w * w;
    }
    let mean = sum / n as f64;
    (mean, ((sum2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt())
}

fn incident(theta_deg: f64, inside: bool) -> DVec3 {
    let t = theta_deg.to_radians();
    let w = DVec3::new(t.sin() * 0.6, t.sin() * 0.8, t.cos());
    if inside { DVec3::new(w.x, w.y, -w.z) } else { w }
}

/// One model at one incidence: the reference albedo against the renderer's eval and samples.
fn check(name: &str, s: &Surface, wo: DVec3, transmits: bool, reference: impl Fn(DVec3, DVec3) -> f64) {
    let wo32 = wo.as_vec3();
    let mut negative = 0;
    let reference_albedo = quadrature(transmits, |wi| reference(wo, wi));
    let renderer_albedo = quadrature(transmits, |wi| {
        let wi32 = wi.as_vec3();
        let f = s.eval_local(wo32, wi32).x as f64;
        if f < 0.0 || s.pdf_local(wo32, wi32) < 0.0 || !f.is_finite() {
            negative += 1;
        }
        f
    });
    assert_eq!(negative, 0, "{name}: eval or pdf negative or non-finite somewhere");
    // eval in f32 against the f64 formula on the same grid: f32 rounding only (1e-4 relative,
    // plus 1e-5 for albedos near 0).
    assert!(
        (renderer_albedo - reference_albedo).abs() <= 1e-4 * reference_albedo + 1e-5,
        "{name}: eval integrates to {renderer_albedo:.6}, the published formula to {reference_albedo:.6}"
    );
    let (mean, se) = sampled_albedo(s, wo32, 200_000);
    // Monte Carlo: 4 standard errors, plus 2e-3 for the quadrature of the narrowest lobes.
    assert!(
        (mean - reference_albedo).abs() <= 4.0 * se + 2e-3,
        "{name}: sampled albedo {mean:.5} ± {se:.5}, reference {reference_albedo:.5}"
    );
}

const ANGLES: [f64; 5] = [0.0, 30.0, 60.0, 80.0, 88.0];

#[test]
fn conductor_albedo_matches_the_published_formula() {
    // Gold's red channel (the weights' channel 0): n = 0.143, k = 3.983.
    let (n, k) = (0.143, 3.983);
    for (ax, ay) in [(0.1, 0.1), (0.3, 0.3), (0.6, 0.6), (0.1, 0.4)] {
        let mf = reference::Microfacet { ax, ay };
        let s = Surface::Conductor(Conductor {
            eta: Vec3::splat(n as f32),
            k: Vec3::splat(k as f32),
            ggx: Ggx { alpha_x: ax as f32, alpha_y: ay as f32 },
        });
        for theta in ANGLES {
            let reference = |wo: DVec3, wi: DVec3| {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    return 0.0;
                }
                let h = (wo + wi).normalize();
                reference::fresnel_conductor(wo.dot(h), n, k) * mf.d(h) * mf.g1(wo, h) * mf.g1(wi, h)
                    / (4.0 * wo.z * wi.z)
            };
            check(&format!("conductor α=({ax},{ay}) θ={theta}"), &s, incident(theta, false), false, reference);
        }
    }
}

#[test]
fn rough_dielectric_albedo_matches_the_published_formula_and_transmission_is_reciprocal() {
    let ior = 1.5;
    for alpha in [0.2, 0.5] {
        let mf = reference::Microfacet { ax: alpha, ay: alpha };
        let d = Dielectric { ior: ior as f32, ggx: Ggx { alpha_x: alpha as f32, alpha_y: alpha as f32 } };
        let s = Surface::Dielectric(d);
        for inside in [false, true] {
            for theta in [0.0, 30.0, 60.0, 80.0] {
                let wo = incident(theta, inside);
                let name = format!("rough glass α={alpha} θ={theta} inside={inside}");
                check(&name, &s, wo, true, |wo, wi| reference::rough_dielectric(&mf, ior, wo, wi));
                // Energy: R + T with the radiance factor undone stays ≤ 1 (+ quadrature error).
                let energy = quadrature(true, |wi| {
                    let f = reference::rough_dielectric(&mf, ior, wo, wi);
                    let (eta_o, eta_i) = if wo.z > 0.0 { (1.0, ior) } else { (ior, 1.0) };
                    if wo.z * wi.z < 0.0 { f * (eta_i * eta_i) / (eta_o * eta_o) } else { f }
                });
                assert!(energy <= 1.0 + 1e-3, "{name}: energy albedo {energy}");
            }
        }
        // Generalised reciprocity of the renderer's BTDF: f(a, b)/η_a² = f(b, a)/η_b², with η
        // the index on each direction's side. Bound: 1e-4 relative (f32 evaluation of the same
        // expression from either side), plus 1e-5 absolute for the lobe's far tail, where 1 − F
        // and D's tail are f32 values of order 1e-6 (against a lobe of order 0.01–10).
        for i in 0..2000u64 {
            let u = |dim| unit_float(hash_key(9, i, 0, dim)) as f64;
            let a = DVec3::new(u(0) - 0.5, u(1) - 0.5, 0.05 + u(2)).normalize();
            let b = DVec3::new(u(3) - 0.5, u(4) - 0.5, -(0.05 + u(5))).normalize();
            let (fab, fba) = (d.eval(a.as_vec3(), b.as_vec3()).x as f64, d.eval(b.as_vec3(), a.as_vec3()).x as f64);
            let (eta_a, eta_b) = (1.0, ior);
            let (lhs, rhs) = (fab / (eta_a * eta_a), fba / (eta_b * eta_b));
            assert!((lhs - rhs).abs() <= 1e-4 * lhs.max(rhs) + 1e-5, "α={alpha}: {lhs} vs {rhs} at {a} {b}");
        }
    }
}

#[test]
fn pbr_and_blinn_phong_albedo_match_the_published_formulas() {
    for (base, metallic, roughness) in [(0.7, 0.0, 0.5), (0.9, 1.0, 0.3), (0.5, 0.5, 0.8)] {
        let s = Surface::Pbr(Pbr {
            base_color: Vec3::splat(base as f32),
            metallic: metallic as f32,
            roughness: roughness as f32,
        });
        let a: f64 = roughness * roughness;
        let mf = reference::Microfacet { ax: a, ay: a };
        let f0 = 0.04 * (1.0 - metallic) + base * metallic;
        for theta in ANGLES {
            let reference = |wo: DVec3, wi: DVec3| {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    return 0.0;
                }
                let h = (wo + wi).normalize();
                // glTF 2.0 appendix B: Schlick's Fresnel, GGX with separable Smith, Lambert.
                let f = f0 + (1.0 - f0) * (1.0 - wo.dot(h)).powi(5);
                base * (1.0 - metallic) / PI + f * mf.d(h) * mf.g1(wo, h) * mf.g1(wi, h) / (4.0 * wo.z * wi.z)
            };
            check(
                &format!("pbr {base}/{metallic}/{roughness} θ={theta}"),
                &s,
                incident(theta, false),
                false,
                reference,
            );
        }
    }
    for (kd, ks, p) in [(0.5, 0.4, 32.0), (0.2, 0.7, 200.0)] {
        let s = Surface::BlinnPhong(BlinnPhong {
            diffuse: Vec3::splat(kd as f32),
            specular: Vec3::splat(ks as f32),
            shininess: p as f32,
        });
        for theta in ANGLES {
            let reference = |wo: DVec3, wi: DVec3| {
                if wo.z <= 0.0 || wi.z <= 0.0 {
                    return 0.0;
                }
                // Energy-normalised Blinn-Phong (Akenine-Möller et al., RTR 4th ed., eq. 7.48).
                let h = (wo + wi).normalize();
                kd / PI + ks * (p + 8.0) / (8.0 * PI) * h.z.max(0.0).powf(p)
            };
            check(&format!("blinn-phong {kd}/{ks}/{p} θ={theta}"), &s, incident(theta, false), false, reference);
        }
    }
}
