//! Scenes whose radiance is known in closed form, and the test bodies that hold a tracer to
//! them, run on the CPU by `tests/trace.rs` and on every GPU adapter by `tests/gpu.rs`: pbrt's
//! emitting diffuse shell at every path depth, and a periscope of conductor mirrors.

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use glam::Vec3;

use crate::On;

/// pbrt's analytic case: L = Le + ρ·L with Le = 0.5, ρ = 0.5 gives L = 1 everywhere inside.
pub const EMITTING_SHELL: &str = r#"Scene(
    materials: { "glow": Emissive(radiance: 0.5, surface: Diffuse(albedo: 0.5), two_sided: true) },
    entities: [
        (name: "cam", transform: LookAt(eye: (0.1, -0.2, 0.3), target: (1, 0.5, -2)),
         camera: (projection: Perspective(fov: Vertical(70), near: 0.01, far: 100), width: 16, height: 16)),
        (name: "shell", mesh: Sphere(radius: 2), material: "glow"),
    ],
)"#;

/// What a path of at most `max_depth` segments gathers inside `EMITTING_SHELL` (Le = 0.5,
/// ρ = 0.5): Le·Σ_{i<d} ρ^i = 1 − 2^−d; d = 1 is the shell itself, 2 its direct light.
pub fn shell_radiance(max_depth: i32) -> f64 {
    1.0 - 0.5f64.powi(max_depth)
}

/// The periscope mirrors' complex index per channel.
pub const PERISCOPE_ETA: [f64; 3] = [0.2, 0.9, 1.5];
pub const PERISCOPE_K: [f64; 3] = [3.0, 2.5, 2.0];

/// The unpolarised Fresnel reflectance of a conductor of complex index n + ik at incidence θ,
/// written from the textbook formula (Born & Wolf; pbrt-v3's `FrConductor` derivation), not
/// the renderer's: the closed form the mirror tests compare with.
pub fn conductor_reflectance(cos: f64, n: f64, k: f64) -> f64 {
    let (c2, s2) = (cos * cos, 1.0 - cos * cos);
    let t0 = n * n - k * k - s2;
    let a2b2 = (t0 * t0 + 4.0 * n * n * k * k).sqrt();
    let a = (0.5 * (a2b2 + t0)).sqrt();
    let rs = (a2b2 + c2 - 2.0 * a * cos) / (a2b2 + c2 + 2.0 * a * cos);
    let rp = rs * (a2b2 * c2 + s2 * s2 - 2.0 * a * cos * s2) / (a2b2 * c2 + s2 * s2 + 2.0 * a * cos * s2);
    0.5 * (rs + rp)
}

/// A periscope of `k` smooth conductor mirrors at 45° (a staircase: each turns the ray by 90°)
/// and an emitter of radiance (1, 2, 3) after the last, seen by an orthographic camera: the
/// scene's RON.
pub fn periscope(k: usize) -> String {
    let mut entities = String::new();
    let (mut at, mut heading_x) = (Vec3::ZERO, false);
    for i in 0..k {
        // Facing a ray along −z the mirror's normal is (1, 0, 1)/√2 (it sends the ray to +x);
        // facing one along +x it is (−1, 0, −1)/√2 (back to −z).
        let yaw = if heading_x { -135 } else { 45 };
        entities += &format!(
            "(name: \"mirror_{i}\", transform: Trs(translation: ({}, 0, {}), rotation: Euler((0, {yaw}, 0)), scale: 0.3), mesh: Quad, material: \"mirror\"),\n",
            at.x, at.z
        );
        heading_x = !heading_x;
        at += if heading_x { Vec3::X } else { Vec3::NEG_Z };
    }
    // The emitter one metre on, facing back along the ray.
    let yaw = if heading_x { -90 } else { 0 };
    entities += &format!(
        "(name: \"panel\", transform: Trs(translation: ({}, 0, {}), rotation: Euler((0, {yaw}, 0)), scale: 0.5), mesh: Quad, material: \"panel\"),\n",
        at.x, at.z
    );
    let (eta, k) = (PERISCOPE_ETA, PERISCOPE_K);
    let (eta, k) = ((eta[0], eta[1], eta[2]), (k[0], k[1], k[2]));
    format!(
        r#"Scene(
            materials: {{
                "mirror": Conductor(eta: {eta:?}, k: {k:?}),
                "panel": Emissive(radiance: (1, 2, 3)),
            }},
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 0, 2), target: (0, 0, 0)),
                 camera: (projection: Orthographic(height: 0.2, near: 0.1, far: 10), width: 8, height: 8)),
                {entities}
            ],
        )"#
    )
}

/// `EMITTING_SHELL` at every finite `max_depth` 1…6 gathers `shell_radiance(d)`, and `direct`
/// d = 2's 0.75, on `on` at 16² × `spp`. Bound: 4σ of the image mean from the film's own
/// variance image; the depths below roulette's (5) are noiseless, so there it is exact (to
/// 1e-7, the floor on σ).
pub fn shell_gives_its_closed_form_at_every_depth(on: &On, spp: u32) {
    let cases = (1..=6).map(|d| (Integrator::Path, d, shell_radiance(d))).chain([(Integrator::Direct, -1, 0.75)]);
    for (integrator, max_depth, expected) in cases {
        let options =
            TraceOptions { spp, seed: (20 + max_depth) as u64, max_depth, integrator, ..TraceOptions::default() };
        let film = on.trace(&mut on.engine(EMITTING_SHELL), 16, 16, options);
        let (mean, variance) = crate::stats::image_mean(&film);
        let (mean, sigma) = (mean.x, variance.x.sqrt());
        println!("{integrator:?} max_depth {max_depth}: mean {mean:.6} vs {expected:.6} (σ {sigma:.1e})");
        assert!(
            (mean - expected).abs() <= 4.0 * sigma.max(1e-7),
            "{integrator:?} max_depth {max_depth} on {on:?}: {mean} vs {expected}, σ {sigma}"
        );
    }
}

/// `periscope(k)` for k = 1…3, traced by each of `integrators` on `on`: the centre pixels show
/// F(45°)^k · L (`conductor_reflectance`) within `bound` relative, and one segment fewer than
/// the chain needs (k + 1) shows nothing: `max_depth` counts segments for every integrator.
pub fn periscope_gives_fresnel_to_the_k(on: &On, integrators: &[Integrator], bound: f32) {
    let f45 = |c: usize| conductor_reflectance(std::f64::consts::FRAC_1_SQRT_2, PERISCOPE_ETA[c], PERISCOPE_K[c]);
    for k in 1..=3usize {
        let expected = Vec3::from_array([0, 1, 2].map(|c| ((c + 1) as f64 * f45(c).powi(k as i32)) as f32));
        for &integrator in integrators {
            let centre = |max_depth: i32| {
                let options = TraceOptions { spp: 1, max_depth, integrator, seed: 1, ..TraceOptions::default() };
                on.trace(&mut on.engine(&periscope(k)), 8, 8, options).mean().mean_over(2, 2, 6, 6)
            };
            let segments = k as i32 + 1;
            let seen = centre(segments);
            let error = ((seen - expected) / expected).abs().max_element();
            println!("{k} mirrors, {integrator:?}: {seen} vs F^k·L = {expected} (relative {error:.1e})");
            assert!(error <= bound, "{k} mirrors, {integrator:?} on {on:?}: {seen} vs {expected}");
            assert_eq!(centre(segments - 1), Vec3::ZERO, "{k} mirrors, {integrator:?}, max_depth {}", segments - 1);
        }
    }
}
