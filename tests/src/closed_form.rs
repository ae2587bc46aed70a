//! Scenes whose radiance is known in closed form, shared by the CPU and GPU tracer tests: pbrt's
//! emitting diffuse shell and a periscope of conductor mirrors.

use candela_engine::Engine;
use glam::Vec3;

use crate::engine_from_ron;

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
/// and an emitter of radiance (1, 2, 3) after the last, seen by an orthographic camera.
pub fn periscope(k: usize) -> Engine {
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
    engine_from_ron(&format!(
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
    ))
    .unwrap()
}
