//! Shadow maps against the traced reference and against their known failure modes: acne,
//! peter-panning, cascade coverage, cube-map seams, PCSS penumbra growth, and the plan.

use std::f32::consts::FRAC_PI_2;

use candela_engine::components::{
    AreaLight, Camera, Integrator, PointLight, RenderOrigin, ShadowBias, ShadowFilter, SpotLight, Tonemap,
};
use candela_engine::frame::{PassId, SkippedPart, TraceOptions};
use candela_engine::image::{flip, rmse};
use candela_engine::math::Aabb;
use candela_engine::mesh;
use candela_engine::shadow::{LightShadow, MapLayout, ShadowMaps};
use candela_systems::shadow::fit::{CameraFrustum, cube_views};
use candela_systems::shadow::{Caster, render_depth};
use candela_tests::{engine, engine_from_ron, luminance, raster_and_traced, render, scene};
use glam::{Mat4, Vec2, Vec3};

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

/// The shadow maps of the first light named `light` as the first camera sees them.
/// A light's shadow maps as these tests probe them: at world points (the scenes sit near the
/// world's origin), carried into the render space the maps live in (`RenderOrigin`).
struct WorldShadow {
    shadow: std::sync::Arc<LightShadow>,
    origin: RenderOrigin,
}

impl std::ops::Deref for WorldShadow {
    type Target = LightShadow;
    fn deref(&self) -> &LightShadow {
        &self.shadow
    }
}

impl WorldShadow {
    fn render(&self, world: Vec3) -> Vec3 {
        self.origin.point(world.as_dvec3())
    }
    fn visibility(&self, world: Vec3, normal: Vec3) -> f32 {
        self.shadow.visibility(self.render(world), normal)
    }
    fn home_map(&self, world: Vec3) -> Option<&candela_engine::shadow::DepthMap> {
        self.shadow.home_map(self.render(world))
    }
}

fn shadow_of(e: &mut candela_engine::Engine, light: &str) -> WorldShadow {
    let light = e.entity_by_name(light).expect("light");
    let camera = e.cameras()[0];
    let shadow = e.world().resource::<ShadowMaps>().get(light, camera).expect("the light has shadow maps");
    WorldShadow { shadow, origin: *e.world().resource::<RenderOrigin>() }
}

const FLOOR_AND_CAMERA: &str = r#"
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 50), mesh: Quad, material: "white"),
"#;

#[test]
fn a_plane_at_80_degrees_incidence_has_no_acne_in_any_cascade() {
    // The sun 10° above the horizon over a 100 m floor; the camera looks along the floor so all
    // four cascades cover part of the image. A pixel is falsely shadowed if it is darker than the
    // same pixel with shadows off.
    let scene = |shadows: bool| {
        format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: (0, 1.5, 0), target: (3, 0.2, -20)),
         camera: (projection: Perspective(fov: Vertical(50), near: 0.1, far: 100), width: 320, height: 240)),
        {FLOOR_AND_CAMERA}
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: ({x}, {y}, -0.3)),
         light: Directional(irradiance: 3, shadows: {shadows} {settings})),
    ])"#,
            x = -(80f32.to_radians().sin()),
            y = -(80f32.to_radians().cos()),
            settings = if shadows { ", shadow: (max_distance: 40)" } else { "" },
        )
    };
    let mut lit = engine_from_ron(&scene(false)).unwrap();
    let reference = render(&mut lit);
    let mut e = engine_from_ron(&scene(true)).unwrap();
    let shadowed = render(&mut e);
    let shadow = shadow_of(&mut e, "sun");
    let MapLayout::Cascades { splits, .. } = &shadow.layout else { panic!("cascades") };
    assert_eq!(splits.len(), 5);

    // Each pixel's depth along the view axis, where its centre ray meets the floor (y = 0).
    let camera_entity = e.cameras()[0];
    let camera = e.world().get::<Camera>(camera_entity).unwrap().clone();
    // In world coordinates: the floor is the plane y = 0 there.
    let frustum = CameraFrustum::new(&camera, &candela_tests::world_from_view(&e, camera_entity));
    let (mut visible, mut false_shadow) = ([0u32; 4], [0u32; 4]);
    for y in 0..240 {
        for x in 0..320 {
            let across = Vec2::new((x as f32 + 0.5) / 160.0 - 1.0, 1.0 - (y as f32 + 0.5) / 120.0);
            let at_one = frustum.point(1.0, across) - frustum.eye;
            if at_one.y >= 0.0 {
                continue; // Sky.
            }
            let depth = -frustum.eye.y / at_one.y;
            let Some(cascade) = (0..4).find(|&i| depth >= splits[i] && depth < splits[i + 1]) else { continue };
            let (a, b) = (luminance(reference.get(x, y)), luminance(shadowed.get(x, y)));
            visible[cascade] += 1;
            if b < a * (1.0 - 1e-3) {
                false_shadow[cascade] += 1;
            }
        }
    }
    for c in 0..4 {
        assert!(visible[c] >= 200, "cascade {c} covers only {} pixels", visible[c]);
        let fraction = false_shadow[c] as f32 / visible[c] as f32;
        assert!(fraction < 1e-3, "cascade {c}: {:.3}% of {} pixels in false shadow", 100.0 * fraction, visible[c]);
    }
}

#[test]
fn a_box_on_a_plane_casts_a_shadow_from_its_contact_line() {
    for filter in ["Hard", "Pcf()"] {
        let mut e = engine_from_ron(&format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: (-3, 3, 4), target: (0, 0, 0)),
         camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 50), width: 64, height: 64)),
        {FLOOR_AND_CAMERA}
        (name: "box", transform: Trs(translation: (0, 0.5, 0), scale: 0.5), mesh: Cube, material: "white"),
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (-1, -1, 0)),
         light: Directional(irradiance: 3, shadows: true, shadow: (filter: {filter}))),
    ])"#
        ))
        .unwrap();
        e.run_frame();
        let shadow = shadow_of(&mut e, "sun");
        // The box's −x face meets the floor at x = −0.5; its shadow covers x ∈ (−1.5, −0.5).
        let contact = Vec3::new(-0.5, 0.0, 0.1);
        let texel = shadow.home_map(contact).unwrap().view.texel_world(1.0);
        let start = (0..=40)
            .map(|k| k as f32 * 0.05 * texel)
            .find(|&s| shadow.visibility(contact - Vec3::X * s, Vec3::Y) < 0.5)
            .expect("the shadow starts within 2 texels");
        assert!(start <= texel, "{filter}: shadow starts {:.2} texels from the contact line", start / texel);
        // And it is a shadow all the way across, to near its far end.
        for k in 1..9 {
            let p = contact - Vec3::X * (0.1 * k as f32);
            assert_eq!(shadow.visibility(p, Vec3::Y), 0.0, "{filter}: {p} is in the box's shadow");
        }
        assert_eq!(shadow.visibility(Vec3::new(1.0, 0.0, 0.0), Vec3::Y), 1.0, "{filter}: the lit side is lit");
    }
}

#[test]
fn cascades_cover_the_view_frustum_up_to_the_shadow_distance() {
    for (count, lambda) in [(1, 0.5), (3, 0.0), (4, 0.75), (4, 1.0)] {
        let mut e = engine_from_ron(&format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: (2, 4, 9), target: (0, 0, -10)),
         camera: (projection: Perspective(fov: Horizontal(70), near: 0.2, far: 80), width: 160, height: 90)),
        {FLOOR_AND_CAMERA}
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (-0.3, -1, -0.5)),
         light: Directional(irradiance: 3, shadows: true, shadow: (cascades: {count}, split_lambda: {lambda}, max_distance: 60))),
    ])"#
        ))
        .unwrap();
        e.run_frame();
        let shadow = shadow_of(&mut e, "sun");
        let MapLayout::Cascades { splits, maps, .. } = &shadow.layout else { panic!("cascades") };
        let camera_entity = e.cameras()[0];
        let camera = e.world().get::<Camera>(camera_entity).unwrap().clone();
        // In render space, where the cascades are.
        let frustum = CameraFrustum::new(&camera, &candela_tests::render_from_view(&e, camera_entity));
        assert!((splits[0] - 0.2).abs() < 1e-6 && (splits[count] - 60.0).abs() < 1e-3);
        for k in 0..=200 {
            let depth = 0.2 + (60.0 - 0.2) * (k as f32 / 200.0).powi(2) * 0.99999;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0), (0.0, 0.0), (0.3, -0.9)] {
                let p = frustum.point(depth, Vec2::new(a, b));
                let i = (0..count).find(|&i| depth < splits[i + 1]).unwrap();
                let view = &maps[i].as_ref().expect("the floor is in every cascade").view;
                let (xy, _) = view.project(view.view_from_world.transform_point3(p)).unwrap();
                assert!(xy.abs().max_element() <= 1.0, "{count} cascades, λ {lambda}: {p} outside cascade {i}: {xy}");
            }
        }
    }
}

/// Directions that graze cube-map edges and corners, and a Fibonacci sphere.
fn probe_directions() -> Vec<Vec3> {
    let mut d = Vec::new();
    for a in [-1.0f32, 1.0] {
        for b in [-1.0f32, 1.0] {
            for c in [-1.0f32, 0.0, 1.0] {
                d.extend([Vec3::new(a, b, c), Vec3::new(c, a, b), Vec3::new(b, c, a)]);
                // Just to either side of an edge.
                d.extend([Vec3::new(a, b * (1.0 - 1e-4), c * 0.5), Vec3::new(a * (1.0 - 1e-4), b, c * 0.5)]);
            }
        }
    }
    let n = 20_000;
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    d.extend((0..n).map(|k| {
        let z = 1.0 - 2.0 * (k as f32 + 0.5) / n as f32;
        let r = (1.0 - z * z).sqrt();
        let (s, c) = (k as f32 * golden).sin_cos();
        Vec3::new(r * c, r * s, z)
    }));
    d.into_iter().map(Vec3::normalize).collect()
}

fn cube_shadow(casters: &[Caster], filter: ShadowFilter) -> LightShadow {
    let bounds = Aabb { min: Vec3::splat(-3.0), max: Vec3::splat(3.0) };
    let faces = cube_views(Vec3::ZERO, &bounds, 256).map(|view| {
        let map = render_depth(view, casters);
        map.nearest.is_finite().then_some(map)
    });
    let layout = MapLayout::Cube { position: Vec3::ZERO, faces: Box::new(faces) };
    LightShadow::new(layout, filter, ShadowBias::default(), 0.2)
}

#[test]
fn point_light_cube_maps_have_no_cracks_along_cube_edges() {
    let filters = [
        ShadowFilter::Hard,
        ShadowFilter::Pcf { taps: 16, radius: 3.0 },
        ShadowFilter::Pcss { light_size: Some(0.05), taps: 16 },
    ];
    // A light inside a closed, tilted box: everything outside is in shadow, in every direction,
    // and filter taps that cross from face to face find the box in the next face too.
    let cube = mesh::cube();
    let tilted = Mat4::from_rotation_y(0.5) * Mat4::from_rotation_x(0.35) * Mat4::from_scale(Vec3::splat(0.4));
    let closed = [Caster { mesh: &cube, mesh_id: 0, world_from_local: tilted }];
    // A floor below an unenclosed light: every floor point is lit, across the five faces the
    // floor spans.
    let quad = mesh::quad();
    let floor_matrix =
        Mat4::from_translation(Vec3::NEG_Y) * Mat4::from_rotation_x(-FRAC_PI_2) * Mat4::from_scale(Vec3::splat(3.0));
    let floor = [Caster { mesh: &quad, mesh_id: 1, world_from_local: floor_matrix }];
    for filter in filters {
        let inside = cube_shadow(&closed, filter);
        let open = cube_shadow(&floor, filter);
        for d in probe_directions() {
            let p = d * 2.0;
            assert_eq!(inside.visibility(p, -d), 0.0, "{filter:?}: light leaks towards {d}");
            if d.y < -0.35 {
                let on_floor = d * (-1.0 / d.y);
                if on_floor.x.abs() < 2.9 && on_floor.z.abs() < 2.9 {
                    assert_eq!(open.visibility(on_floor, Vec3::Y), 1.0, "{filter:?}: false shadow at {on_floor}");
                }
            }
        }
    }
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
/// c·w with c computed below (≈ 0.66). Bound: 15% — one blocker depth makes PCSS's blocker
/// average exact, leaving the filter's 64 Vogel taps (steps of 1/64 in the ramp) and the cube
/// map's texels (≤ 4 mm here, 3% of the narrower penumbra). The plank test above cannot be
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
        assert!((measured / expected - 1.0).abs() <= 0.15, "plate at {h}: {measured} vs {expected}");
    }
}
