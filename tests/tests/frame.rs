//! The frame as a whole: the plan simulates only what the scene calls for, hierarchy and
//! animation, culling, determinism across thread counts.

use candela_engine::components::{GlobalTransform, RenderOrigin, Transform, WorldAabb};
use candela_engine::frame::{PassDecision, PassId};
use candela_engine::mesh;
use candela_tests::{engine, engine_from_ron, render, scene};
use glam::{Mat4, Quat, Vec3};

#[test]
fn a_static_scene_without_shadow_lights_skips_simulate_and_shadow_and_says_why() {
    let mut e = engine(&scene("lights.ron"));
    let report = e.run_frame();
    let simulate = report.pass(PassId::Simulate).unwrap();
    assert!(!simulate.ran);
    assert_eq!(simulate.reason.as_deref(), Some("nothing is animated"));
    let shadow = report.pass(PassId::Shadow).unwrap();
    assert!(!shadow.ran);
    assert_eq!(shadow.reason.as_deref(), Some("no light casts shadows"));
    for ran in [PassId::Propagate, PassId::Cull, PassId::Raster] {
        assert!(report.pass(ran).unwrap().ran, "{ran} ran");
        assert!(report.pass(ran).unwrap().ms.is_some());
    }
    // The plan printed before rendering says the same.
    assert_eq!(e.plan().decision(PassId::Simulate), Some(&PassDecision::Skipped("nothing is animated".into())));
    // Report entries come in stage order.
    let names: Vec<_> = report.passes.iter().map(|p| p.name.name()).collect();
    assert_eq!(names, ["simulate", "propagate", "prepare", "cull", "shadow", "raster", "trace", "post", "output"]);
    let json = serde_json::to_string(&report).unwrap();
    assert!(json.contains(r#"{"name":"shadow","ran":false,"reason":"no light casts shadows"}"#), "{json}");
    assert!(json.contains(r#""name":"cull","ran":true,"ms":"#), "{json}");
}

#[test]
fn an_animated_scene_moves_and_any_frame_is_reproducible() {
    let path = scene("spinning_hierarchy.ron");
    let mut a = engine(&path);
    let reports = a.run_frames(6);
    assert!(reports.iter().all(|r| r.pass(PassId::Simulate).unwrap().ran));
    let cam = a.cameras()[0];
    let frame5 = a.frame(cam).unwrap().clone();
    let mut b = engine(&path);
    let frame0 = render(&mut b);
    assert_ne!(frame0, frame5, "frame 5 differs from frame 0");
    b.run_frames(5);
    let cam_b = b.cameras()[0];
    assert_eq!(b.frame(cam_b).unwrap(), &frame5, "frame 5 is bit-identical on a second run");
}

#[test]
fn a_child_of_a_rotated_scaled_parent_lands_where_the_matrices_say() {
    let mut e = engine_from_ron(
        r#"Scene(
            materials: { "m": Diffuse(albedo: 0.5) },
            entities: [
                (name: "parent", transform: Trs(translation: (1, 2, 3), rotation: AxisAngle(axis: (0, 0, 1), degrees: 90), scale: (2, 1, 0.5))),
                (name: "child", parent: "parent", transform: Trs(translation: (1, 0, 0), rotation: Euler((0, 45, 0)), scale: 0.5), mesh: Cube, material: "m"),
                (name: "grandchild", parent: "child", transform: Trs(translation: (0, 0, 2))),
            ],
        )"#,
    )
    .unwrap();
    e.run_frame();
    let parent = Mat4::from_scale_rotation_translation(
        Vec3::new(2.0, 1.0, 0.5),
        Quat::from_rotation_z(90f32.to_radians()),
        Vec3::new(1.0, 2.0, 3.0),
    );
    let child_local =
        Mat4::from_scale_rotation_translation(Vec3::splat(0.5), Quat::from_rotation_y(45f32.to_radians()), Vec3::X);
    let child = e.entity_by_name("child").unwrap();
    let grandchild = e.entity_by_name("grandchild").unwrap();
    let g = RenderOrigin::default().relative(e.world().get::<GlobalTransform>(child).unwrap());
    // Tolerance: f32 round-off of two 4×4 products.
    assert!(g.abs_diff_eq(parent * child_local, 1e-5), "{g} vs {}", parent * child_local);
    // The child's origin: parent scales x by 2 then turns +x into +y, then moves by (1, 2, 3).
    assert!((g.transform_point3(Vec3::ZERO) - Vec3::new(1.0, 4.0, 3.0)).length() < 1e-5);
    let gg = RenderOrigin::default().relative(e.world().get::<GlobalTransform>(grandchild).unwrap());
    let local = RenderOrigin::default().relative_affine(&e.world().get::<Transform>(grandchild).unwrap().to_affine());
    assert!(gg.abs_diff_eq(g * local, 1e-5));
    // World bounds hold every transformed corner of the cube.
    let aabb = RenderOrigin::default().aabb(e.world().get::<WorldAabb>(child).unwrap());
    for c in mesh::cube().aabb().corners() {
        let p = g.transform_point3(c);
        assert!(p.cmpge(aabb.min - 1e-5).all() && p.cmple(aabb.max + 1e-5).all());
    }
}

#[test]
fn an_object_outside_the_frustum_is_culled_and_changes_nothing() {
    let base = std::fs::read_to_string(scene("cornell_box.ron")).unwrap();
    // A cube behind the camera (the camera is at z = 3.9 looking down −z).
    let extra = base.replacen(
        "entities: [",
        r#"entities: [
        (name: "behind", transform: Trs(translation: (0, 0, 8)), mesh: Cube, material: "white"),
        (name: "behind_unculled", transform: Trs(translation: (0, 0, 9)), mesh: Cube, material: "white", frustum_culling: false),"#,
        1,
    );
    let dir = candela_tests::temp_dir("cull");
    std::fs::write(dir.join("with_extra.ron"), extra).unwrap();
    let mut with = engine(&dir.join("with_extra.ron"));
    let report = with.run_frame();
    let cull = report.pass(PassId::Cull).unwrap();
    assert_eq!(cull.counts["culled"], 1);
    assert_eq!(cull.counts["visible"], 9, "8 in view + the one exempt from culling");
    let cam = with.cameras()[0];
    let mut without = engine(&scene("cornell_box.ron"));
    assert_eq!(with.frame(cam).unwrap(), &render(&mut without), "the image is unchanged");
}

#[test]
fn frames_are_bit_identical_on_one_and_two_threads() {
    for name in ["cornell_box.ron", "lights.ron", "bunny.ron", "shadows_point.ron", "shadows_spot.ron"] {
        let films: Vec<_> = [1, 2]
            .into_iter()
            .map(|threads| {
                let mut e = engine(&scene(name));
                e.set_threads(threads).unwrap();
                render(&mut e)
            })
            .collect();
        assert_eq!(films[0], films[1], "{name}");
    }
}

#[test]
fn every_shipped_scene_loads_and_renders_finite_nonblack_frames() {
    for entry in std::fs::read_dir(candela_tests::repo_root().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|x| x != "ron") {
            continue;
        }
        let mut e = engine(&path);
        let film = render(&mut e);
        assert!(film.all_finite(), "{}", path.display());
        assert!(film.mean().max_element() > 0.01, "{} is not black", path.display());
    }
}

/// Change detection is exact: a static scene's second frame finds no transform, bound or light
/// changed (so nothing downstream is redone), an animated one finds what moved.
#[test]
fn propagation_writes_only_what_changed() {
    let count = |r: &candela_engine::FrameReport, key: &str| r.pass(PassId::Propagate).unwrap().counts[key];
    let mut still = engine(&scene("lights.ron"));
    let reports = still.run_frames(2);
    assert!(count(&reports[0], "transforms_changed") > 0 && count(&reports[0], "lights_changed") == 1);
    for key in ["transforms_changed", "world_aabbs_changed", "lights_changed"] {
        assert_eq!(count(&reports[1], key), 0, "{key} on a static frame");
    }
    let mut moving = engine(&scene("spinning_hierarchy.ron"));
    let reports = moving.run_frames(2);
    assert!(count(&reports[1], "transforms_changed") > 0);
    assert!(count(&reports[1], "world_aabbs_changed") > 0);
}

/// The lights every pass reads are extracted once, in the propagate pass, from the World.
#[test]
fn the_frames_lights_are_extracted_once_for_every_pass() {
    let mut e = engine(&scene("lights.ron"));
    let report = e.run_frame();
    let lights = e.world().resource::<candela_engine::light::SceneLights>();
    let propagate = report.pass(PassId::Propagate).unwrap();
    assert_eq!(propagate.counts["punctual_lights"], lights.punctual.len() as u64);
    assert_eq!(report.pass(PassId::Raster).unwrap().counts["punctual_lights"], lights.punctual.len() as u64);
    assert_eq!(lights.punctual.len(), 3, "lights.ron has a point, a spot and a directional light");
}
