//! The traced reference against closed forms and Mitsuba: the Cornell box mean, white furnaces,
//! pbrt's emitting sphere, convergence order, determinism, the plan.

use candela_engine::Engine;
use candela_engine::components::{Camera, Integrator};
use candela_engine::frame::{PassId, TraceOptions};
use candela_engine::image::{Film, TraceFilm};
use candela_engine::sampling::SamplerKind;
use candela_tests::closed_form::{self, EMITTING_SHELL};
use candela_tests::{On, engine, engine_from_ron, reference, scene, stats};
use glam::Vec3;

/// Traces the first camera at a chosen resolution and returns the mean film.
fn trace(e: &mut Engine, width: u32, height: u32, options: TraceOptions) -> Film {
    On::Cpu.trace(e, width, height, options).mean()
}

fn options(spp: u32, seed: u64) -> TraceOptions {
    TraceOptions { spp, seed, ..TraceOptions::default() }
}

/// The Cornell box's and the sphere scene's image means against Mitsuba 3.9's
/// (`stats::MITSUBA_*`: path, unbounded depth, box filter; the glass and gold spheres from the
/// hand-written `docs/mitsuba/cornell_spheres.xml`): a z-test per channel with both standard
/// errors (`stats::mean_matches`, α = 0.01 over both scenes' channels). The image mean of a box-filtered
/// film does not depend on the resolution, so 64² × 256 spp (10⁶ paths; a relative standard
/// error of 0.2–0.3% per channel, measured) tests the same integral as 256² × 1024 spp. The
/// negative control: the same mean biased by 1% is rejected (the test detects 0.7%).
#[test]
fn the_cornell_scenes_means_match_mitsuba() {
    for (name, mitsuba) in stats::MITSUBA_SCENES {
        let film = On::Cpu.trace(&mut engine(&scene(name)), 64, 64, options(256, 7));
        eprintln!("{}", stats::assert_mean_matches_with_control(name, &film, mitsuba, stats::MITSUBA_SCENES.len()));
    }
}

#[test]
fn white_furnace_diffuse_sphere_shows_its_albedo_and_glass_disappears() {
    for (material, expected) in
        [("Diffuse(albedo: 0.8)", 0.8f32), ("Diffuse(albedo: 1)", 1.0), ("Dielectric(ior: 1.5)", 1.0)]
    {
        let mut e = engine_from_ron(&format!(
            r#"Scene(
                materials: {{ "m": {material} }},
                entities: [
                    (name: "cam", transform: LookAt(eye: (0, 0, 4), target: (0, 0, 0)),
                     camera: (projection: Perspective(fov: Vertical(40), near: 0.01, far: 100), width: 32, height: 32)),
                    (name: "ball", mesh: Sphere(radius: 1), material: "m"),
                    (name: "sky", light: Environment(radiance: 1)),
                ],
            )"#
        ))
        .unwrap();
        let traced = On::Cpu.trace(&mut e, 32, 32, options(64, 3));
        let (film, variance) = (traced.mean(), traced.variance());
        // Pixels well inside the sphere's silhouette (radius ≈ 11.5 px around the centre).
        let (mut sum, mut var, mut n) = (0.0f64, 0.0f64, 0.0f64);
        for y in 0..32 {
            for x in 0..32 {
                let (dx, dy) = (x as f32 + 0.5 - 16.0, y as f32 + 0.5 - 16.0);
                if dx * dx + dy * dy < 64.0 {
                    sum += film.get(x, y).x as f64;
                    var += variance.get(x, y).x as f64;
                    n += 1.0;
                }
            }
        }
        let (mean, sigma) = (sum / n, var.sqrt() / n);
        let z = (mean - expected as f64) / sigma.max(1e-12);
        eprintln!("furnace {material}: {mean} vs {expected}, z {z:.2} (σ {sigma:.1e})");
        // Bound: 4σ of the region's mean, from its own variance image.
        assert!(z.abs() <= 4.0, "{material}: {mean} vs {expected}, z {z:.2}");
        assert_eq!(film.get(0, 0), Vec3::ONE, "{material}: the background is the environment");
    }
}

#[test]
fn white_furnace_rough_conductor_with_unit_fresnel_shows_its_single_scattering_albedo() {
    // k = 10⁴ makes F = 1 to within 10⁻⁷: all that is lost is what single-scattering GGX loses.
    let mut e = engine_from_ron(
        r#"Scene(
            materials: { "gold": Conductor(alpha: 0.7, eta: 1, k: 10000) },
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 0, 4), target: (0, 0, 0)),
                 camera: (projection: Perspective(fov: Vertical(40), near: 0.01, far: 100), width: 32, height: 32)),
                (name: "ball", mesh: Sphere(radius: 1), material: "gold"),
                (name: "sky", light: Environment(radiance: 1)),
            ],
        )"#,
    )
    .unwrap();
    let film = trace(&mut e, 32, 32, options(256, 5));
    // The centre pixels see the sphere at near-normal incidence; a convex object under a
    // uniform environment shows ∫ f cos dω: the BSDF's directional albedo, here by quadrature of
    // the published GGX formulas with F = 1 (`candela_tests::reference`, not the renderer's eval).
    let mf = reference::Microfacet { ax: 0.7, ay: 0.7 };
    let wo = glam::DVec3::Z;
    let albedo = reference::quadrature(false, |wi| {
        let h = (wo + wi).normalize();
        mf.d(h) * mf.g1(wo, h) * mf.g1(wi, h) / (4.0 * wo.z * wi.z)
    });
    let albedo = Vec3::splat(albedo as f32);
    let centre = film.mean_over(15, 15, 17, 17);
    // The four centre pixels span incidence angles up to ≈ 5°, where the albedo changes by
    // < 0.1%; tolerance 1.2% for the Monte Carlo noise of 1024 paths (3× the measured 0.37%).
    assert!(((centre - albedo) / albedo).abs().max_element() < 0.012, "{centre} vs quadrature {albedo}");
    assert!(albedo.x < 0.97, "α = 0.7 loses energy to multiple scattering: {albedo}");
}

#[test]
fn inside_an_emitting_diffuse_sphere_radiance_is_one() {
    let mut e = engine_from_ron(EMITTING_SHELL).unwrap();
    let film = trace(&mut e, 16, 16, options(256, 11));
    let mean = film.mean();
    // 65k paths, each bounce cosine-sampled under uniform radiance: only Russian roulette adds
    // noise (measured 7.6e-6 off, a fixed seed). Tolerance 3e-5. (It was 1.5% while points on the shell drew
    // light samples towards themselves and lost 3%: `trace::lights::cone`.)
    assert!((mean - Vec3::ONE).abs().max_element() < 3e-5, "{mean}");
    assert!(film.all_finite());
}

/// The error against an analytic value falls as 1/√spp: inside an emitting diffuse sphere
/// (Le = 0.5, ρ = 0.5) the radiance is exactly 1 everywhere, so each pixel's error is known
/// without a reference render or replicas. The log-log slope of RMSE against spp over 4…256
/// must be −½ within 0.1 (an unbiased estimator with finite variance; a bias would flatten it
/// towards 0 as the noise falls below it). Also asserted: the 256-spp RMSE is below 0.05.
#[test]
fn error_against_the_analytic_value_falls_as_one_over_root_spp() {
    let mut points = Vec::new();
    for spp in [4u32, 16, 64, 256] {
        let mut e = engine_from_ron(EMITTING_SHELL).unwrap();
        let film = trace(&mut e, 32, 32, options(spp, 100 + spp as u64));
        let squared: f64 = film.pixels().iter().map(|p| (*p - Vec3::ONE).length_squared() as f64 / 3.0).sum();
        let rmse = (squared / film.pixels().len() as f64).sqrt();
        points.push(((spp as f64).ln(), rmse.ln()));
    }
    let n = points.len() as f64;
    let (sx, sy) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (sxx, sxy) = points.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0 * p.0, b + p.0 * p.1));
    let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    eprintln!(
        "RMSE against L = 1 by spp: {:?}",
        points.iter().map(|p| (p.0.exp().round(), p.1.exp())).collect::<Vec<_>>()
    );
    assert!((slope + 0.5).abs() < 0.1, "log-log slope {slope} ({points:?})");
    assert!(points[3].1.exp() < 0.05, "RMSE at 256 spp {}", points[3].1.exp());
}

#[test]
fn traced_frames_are_bit_identical_on_one_and_two_threads_for_every_sampler() {
    for sampler in [SamplerKind::Independent, SamplerKind::Stratified, SamplerKind::Sobol] {
        let films: Vec<Film> = [1, 2]
            .into_iter()
            .map(|threads| {
                let mut e = engine(&scene("cornell_spheres.ron"));
                e.set_threads(threads).unwrap();
                trace(&mut e, 24, 24, TraceOptions { spp: 4, sampler, ..TraceOptions::default() })
            })
            .collect();
        assert_eq!(films[0], films[1], "{sampler:?}");
    }
}

#[test]
fn whitted_on_mirror_and_glass_is_finite_and_plausible() {
    let mut e = engine(&scene("cornell_spheres.ron"));
    let film = trace(
        &mut e,
        32,
        32,
        TraceOptions { spp: 4, integrator: candela_engine::components::Integrator::Whitted, ..TraceOptions::default() },
    );
    assert!(film.all_finite());
    let mean = film.mean();
    assert!(mean.x > 0.05 && mean.x < 1.0, "{mean}");
}

#[test]
fn the_trace_pass_runs_only_when_asked_and_accumulates_on_static_scenes() {
    let mut e = engine(&scene("cornell_box.ron"));
    let report = e.run_frame();
    let trace = report.pass(PassId::Trace).unwrap();
    assert!(!trace.ran);
    assert_eq!(trace.reason.as_deref(), Some("no camera has a Reference and --mode is raster"));
    assert!(!report.pass(PassId::Prepare).unwrap().ran);

    // furnace.ron has a Reference on its camera: it traces without being asked, and a static
    // scene accumulates over frames.
    let mut f = engine(&scene("furnace.ron"));
    let camera = f.cameras()[0];
    {
        let mut c = f.world_mut().get_mut::<Camera>(camera).unwrap();
        c.width = 8;
        c.height = 8;
    }
    let reports = f.run_frames(3);
    assert!(reports.iter().all(|r| r.pass(PassId::Trace).unwrap().ran));
    assert_eq!(reports[1].pass(PassId::Prepare).unwrap().counts["rebuilt"], 0, "static scene: nothing re-extracted");
    assert_eq!(f.world().get::<TraceFilm>(camera).unwrap().spp, 3 * 64);
    // Moving the camera resets the film.
    f.world_mut().get_mut::<candela_engine::components::Transform>(camera).unwrap().translation.x += 0.1;
    f.run_frame();
    assert_eq!(f.world().get::<TraceFilm>(camera).unwrap().spp, 64);
}

/// Russian roulette is unbiased: the Cornell box's image mean with roulette from depth 1 (most
/// paths cut early, survivors reweighted) and from depth 64 (practically never) agree within 3σ
/// of their difference, σ from the variance images.
#[test]
fn russian_roulette_changes_noise_not_the_mean() {
    let mean_and_sigma = |rr_depth: u32| {
        let mut e = engine(&scene("cornell_box.ron"));
        let options = TraceOptions { spp: 64, seed: 11 + rr_depth as u64, rr_depth, ..TraceOptions::default() };
        let (mean, variance) = stats::image_mean(&On::Cpu.trace(&mut e, 32, 32, options));
        (mean.x, variance.x)
    };
    let (early, var_early) = mean_and_sigma(1);
    let (late, var_late) = mean_and_sigma(64);
    let sigma = (var_early + var_late).sqrt();
    eprintln!("roulette: means {early:.5} and {late:.5}, σ of the difference {sigma:.1e}");
    assert!((early - late).abs() <= 3.0 * sigma, "rr from 1: {early}, from 64: {late}, σ {sigma}");
    assert!(var_early > var_late, "roulette from depth 1 is noisier");
}

/// Next-event estimation with lights of very different power: the light is chosen by power, and
/// the estimate must divide by that choice's probability. An orthographic camera looks straight
/// down on a diffuse floor lit by a 1 W·sr⁻¹ and a 100 W·sr⁻¹ point light; every pixel's traced
/// direct lighting is compared with the closed form ρ/π · Σ I cos θ / r² at its centre.
#[test]
fn next_event_estimation_with_unequal_lights_matches_the_closed_form() {
    let mut e = engine_from_ron(
        r#"Scene(
            materials: { "floor": Diffuse(albedo: 0.5) },
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 5, 0), target: (0, 0, 0), up: (0, 0, -1)),
                 camera: (projection: Orthographic(height: 2, near: 0.1, far: 10), width: 16, height: 16)),
                (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 4), mesh: Quad, material: "floor"),
                (name: "dim", transform: Trs(translation: (-0.5, 1, 0.3)), light: Point(intensity: 1)),
                (name: "bright", transform: Trs(translation: (0.7, 1.5, -0.4)), light: Point(intensity: 100)),
            ],
        )"#,
    )
    .unwrap();
    let options = TraceOptions {
        spp: 4096,
        seed: 3,
        integrator: candela_engine::components::Integrator::Direct,
        ..TraceOptions::default()
    };
    let film = trace(&mut e, 16, 16, options);
    let lights = [(Vec3::new(-0.5, 1.0, 0.3), 1.0f32), (Vec3::new(0.7, 1.5, -0.4), 100.0)];
    let (mut worst, mut sum_traced, mut sum_exact) = (0.0f32, 0.0, 0.0);
    for y in 0..16 {
        for x in 0..16 {
            // Pixel centre → floor point: x to +x, image rows down to +z (up is −z).
            let p = Vec3::new((x as f32 + 0.5) / 8.0 - 1.0, 0.0, (y as f32 + 0.5) / 8.0 - 1.0);
            let exact: f32 = lights
                .iter()
                .map(|&(l, intensity)| {
                    let d = l - p;
                    intensity * d.y / d.length() / d.length_squared()
                })
                .sum::<f32>()
                * 0.5
                / std::f32::consts::PI;
            let traced = film.get(x, y).x;
            worst = worst.max((traced - exact).abs() / exact);
            sum_traced += traced;
            sum_exact += exact;
        }
    }
    // Per pixel the noise is which light is picked: the dim one has pmf ≈ 1%, so at 4096 samples
    // it is drawn ~40 times and its share (≤ 6% of a pixel) is known to ~16%, ≤ 1% of the pixel:
    // 5% is over 4σ for the worst of 256 pixels. The pixel footprint's curvature error is under
    // 0.5% (measured: worst pixel 2.4%). The image sum: 2e-3 (measured 6.5e-4, a fixed seed). A
    // missing or squared 1/pmf is off by ~99% or ~1%, far outside.
    assert!(worst < 0.05, "worst pixel off by {worst}");
    assert!(((sum_traced - sum_exact) / sum_exact).abs() < 2e-3, "{sum_traced} vs {sum_exact}");
}

/// Whitted (and the path tracer) against a closed form: an emitter of radiance L seen through
/// k smooth mirrors at 45° has radiance F(45°)^k · L, F the conductor's Fresnel reflectance
/// from the textbook formula; one segment fewer than the chain needs shows nothing, as
/// `max_depth` counts segments for both (k mirrors: k + 1 segments). Bound 1e-6 relative: every
/// camera ray takes the one deterministic path, so only f32 rounding of the Fresnel terms
/// differs (a few ulps a bounce; measured ≤ 1.5e-7). A wrong Fresnel (Schlick, a swapped n and k, F at the wrong angle) is off by 1% or
/// more in some channel.
#[test]
fn mirrors_seen_through_k_bounces_give_the_closed_form() {
    closed_form::periscope_gives_fresnel_to_the_k(&On::Cpu, &[Integrator::Whitted, Integrator::Path], 1e-6);
}

/// `direct` and every finite `max_depth` against the emitting shell's closed form: with Le =
/// 0.5 and ρ = 0.5 a path of at most d segments gathers Le·Σ_{i<d} ρ^i = 1 − 2^−d (d = 1 the
/// shell itself, 2 its direct light, …); `direct` is d = 2. Bound: 4σ of each frame's image
/// mean from its own variance image (16² × 256 spp per depth; roulette is off below depth 5).
#[test]
fn every_finite_max_depth_and_direct_give_the_emitting_shells_closed_form() {
    closed_form::shell_gives_its_closed_form_at_every_depth(&On::Cpu, 256);
}
