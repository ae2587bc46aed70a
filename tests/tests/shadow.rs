//! Shadow maps against the traced reference and against their known failure modes: acne,
//! peter-panning, cascade coverage, cube-map seams (`candela_tests::shadow_cases`, which the
//! GPU tests run too), PCSS penumbra growth, and the plan.

use candela_engine::components::{AreaLight, Integrator, PointLight, SpotLight, Tonemap};
use candela_engine::frame::{PassId, SkippedPart, TraceOptions};
use candela_engine::image::{flip, rmse};
use candela_engine::shadow::MapLayout;
use candela_systems::shadow::render_depth;
use candela_tests::shadow_cases::{self, FLOOR_AND_CAMERA, shadow_of};
use candela_tests::{On, engine, engine_from_ron, raster_and_traced, render, scene};
use glam::Vec3;

fn direct(spp: u32) -> TraceOptions {
    TraceOptions { spp, integrator: Integrator::Direct, ..TraceOptions::default() }
}

/// Mean FLIP of the raster frame against traced direct lighting, with the scene's shadows and
/// with every light's shadows off (so a test can tell that the shadow maps did the work).
fn flip_against_direct(name: &str, spp: u32) -> (f32, f32) {
    let mut e = engine(&scene(name));
    let (raster, traced, report) = raster_and_traced(&mut e, direct(spp));
    let error = flip(&traced, &raster, 0.0, Tonemap::Aces);
    eprintln!(
        "{name}: mean FLIP {:.4}, RMSE {:.4}, shadow {:.1} ms, raster {:.1} ms",
        error.mean,
        rmse(&traced, &raster),
        report.pass(PassId::Shadow).and_then(|p| p.ms).unwrap_or(0.0),
        report.pass(PassId::Raster).and_then(|p| p.ms).unwrap_or(0.0)
    );
    let world = e.world_mut();
    for mut l in world.query::<&mut PointLight>().iter_mut(world) {
        l.shadows = false;
    }
    for mut l in world.query::<&mut SpotLight>().iter_mut(world) {
        l.shadows = false;
    }
    for mut l in world.query::<&mut AreaLight>().iter_mut(world) {
        l.shadows = false;
    }
    let unshadowed = render(&mut e);
    let without = flip(&traced, &unshadowed, 0.0, Tonemap::Aces).mean;
    eprintln!("{name}: without shadows mean FLIP {without:.4}");
    (error.mean, without)
}

/// The FLIP bounds are set so that the unshadowed frame fails them on its own (asserted): a
/// bound the frame without shadow maps also meets would not test the maps. Point and spot:
/// 0.015 — measured 0.006 with shadows (the traced reference's 64-spp noise and the raster's
/// filtered edges), 0.034–0.035 without. Cornell box: 0.05 — measured 0.033 (PCSS penumbrae
/// and the representative-direction glossy term), 0.078 without.
fn assert_flip_bound(name: &str, (with, without): (f32, f32), bound: f32) {
    assert!(with <= bound, "{name}: mean FLIP {with}, bound {bound}");
    assert!(without > bound, "{name}: the unshadowed frame ({without}) meets the bound {bound} too");
}

#[test]
fn point_light_hard_shadows_match_traced_direct_lighting() {
    assert_flip_bound("shadows_point.ron", flip_against_direct("shadows_point.ron", 64), 0.015);
}

#[test]
fn spot_light_shadows_match_traced_direct_lighting() {
    assert_flip_bound("shadows_spot.ron", flip_against_direct("shadows_spot.ron", 64), 0.015);
}

#[test]
fn cornell_box_area_light_with_pcss_matches_traced_direct_lighting() {
    assert_flip_bound("cornell_box.ron", flip_against_direct("cornell_box.ron", 256), 0.05);
}

#[test]
fn a_plane_at_80_degrees_incidence_has_no_acne_in_any_cascade() {
    shadow_cases::a_plane_at_80_degrees_incidence_has_no_acne_in_any_cascade(&On::Cpu);
}

#[test]
fn a_box_on_a_plane_casts_a_shadow_from_its_contact_line() {
    shadow_cases::a_box_on_a_plane_casts_a_shadow_from_its_contact_line(&On::Cpu);
}

#[test]
fn cascades_cover_the_view_frustum_up_to_the_shadow_distance() {
    shadow_cases::cascades_cover_the_view_frustum_up_to_the_shadow_distance(&On::Cpu);
}

#[test]
fn point_light_cube_maps_have_no_cracks_along_cube_edges() {
    shadow_cases::point_light_cube_maps_have_no_cracks_along_cube_edges(&mut render_depth);
}

#[test]
fn pcss_penumbrae_widen_with_distance_from_the_blocker() {
    // A point light of 0.4 m diameter 4 m above the floor; a plank standing at x = 1 (z ≤ 1)
    // throws a shadow whose side edge at receiver x lies near z = x. By similar triangles its
    // penumbra is 0.4·(x − 1) wide: 0.08 m at x = 1.2, 0.32 m at x = 1.8.
    let mut e = engine_from_ron(
        r#"Scene(materials: {"white": Diffuse(albedo: 0.8)}, entities: [
        (name: "camera", transform: LookAt(eye: (0, 5, 6), target: (1, 0, 0)),
         camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 50), width: 64, height: 64)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 50), mesh: Quad, material: "white"),
        (name: "plank", transform: Trs(translation: (1, 1, -1), scale: (0.02, 1, 2)), mesh: Cube, material: "white"),
        (name: "lamp", transform: Trs(translation: (0, 4, 0)),
         light: Point(intensity: 10, shadows: true, shadow: (resolution: 2048, filter: Pcss(light_size: 0.4, taps: 64)))),
    ])"#,
    )
    .unwrap();
    e.run_frame();
    let shadow = shadow_of(&mut e, "lamp");
    // 10 %–90 % width of the visibility ramp across the edge.
    let width = |x: f32| {
        let v = |z: f32| shadow.visibility(Vec3::new(x, 0.0, z), Vec3::Y);
        let zs: Vec<f32> = (0..=400).map(|k| x - 0.5 + k as f32 * 0.0025).collect();
        let first = |level: f32| zs.iter().copied().find(|&z| v(z) >= level).unwrap();
        let (z10, z50, z90) = (first(0.1), first(0.5), first(0.9));
        assert!((z50 - x).abs() < 0.05, "the edge at x = {x} is at z = {z50}");
        z90 - z10
    };
    let (near, far) = (width(1.2), width(1.8));
    eprintln!("penumbra 10–90 %: {near:.3} m at x = 1.2, {far:.3} m at x = 1.8");
    assert!(far > 2.5 * near, "penumbra {near} → {far}: should grow about 4×");
    // A disk light's edge ramps 10→90 % over ~0.75 of its penumbra: 0.06 m and 0.24 m exactly.
    // PCSS averages every blocker in its search disk, and near the base that includes higher
    // parts of the plank, so its penumbrae come out wider there (measured 0.115 m and 0.36 m).
    assert!((0.03..0.15).contains(&near) && (0.18..0.45).contains(&far), "{near}, {far}");
}

#[test]
fn only_lights_that_see_a_caster_get_shadow_maps_and_the_report_says_which() {
    let mut e = engine_from_ron(
        r#"Scene(materials: {"white": Diffuse(albedo: 0.8)}, entities: [
        (name: "camera", transform: LookAt(eye: (0, 3, 5), target: (0, 0, 0)),
         camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 50), width: 32, height: 32)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 3), mesh: Quad, material: "white"),
        (name: "down", transform: LookAt(eye: (0, 3, 0), target: (0, 0, 0), up: (0, 0, -1)),
         light: Spot(intensity: 5, inner_angle: 20, outer_angle: 30, shadows: true)),
        (name: "up", transform: LookAt(eye: (0, 3, 0), target: (0, 6, 0), up: (0, 0, -1)),
         light: Spot(intensity: 5, inner_angle: 20, outer_angle: 30, shadows: true)),
        (name: "unshadowed", transform: Trs(translation: (1, 2, 1)), light: Point(intensity: 1)),
    ])"#,
    )
    .unwrap();
    let report = e.run_frame();
    let shadow = report.pass(PassId::Shadow).unwrap();
    assert!(shadow.ran);
    assert_eq!(shadow.counts["lights"], 1);
    assert_eq!(shadow.counts["maps"], 1);
    assert_eq!(shadow.counts["maps_without_casters"], 1);
    assert_eq!(
        shadow.skipped_parts,
        [SkippedPart { what: "light 'up'".into(), reason: "no shadow caster in its frustum".into() }]
    );
    // Without a camera nothing is drawn, so nothing needs shadows.
    let mut no_camera = engine_from_ron(
        r#"Scene(entities: [(name: "sun", transform: LookAt(eye: (0, 0, 0), target: (1, -1, 0)), light: Directional(irradiance: 1, shadows: true))])"#,
    )
    .unwrap();
    let report = no_camera.run_frame();
    assert_eq!(report.pass(PassId::Shadow).unwrap().reason.as_deref(), Some("the scene has no camera"));
}

#[test]
fn cascades_keep_their_texel_grid_on_the_world_as_the_camera_moves() {
    // Moving the camera by a fraction of a texel moves each cascade by whole texels (or not at
    // all): a static point keeps its sub-texel position, so shadow edges do not crawl.
    let scene = |x: f32| {
        format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: ({x}, 3, 6), target: ({x}, 0, -4)),
         camera: (projection: Perspective(fov: Vertical(50), near: 0.1, far: 100), width: 32, height: 32)),
        {FLOOR_AND_CAMERA}
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (-0.4, -1, -0.3)),
         light: Directional(irradiance: 3, shadows: true, shadow: (max_distance: 30))),
    ])"#
        )
    };
    let sub_texel = |x: f32| {
        let mut e = engine_from_ron(&scene(x)).unwrap();
        e.run_frame();
        let shadow = shadow_of(&mut e, "sun");
        let MapLayout::Cascades { maps, .. } = &shadow.layout else { panic!("cascades") };
        // A world point, in each frame's render space (which moves with the camera).
        let p = shadow.render(Vec3::new(0.3, 0.0, -1.0));
        maps.iter()
            .map(|m| {
                let view = &m.as_ref().unwrap().view;
                let (xy, _) = view.project(view.view_from_world.transform_point3(p)).unwrap();
                let texels = (xy + 1.0) * 0.5 * view.resolution as f32;
                texels - texels.round()
            })
            .collect::<Vec<_>>()
    };
    let (a, b) = (sub_texel(0.0), sub_texel(0.0137));
    for (i, (a, b)) in a.iter().zip(&b).enumerate() {
        // 1e-2 texel: rounding of the light-space transforms of a point ~10 m away.
        assert!((*a - *b).abs().max_element() < 1e-2, "cascade {i}: {a} → {b}");
    }
}

#[test]
fn static_shadow_maps_are_rendered_once_and_redone_when_something_moves() {
    let mut e = engine(&scene("shadows_spot.ron"));
    let camera = e.cameras()[0];
    let first = e.run_frame();
    let image = e.frame(camera).unwrap().clone();
    assert_eq!(first.pass(PassId::Shadow).unwrap().counts["maps"], 1);
    let second = e.run_frame();
    let shadow = second.pass(PassId::Shadow).unwrap();
    assert_eq!((shadow.counts["maps"], shadow.counts["lights_reused"]), (0, 1), "nothing changed: {shadow:?}");
    assert_eq!(e.frame(camera).unwrap(), &image, "the reused maps give the same frame");
    // Moving a caster (or the light) makes them anew.
    let ball = e.entity_by_name("ball").unwrap();
    e.world_mut().get_mut::<candela_engine::components::Transform>(ball).unwrap().translation.x += 0.1;
    let third = e.run_frame();
    assert_eq!(third.pass(PassId::Shadow).unwrap().counts["maps"], 1);
    assert_ne!(e.frame(camera).unwrap(), &image);
}

/// The PCSS penumbra of a blocker at one depth against its similar-triangles width: a light of
/// diameter L at height H over the floor, a thin plate at height h whose edge lies under the
/// light, gives a penumbra w = L·h/(H − h) wide on the floor, whose visibility ramps like the
/// fraction of a disk of diameter w past a line. Its 10–90 % width is that of the disk profile,
/// c·w with c computed below (≈ 0.66). Bound: 5% — one blocker depth makes PCSS's blocker
/// average exact, leaving the filter's 64 Vogel taps (steps of 1/64 in the ramp, 1.6%) and the
/// cube map's texels (≤ 4 mm here, 3% of the narrower penumbra); measured 1.5% and 1.3%. The plank test above cannot be
/// this tight: its blockers span many depths.
#[test]
fn pcss_penumbra_width_follows_similar_triangles() {
    // The disk profile: the fraction of a unit-diameter disk with x < s, and where it crosses
    // 10% and 90%.
    let fraction = |s: f64| {
        let d = (2.0 * s).clamp(-1.0, 1.0); // offset over the radius
        (std::f64::consts::PI - d.acos() + d * (1.0 - d * d).sqrt()) / std::f64::consts::PI
    };
    let crossing =
        |level: f64| (0..=100_000).map(|k| -0.5 + k as f64 / 100_000.0).find(|&s| fraction(s) >= level).unwrap();
    let c = (crossing(0.9) - crossing(0.1)) as f32;
    let (light_size, height) = (0.4f32, 4.0f32);
    for h in [1.0f32, 2.0] {
        let mut e = engine_from_ron(&format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
            (name: "camera", transform: LookAt(eye: (0, 5, 6), target: (0, 0, 0)),
             camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 50), width: 32, height: 32)),
            (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 50), mesh: Quad, material: "white"),
            (name: "plate", transform: Trs(translation: (-2, {h}, 0), scale: (2, 0.001, 2)), mesh: Cube, material: "white"),
            (name: "lamp", transform: Trs(translation: (0, {height}, 0)),
             light: Point(intensity: 10, shadows: true, shadow: (resolution: 2048, filter: Pcss(light_size: {light_size}, taps: 64)))),
        ])"#
        ))
        .unwrap();
        e.run_frame();
        let shadow = shadow_of(&mut e, "lamp");
        let v = |x: f32| shadow.visibility(Vec3::new(x, 0.0, 0.0), Vec3::Y);
        let xs: Vec<f32> = (0..=2000).map(|k| -0.6 + k as f32 * 0.0006).collect();
        let first = |level: f32| xs.iter().copied().find(|&x| v(x) >= level).unwrap();
        let measured = first(0.9) - first(0.1);
        let expected = c * light_size * h / (height - h);
        eprintln!("plate at {h} m: 10–90 % penumbra {measured:.4} m, similar triangles {expected:.4} m (c = {c:.3})");
        // Derived above: 1.6% (taps) + 3% (texels); measured 1.5% and 1.3%.
        assert!((measured / expected - 1.0).abs() <= 0.05, "plate at {h}: {measured} vs {expected}");
    }
}
