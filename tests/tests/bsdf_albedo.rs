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
use candela_tests::reference;
use glam::{DVec3, Vec2, Vec3};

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
    let reference_albedo = reference::quadrature(transmits, |wi| reference(wo, wi));
    let renderer_albedo = reference::quadrature(transmits, |wi| {
        let wi32 = wi.as_vec3();
        let f = s.eval_local(wo32, wi32).x as f64;
        if f < 0.0 || s.pdf_local(wo32, wi32) < 0.0 || !f.is_finite() {
            negative += 1;
        }
        f
    });
    assert_eq!(negative, 0, "{name}: eval or pdf negative or non-finite somewhere");
    let (mean, se) = sampled_albedo(s, wo32, 200_000);
    eprintln!(
        "{name} θ={:.0}: eval off by {:.1e} (relative), samples off by {:.2} σ ({:.1e})",
        wo.z.acos().to_degrees(),
        (renderer_albedo - reference_albedo).abs() / reference_albedo.max(1e-12),
        (mean - reference_albedo).abs() / se.max(1e-300),
        (mean - reference_albedo).abs()
    );
    // eval in f32 against the f64 formula on the same grid: f32 rounding only, which mostly
    // averages out over the grid's 10⁶ cells. Bound 3e-6 relative (measured ≤ 7.5e-7, Blinn-Phong
    // n = 200 at normal incidence; most models ≤ 1e-7), plus 1e-9 for albedos near 0.
    assert!(
        (renderer_albedo - reference_albedo).abs() <= 3e-6 * reference_albedo + 1e-9,
        "{name}: eval integrates to {renderer_albedo:.6}, the published formula to {reference_albedo:.6}"
    );
    // Monte Carlo: 4 standard errors, plus 2e-3 for the quadrature of the narrowest lobes
    // (measured: within 1.4σ everywhere but at 80–88°, where the glossy lobes meet the horizon:
    // 2.2σ to 7.1σ, at most 2.7e-3 absolute, the glTF metal at r = 0.3 and 88°).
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
            tint: Vec3::ONE,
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
        let d =
            Dielectric { ior: ior as f32, ggx: Ggx { alpha_x: alpha as f32, alpha_y: alpha as f32 }, tint: Vec3::ONE };
        let s = Surface::Dielectric(d);
        for inside in [false, true] {
            for theta in [0.0, 30.0, 60.0, 80.0] {
                let wo = incident(theta, inside);
                let name = format!("rough glass α={alpha} θ={theta} inside={inside}");
                check(&name, &s, wo, true, |wo, wi| reference::rough_dielectric(&mf, ior, wo, wi));
                // Energy: R + T with the radiance factor undone stays ≤ 1, plus the quadrature's
                // error (below 1e-4, `reference::quadrature`). Measured at most 0.9950.
                let energy = reference::quadrature(true, |wi| {
                    let f = reference::rough_dielectric(&mf, ior, wo, wi);
                    let (eta_o, eta_i) = if wo.z > 0.0 { (1.0, ior) } else { (ior, 1.0) };
                    if wo.z * wi.z < 0.0 { f * (eta_i * eta_i) / (eta_o * eta_o) } else { f }
                });
                eprintln!("{name}: energy albedo {energy:.6}");
                assert!(energy <= 1.0 + 1e-4, "{name}: energy albedo {energy}");
            }
        }
        // Generalised reciprocity of the renderer's BTDF: f(a, b)/η_a² = f(b, a)/η_b², with η
        // the index on each direction's side. Bound: 1e-4 relative (f32 evaluation of the same
        // expression from either side), plus 1e-5 absolute for the lobe's far tail, where 1 − F
        // and D's tail are f32 values of order 1e-6 (against a lobe of order 0.01–10): measured
        // at most 6.3e-6 absolute, in that tail.
        let (mut worst_relative, mut worst_absolute) = (0.0f64, 0.0f64);
        for i in 0..2000u64 {
            let u = |dim| unit_float(hash_key(9, i, 0, dim)) as f64;
            let a = DVec3::new(u(0) - 0.5, u(1) - 0.5, 0.05 + u(2)).normalize();
            let b = DVec3::new(u(3) - 0.5, u(4) - 0.5, -(0.05 + u(5))).normalize();
            let (fab, fba) = (d.eval(a.as_vec3(), b.as_vec3()).x as f64, d.eval(b.as_vec3(), a.as_vec3()).x as f64);
            let (eta_a, eta_b) = (1.0, ior);
            let (lhs, rhs) = (fab / (eta_a * eta_a), fba / (eta_b * eta_b));
            assert!((lhs - rhs).abs() <= 1e-4 * lhs.max(rhs) + 1e-5, "α={alpha}: {lhs} vs {rhs} at {a} {b}");
            worst_relative = worst_relative.max((lhs - rhs).abs() / lhs.max(rhs).max(1e-30));
            worst_absolute = worst_absolute.max((lhs - rhs).abs());
        }
        eprintln!("α={alpha}: reciprocity worst relative {worst_relative:.1e}, absolute {worst_absolute:.1e}");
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

/// Mean sample weight (channel 0) split into reflection (wi on wo's side) and transmission,
/// delta samples included: what a path carries on, on average, either way.
fn reflected_and_transmitted(s: &Surface, wo: Vec3, n: u64) -> (f64, f64) {
    let (mut reflected, mut transmitted) = (0.0, 0.0);
    for i in 0..n {
        let u = |d| unit_float(hash_key(43, i, 0, d));
        if let Some(b) = s.sample_local(wo, u(0), Vec2::new(u(1), u(2))) {
            let w = b.weight.x as f64;
            if b.wi.z * wo.z > 0.0 { reflected += w } else { transmitted += w }
        }
    }
    (reflected / n as f64, transmitted / n as f64)
}

/// As α → 0 the rough models approach the smooth ones continuously: the mean weight a sample
/// carries (reflected and transmitted apart) tends to the smooth model's — the Fresnel
/// reflectance for a conductor; Fresnel's split of the crossing for glass — with no jump where
/// the renderer switches to the delta model (α < `SMOOTH_ALPHA` = 1e-4). Bound: within 5e-5 at
/// α = 2e-4, and closer than at α = 0.1: the rough lobe at α loses O(α) of its energy to masking,
/// and every α uses the same random numbers, so the noise cancels in the difference. Measured at
/// α = 2e-4: at most 1.4e-5 (glass at 45°), ≤ 5e-8 elsewhere; at α = 0.1, 7.6e-4 to 7.3e-2.
#[test]
fn rough_models_approach_the_smooth_ones_continuously_as_alpha_goes_to_zero() {
    let n = 200_000;
    let conductor = |alpha: f32| {
        Surface::Conductor(Conductor {
            eta: Vec3::splat(0.143),
            k: Vec3::splat(3.983),
            ggx: Ggx { alpha_x: alpha, alpha_y: alpha },
            tint: Vec3::ONE,
        })
    };
    let glass = |alpha: f32| {
        Surface::Dielectric(Dielectric { ior: 1.5, ggx: Ggx { alpha_x: alpha, alpha_y: alpha }, tint: Vec3::ONE })
    };
    for (name, model) in [("conductor", &conductor as &dyn Fn(f32) -> Surface), ("glass", &glass)] {
        for theta in [0.0, 45.0, 75.0] {
            let wo = incident(theta, false).as_vec3();
            let (r0, t0) = reflected_and_transmitted(&model(0.0), wo, n);
            let mut errors = Vec::new();
            for alpha in [0.1f32, 0.01, 1e-3, 2e-4] {
                let (r, t) = reflected_and_transmitted(&model(alpha), wo, n);
                errors.push(((r - r0).abs() + (t - t0).abs(), alpha));
            }
            let listed: Vec<String> = errors.iter().map(|(e, a)| format!("α {a}: {e:.1e}")).collect();
            eprintln!("{name} θ={theta}: smooth ({r0:.4}, {t0:.4}); |Δ| {}", listed.join(", "));
            let last = errors.last().unwrap().0;
            assert!(last <= 5e-5, "{name} θ={theta}: {last} from the smooth model at α = 2e-4");
            assert!(last < errors[0].0, "{name} θ={theta}: no closer at α = 2e-4 than at 0.1: {errors:?}");
        }
    }
}
