//! The BSDF ladder (as Mitsuba's tests climb it): construction and closed forms, then
//! consistency of sample/eval/pdf, reciprocity, finiteness at the edges, then χ² of every
//! sampling routine against its pdf.

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::microfacet::Ggx;
use super::*;
use crate::sampling::chi2::{Chi2Config, sidak, sphere_test};
use crate::sampling::{hash_key, unit_float};

fn ggx(ax: f32, ay: f32) -> Ggx {
    Ggx { alpha_x: ax, alpha_y: ay }
}

const GOLD_ETA: Vec3 = Vec3::new(0.143, 0.374, 1.442);
const GOLD_K: Vec3 = Vec3::new(3.983, 2.385, 1.603);

/// Every non-delta model in the configurations the tests cover, with a name.
fn rough_models() -> Vec<(String, Surface)> {
    let mut m = vec![
        ("diffuse".to_string(), Surface::Diffuse(Diffuse { albedo: Vec3::new(0.8, 0.5, 0.2) })),
        (
            "blinn-phong".to_string(),
            Surface::BlinnPhong(BlinnPhong { diffuse: Vec3::splat(0.5), specular: Vec3::splat(0.4), shininess: 32.0 }),
        ),
        (
            "pbr dielectric".to_string(),
            Surface::Pbr(Pbr { base_color: Vec3::new(0.7, 0.3, 0.2), metallic: 0.0, roughness: 0.5 }),
        ),
        (
            "pbr metal".to_string(),
            Surface::Pbr(Pbr { base_color: Vec3::new(0.9, 0.6, 0.2), metallic: 1.0, roughness: 0.3 }),
        ),
    ];
    for (ax, ay) in [(0.05, 0.05), (0.2, 0.2), (0.7, 0.7), (0.05, 0.2), (0.7, 0.2)] {
        m.push((
            format!("conductor α=({ax},{ay})"),
            Surface::Conductor(Conductor { eta: GOLD_ETA, k: GOLD_K, ggx: ggx(ax, ay), tint: Vec3::ONE }),
        ));
    }
    for a in [0.05, 0.2, 0.7] {
        m.push((
            format!("rough glass α={a}"),
            Surface::Dielectric(Dielectric { ior: 1.5, ggx: ggx(a, a), tint: Vec3::ONE }),
        ));
    }
    m.push((
        "rough glass anisotropic".to_string(),
        Surface::Dielectric(Dielectric { ior: 1.5, ggx: ggx(0.1, 0.4), tint: Vec3::ONE }),
    ));
    m
}

fn incident(theta_degrees: f32, phi: f32, inside: bool) -> Vec3 {
    let t = theta_degrees.to_radians();
    let w = Vec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos());
    if inside { Vec3::new(w.x, w.y, -w.z) } else { w }
}

/// The incidences each model is tested at: outside always, inside for transmissive models.
fn incidences(s: &Surface) -> Vec<(f32, bool)> {
    let mut v: Vec<(f32, bool)> = [10.0, 45.0, 70.0, 89.0].iter().map(|&t| (t, false)).collect();
    if s.transmits() {
        v.extend([10.0, 45.0, 70.0, 89.0].iter().map(|&t| (t, true)));
    }
    v
}

/// The BSDF suite's χ² configuration: 2·10⁶ samples over 20 × 40 cells. 10⁶ did not reject a 1%
/// change of the rough glass lobe's roughness (p = 2.3e-4 against the per-test α of 1.5e-4);
/// 2·10⁶ rejects every negative control below (p ≤ 3e-5). More θ bins lowered the power.
fn bsdf_chi2() -> Chi2Config {
    Chi2Config { samples: 2_000_000, ..Chi2Config::default() }
}

#[test]
fn every_sampling_routine_passes_chi2_with_sidak_correction() {
    let models = rough_models();
    let cases: Vec<(String, Surface, Vec3)> = models
        .iter()
        .flat_map(|(name, s)| {
            incidences(s).into_iter().map(move |(t, inside)| {
                (format!("{name} θ={t} {}", if inside { "inside" } else { "outside" }), *s, incident(t, 0.7, inside))
            })
        })
        .collect();
    let alpha = sidak(0.01, cases.len());
    // The cases are independent (each seeds its own samples): one per core, the suite's
    // longest test otherwise.
    let failures: Vec<String> = cases
        .par_iter()
        .filter_map(|(name, s, wo)| {
            let r =
                sphere_test(&bsdf_chi2(), |u1, u| s.sample_local(*wo, u1, u).map(|b| b.wi), |wi| s.pdf_local(*wo, wi));
            (!r.passes(alpha)).then(|| format!("{name}: {r:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "χ² failures at per-test α = {alpha:.2e}:\n{}", failures.join("\n"));
}

#[test]
fn sample_weight_is_eval_over_pdf_and_pdf_agrees_with_sample() {
    for (name, s) in rough_models() {
        for (t, inside) in incidences(&s) {
            let wo = incident(t, 0.3, inside);
            for i in 0..2000u64 {
                let r = |d| unit_float(hash_key(9, i, 0, d));
                let Some(b) = s.sample_local(wo, r(0), Vec2::new(r(1), r(2))) else { continue };
                assert!(b.weight.is_finite() && b.pdf.is_finite() && b.wi.is_finite(), "{name}: non-finite sample");
                assert!(!b.delta);
                let pdf = s.pdf_local(wo, b.wi);
                // Tolerance: f32 round-off through the two code paths (half vectors, Fresnel).
                assert!((pdf - b.pdf).abs() <= 2e-3 * pdf.max(1.0), "{name} θ={t}: pdf {pdf} vs sampled {}", b.pdf);
                let expected = s.eval_local(wo, b.wi) * b.wi.z.abs() / pdf;
                assert!(
                    (expected - b.weight).abs().max_element() <= 2e-3 * expected.max_element().max(1.0),
                    "{name} θ={t}: weight"
                );
            }
        }
    }
}

#[test]
fn reflection_is_reciprocal() {
    for (name, s) in rough_models() {
        for i in 0..500u64 {
            let r = |d| unit_float(hash_key(4, i, 0, d));
            let a = crate::sampling::warp::square_to_cosine_hemisphere(Vec2::new(r(0), r(1)));
            let b = crate::sampling::warp::square_to_cosine_hemisphere(Vec2::new(r(2), r(3)));
            let (fab, fba) = (s.eval_local(a, b), s.eval_local(b, a));
            // Pbr's Fresnel uses wo·h = wi·h, so it is reciprocal too; tolerance is round-off.
            assert!((fab - fba).abs().max_element() <= 1e-4 * fab.max_element().max(1.0), "{name}: {fab} vs {fba}");
        }
    }
}

#[test]
fn no_nan_at_grazing_angles_or_vanishing_roughness() {
    let mut models = rough_models();
    for a in [1e-3f32, 1e-5, 0.0] {
        models.push((
            format!("conductor α={a}"),
            Surface::Conductor(Conductor { eta: GOLD_ETA, k: GOLD_K, ggx: ggx(a, a), tint: Vec3::ONE }),
        ));
        models.push((
            format!("glass α={a}"),
            Surface::Dielectric(Dielectric { ior: 1.5, ggx: ggx(a, a), tint: Vec3::ONE }),
        ));
    }
    let directions = [
        Vec3::Z,
        Vec3::X,
        Vec3::new(1.0, 0.0, 1e-7).normalize(),
        Vec3::new(0.0, 1.0, -1e-7).normalize(),
        -Vec3::Z,
        Vec3::new(0.3, 0.4, 0.866),
    ];
    for (name, s) in &models {
        for &wo in &directions {
            for &wi in &directions {
                assert!(s.eval_local(wo, wi).is_finite(), "{name}: eval({wo}, {wi})");
                assert!(s.pdf_local(wo, wi).is_finite(), "{name}: pdf({wo}, {wi})");
            }
            for i in 0..200u64 {
                let r = |d| unit_float(hash_key(5, i, 0, d));
                if let Some(b) = s.sample_local(wo, r(0), Vec2::new(r(1), r(2))) {
                    assert!(b.weight.is_finite() && b.wi.is_finite() && b.pdf.is_finite(), "{name}: sample at {wo}");
                }
            }
        }
    }
}

#[test]
fn smooth_dielectric_chooses_reflection_with_probability_fresnel_and_conserves_energy() {
    let glass = Dielectric { ior: 1.5, ggx: ggx(0.0, 0.0), tint: Vec3::ONE };
    for (theta, inside) in [(0.0f32, false), (60.0, false), (30.0, true), (60.0, true)] {
        let wo = incident(theta, 0.0, inside);
        let (f, _, _) = fresnel::fresnel_dielectric(wo.z, 1.5);
        let n = 100_000;
        let mut reflected = 0;
        for i in 0..n {
            let b = glass.sample(wo, (i as f32 + 0.5) / n as f32, Vec2::splat(0.5)).unwrap();
            assert!(b.delta);
            if b.wi.z * wo.z > 0.0 {
                reflected += 1;
                assert_eq!(b.wi, Vec3::new(-wo.x, -wo.y, wo.z));
            } else {
                // Snell's law: η_i sin θ_i = η_t sin θ_t, and radiance scales by 1/η².
                let (si, st) = ((1.0 - wo.z * wo.z).sqrt(), (1.0 - b.wi.z * b.wi.z).sqrt());
                assert!((si - b.eta * st).abs() < 1e-5);
                assert!((b.weight.x - 1.0 / (b.eta * b.eta)).abs() < 1e-6);
            }
        }
        assert!((reflected as f32 / n as f32 - f).abs() < 1e-3, "θ={theta} inside={inside}: {reflected} vs F={f}");
    }
}

/// A tint multiplies the lobe it names and nothing else: a conductor's reflection, a
/// dielectric's transmission (its reflection stays clear); the pdf and the sampled directions
/// do not move, so sampling stays as good as the untinted χ² tests show, and the weights carry
/// the colour. Rough and smooth, from outside and inside.
#[test]
fn a_tint_colours_its_lobe_and_leaves_sampling_alone() {
    let tint = Vec3::new(0.9, 0.5, 0.1);
    let tinted = |s: Surface| match s {
        Surface::Conductor(c) => Surface::Conductor(Conductor { tint, ..c }),
        Surface::Dielectric(d) => Surface::Dielectric(Dielectric { tint, ..d }),
        other => other,
    };
    let mut models = Vec::new();
    for a in [0.0, 0.3] {
        models.push(Surface::Conductor(Conductor { eta: GOLD_ETA, k: GOLD_K, ggx: ggx(a, a), tint: Vec3::ONE }));
        models.push(Surface::Dielectric(Dielectric { ior: 1.5, ggx: ggx(a, a), tint: Vec3::ONE }));
    }
    // Round-off only: the tinted value is the untinted one times the tint, computed in another
    // order (f32 products of a few factors, relative 1e-6).
    let close = |a: Vec3, b: Vec3| (a - b).abs().max_element() <= 1e-6 * b.abs().max_element().max(1e-6);
    for clear in models {
        let coloured = tinted(clear);
        let lobe_tint = |wo: Vec3, wi: Vec3| match clear {
            Surface::Dielectric(_) if wo.z * wi.z < 0.0 => tint,
            Surface::Dielectric(_) => Vec3::ONE,
            _ => tint,
        };
        for i in 0..2000u64 {
            let r = |d| unit_float(hash_key(7, i, 0, d));
            let wo = incident(89.0 * r(0), std::f32::consts::TAU * r(1), clear.transmits() && r(2) < 0.5);
            let wi = incident(179.0 * r(3), std::f32::consts::TAU * r(4), false);
            assert!(close(coloured.eval_local(wo, wi), clear.eval_local(wo, wi) * lobe_tint(wo, wi)), "{clear:?}");
            assert_eq!(coloured.pdf_local(wo, wi), clear.pdf_local(wo, wi));
            let (u1, u) = (r(5), Vec2::new(r(6), r(7)));
            match (clear.sample_local(wo, u1, u), coloured.sample_local(wo, u1, u)) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    assert!(a.wi == b.wi && a.pdf == b.pdf && a.delta == b.delta && a.eta == b.eta);
                    assert!(close(b.weight, a.weight * lobe_tint(wo, a.wi)), "{clear:?}: {} vs {}", b.weight, a.weight);
                }
                (a, b) => panic!("{clear:?}: sampled {a:?} clear, {b:?} tinted"),
            }
        }
    }
}

/// The χ² test has the power to see a wrong *shape*: samples of each model tested against the pdf
/// of the same model with its roughness (or exponent) 1% off — itself a normalised density, so
/// only the shape differs — are rejected at the same per-test α as the suite above, with the
/// suite's configuration. A test that passed these would not be evidence of anything.
#[test]
fn chi2_rejects_a_one_percent_change_of_shape() {
    let perturbed = |s: &Surface| -> Surface {
        match *s {
            Surface::Conductor(c) => {
                Surface::Conductor(Conductor { ggx: ggx(c.ggx.alpha_x * 1.01, c.ggx.alpha_y * 1.01), ..c })
            }
            Surface::Dielectric(d) => {
                Surface::Dielectric(Dielectric { ggx: ggx(d.ggx.alpha_x * 1.01, d.ggx.alpha_y * 1.01), ..d })
            }
            Surface::BlinnPhong(b) => Surface::BlinnPhong(BlinnPhong { shininess: b.shininess * 1.01, ..b }),
            Surface::Pbr(p) => Surface::Pbr(Pbr { roughness: p.roughness * 1.01, ..p }),
            other => other,
        }
    };
    let cases = [
        (
            "conductor α=0.2 at 45°",
            Surface::Conductor(Conductor { eta: GOLD_ETA, k: GOLD_K, ggx: ggx(0.2, 0.2), tint: Vec3::ONE }),
            45.0,
        ),
        (
            "conductor α=0.2 at 85° (grazing visible normals)",
            Surface::Conductor(Conductor { eta: GOLD_ETA, k: GOLD_K, ggx: ggx(0.2, 0.2), tint: Vec3::ONE }),
            85.0,
        ),
        (
            "rough glass α=0.2 at 30°",
            Surface::Dielectric(Dielectric { ior: 1.5, ggx: ggx(0.2, 0.2), tint: Vec3::ONE }),
            30.0,
        ),
        (
            "blinn-phong n=32 at 30°",
            Surface::BlinnPhong(BlinnPhong { diffuse: Vec3::splat(0.1), specular: Vec3::splat(0.8), shininess: 32.0 }),
            30.0,
        ),
        (
            "pbr metal r=0.3 at 30°",
            Surface::Pbr(Pbr { base_color: Vec3::splat(0.9), metallic: 1.0, roughness: 0.3 }),
            30.0,
        ),
    ];
    // The suite's per-test α (Šidák over its cases): a negative control must fail at least that.
    let suite_cases: usize = rough_models().iter().map(|(_, s)| incidences(s).len()).sum();
    let alpha = sidak(0.01, suite_cases);
    for (name, s, theta) in cases {
        let wrong = perturbed(&s);
        assert_ne!(wrong, s);
        let wo = incident(theta, 0.7, false);
        let r =
            sphere_test(&bsdf_chi2(), |u1, u| s.sample_local(wo, u1, u).map(|b| b.wi), |wi| wrong.pdf_local(wo, wi));
        assert!(!r.passes(alpha), "{name}: a 1% change of shape was not rejected: {r:?}");
    }
}
