//! Hard cases of placement: a scene far from the world's origin gives the frame it gives at the
//! origin (f64 placements, camera-relative rendering), a scene scaled by 10^±4 the frame of
//! metre scale, mirrored placements the frame of their mirror images, and a zero scale hides
//! an entity. Bounds and measurements in `scenes/hard/README.md`.

use bevy_ecs::prelude::*;
use candela_engine::Engine;
use candela_engine::components::{
    AntiAliasing, Camera, ChildOf, DirectionalLight, Integrator, Mesh3d, MotionVectors, PointLight, Projection,
    SpotLight, Transform,
};
use candela_engine::image::Film;
use candela_tests::engine;
use candela_tests::hard::{hard, raster_frame, relative_rmse, traced_frame};
use glam::{DVec3, Vec2, Vec4};

/// Where `far_from_origin.ron` is written.
const FAR: f64 = 1e7;

/// Moves every root entity (camera and lights included) by `offset`.
fn moved(e: &mut Engine, offset: DVec3) {
    let world = e.world_mut();
    let mut roots = world.query_filtered::<&mut Transform, Without<ChildOf>>();
    for mut t in roots.iter_mut(world) {
        t.translation += offset;
    }
}

/// The scene with its site at `site` (the file has it at 10⁷ on every axis).
fn far_scene_at(site: f64) -> Engine {
    let mut e = engine(&hard("far_from_origin.ron"));
    moved(&mut e, DVec3::splat(site - FAR));
    e
}

fn max_difference(a: &Film, b: &Film) -> f32 {
    a.pixels().iter().zip(b.pixels()).map(|(p, q)| (*p - *q).abs().max_element()).fold(0.0, f32::max)
}

/// The scene's detail is finer than f32 can place at 10⁷ (its step there is 1 m): the test
/// below would fail for any pass that let a world position reach f32.
#[test]
fn the_far_scene_has_detail_that_f32_world_coordinates_lose() {
    let mut e = engine(&hard("far_from_origin.ron"));
    let mut x = |name: &str| {
        let entity = e.entity_by_name(name).unwrap();
        e.world().get::<Transform>(entity).unwrap().translation.x
    };
    let (first, last) = (x("tooth_0"), x("tooth_9"));
    // Tolerance: the file's decimals, read as f64 (2e-9 m steps at 10⁷).
    assert!((last - first - 0.009).abs() < 1e-8, "{first} … {last}");
    assert_eq!(first as f32, last as f32, "f32 tells the comb's ends apart: the scene is not far enough");
}

/// 10⁵ and 10⁷ from the origin give the origin's frame. With the sun's cascades off, raster and
/// traced (16 spp, same seeds): bit for bit. Render-space positions are differences taken in
/// f64, and for this scene's coordinates (decimals of a few digits, moved by powers of ten)
/// they come out the same at every site (measured: identical at both). An f32 world position
/// anywhere in a pass breaks this at once (0.94 relative RMSE at 10⁵). With the cascades on:
/// relative RMSE ≤ 5e-3 — their texel grid is anchored to the world (so shadows hold still as
/// the camera moves), and moving the scene by 10⁵ or 10⁷ shifts the scene against that grid by
/// a fraction of a texel: the sun's PCF edges move by < 1 texel (0.2 mm here), a few percent of
/// the edge pixels (measured 1.7e-3 and 1.6e-3).
#[test]
fn far_from_the_origin_both_passes_give_the_frame_of_the_origin() {
    let sun_shadows = |e: &mut Engine, on: bool| {
        let world = e.world_mut();
        for mut sun in world.query::<&mut DirectionalLight>().iter_mut(world) {
            sun.shadows = on;
        }
    };
    for (cascades, bound) in [(false, 0.0), (true, 5e-3)] {
        let mut origin = far_scene_at(0.0);
        sun_shadows(&mut origin, cascades);
        let raster_at_origin = raster_frame(&mut origin);
        let traced_at_origin = traced_frame(&mut origin, Integrator::Path, 16);
        for site in [1e5, FAR] {
            let mut e = far_scene_at(site);
            sun_shadows(&mut e, cascades);
            let raster = raster_frame(&mut e);
            let error = relative_rmse(&raster_at_origin, &raster);
            let worst = max_difference(&raster_at_origin, &raster);
            eprintln!(
                "at {site:e}, cascades {cascades}: raster relative RMSE {error:.2e}, largest pixel difference {worst:.2e}"
            );
            assert!(error <= bound, "raster at {site:e}, cascades {cascades}: relative RMSE {error}");
            let traced = traced_frame(&mut e, Integrator::Path, 16);
            let error = relative_rmse(&traced_at_origin, &traced);
            eprintln!("at {site:e}: traced relative RMSE {error:.2e}");
            assert_eq!(error, 0.0, "traced at {site:e}: relative RMSE {error}");
        }
    }
}

/// TAA with a camera that moves each frame, far from the origin: the render origin follows the
/// camera, so last frame's projection must be carried into this frame's render space. After
/// six frames the film equals the one at the origin. Bound: relative RMSE ≤ 1e-3, as for one
/// raster frame (the history adds the same per-frame differences, blended).
#[test]
fn taa_history_follows_a_moving_camera_far_from_the_origin() {
    let frames = |site: f64| {
        let mut e = far_scene_at(site);
        let camera = e.cameras()[0];
        e.world_mut().get_mut::<Camera>(camera).unwrap().aa = AntiAliasing::Taa { blend: 0.2 };
        for _ in 0..6 {
            raster_frame(&mut e);
            // 0.3 mm a frame, across the comb.
            e.world_mut().get_mut::<Transform>(camera).unwrap().translation.x += 3e-4;
        }
        raster_frame(&mut e)
    };
    let (at_origin, far) = (frames(0.0), frames(FAR));
    let error = relative_rmse(&at_origin, &far);
    eprintln!("TAA at 1e7: relative RMSE {error:.2e}");
    assert!(error <= 1e-3, "relative RMSE {error}");
}

/// Motion vectors of a still surface seen by a moving camera: the render origin moves with the
/// camera, so last frame's projection has to be carried into this frame's render space or every
/// pixel would seem to move by the camera's whole step. The expected motion is worked out at the
/// origin in world coordinates: a pixel's ray meets the plate (the plane y = 0), and last
/// frame's projection of that point gives where it was. Bound 0.2 px: the stored motion is of
/// the surface point at a jittered sample (≤ 0.5 px from the centre), across which this 7 px
/// motion varies by ~1% (with the depth); a missing shift is the whole 7 px.
#[test]
fn motion_vectors_of_a_still_surface_measure_the_camera_step_far_from_the_origin() {
    let pixel = (20usize, 110usize);
    let step = DVec3::new(1e-3, 0.0, 0.0);
    let mut expected = None;
    for site in [0.0, FAR] {
        let mut e = far_scene_at(site);
        let camera = e.cameras()[0];
        e.world_mut().get_mut::<Camera>(camera).unwrap().aa = AntiAliasing::Taa { blend: 0.2 };
        raster_frame(&mut e);
        let before = candela_tests::clip_from_world(&e, camera);
        e.world_mut().get_mut::<Transform>(camera).unwrap().translation += step;
        raster_frame(&mut e);
        let motion = e.world().get::<MotionVectors>(camera).expect("TAA asks for motion vectors");
        let width = e.world().get::<Camera>(camera).unwrap().width as usize;
        let measured = motion.0[pixel.1 * width + pixel.0];
        let expected = *expected.get_or_insert_with(|| {
            let now = candela_tests::clip_from_world(&e, camera);
            let (w, h) = (width as f32, e.world().get::<Camera>(camera).unwrap().height as f32);
            let centre = Vec2::new(pixel.0 as f32 + 0.5, pixel.1 as f32 + 0.5);
            let ndc = Vec2::new(centre.x / w * 2.0 - 1.0, 1.0 - centre.y / h * 2.0);
            let unproject = |z: f32| {
                let p = now.inverse() * Vec4::new(ndc.x, ndc.y, z, 1.0);
                p.truncate() / p.w
            };
            let (a, b) = (unproject(1.0), unproject(0.5));
            let on_plate = a + (b - a) * (-a.y / (b.y - a.y));
            let clip = before * on_plate.extend(1.0);
            let ndc_before = clip.truncate().truncate() / clip.w;
            let before_px = Vec2::new((ndc_before.x + 1.0) * 0.5 * w, (1.0 - ndc_before.y) * 0.5 * h);
            centre - before_px
        });
        eprintln!("at {site:e}: motion {measured} (expected {expected})");
        assert!(expected.length() > 3.0, "the step must move the plate visibly: {expected}");
        assert!((measured - expected).length() <= 0.2, "at {site:e}: motion {measured}, expected {expected}");
    }
}

/// The whole scene scaled by `s` so that the picture stays: every root's position and every
/// mesh's size times `s`, the cameras' clip planes too, point and spot intensities times s² (so
/// irradiance I/r² stays). Radiance, directional irradiance and angles do not depend on scale.
fn scaled(e: &mut Engine, s: f32) {
    let world = e.world_mut();
    let mut roots = world.query_filtered::<(&mut Transform, Has<Mesh3d>), Without<ChildOf>>();
    for (mut t, is_mesh) in roots.iter_mut(world) {
        t.translation *= s as f64;
        if is_mesh {
            t.scale *= s;
        }
    }
    for mut camera in world.query::<&mut Camera>().iter_mut(world) {
        match &mut camera.projection {
            Projection::Perspective { near, far, .. } => (*near, *far) = (*near * s, *far * s),
            Projection::Orthographic { height, near, far } => {
                (*height, *near, *far) = (*height * s, *near * s, *far * s)
            }
        }
    }
    for mut light in world.query::<&mut PointLight>().iter_mut(world) {
        light.intensity *= s * s;
    }
    for mut light in world.query::<&mut SpotLight>().iter_mut(world) {
        light.intensity *= s * s;
    }
}

/// 1e-4 and 1e4 times the size give the frame of metre scale, shadows of every light type
/// included: bias, offsets, near planes and cascade fits must follow the scene. Raster bound:
/// relative RMSE ≤ 5e-6 — every length scales exactly by a power-of-ten factor, so only
/// rounding differs; shadow depths compared in texels (a scale-free unit) give the same
/// decisions (measured 1.2e-6 at 1e-4, 4.6e-7 at 1e4). Traced bound: 1e-2 at 16 spp, same
/// seeds: rounding sends a few paths elsewhere (measured 5.8e-3 at 1e-4, 7e-7 at 1e4). A shadow
/// that vanished or an absolute offset that swallowed the scene is the whole shadow, 0.1 or more.
#[test]
fn a_scene_scaled_by_ten_thousand_either_way_gives_the_same_frame() {
    let frame = |s: f32| {
        let mut e = engine(&hard("scaled_shadows.ron"));
        scaled(&mut e, s);
        (raster_frame(&mut e), traced_frame(&mut e, Integrator::Path, 16))
    };
    let (raster, traced) = frame(1.0);
    let mut failures = Vec::new();
    for s in [1e-4, 1e4] {
        let (r, t) = frame(s);
        let (raster_error, traced_error) = (relative_rmse(&raster, &r), relative_rmse(&traced, &t));
        eprintln!("scale {s:e}: raster relative RMSE {raster_error:.2e}, traced {traced_error:.2e}");
        if raster_error > 5e-6 || traced_error > 1e-2 {
            failures.push(format!("scale {s:e}: raster {raster_error:.2e}, traced {traced_error:.2e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// `scaled_root_tiny.ron` and `scaled_root_huge.ron`: a scene under a root scaled by 10^∓4 (the
/// camera and both shadowed lights inside it; the bulb's intensity times the scale squared)
/// gives the frames of the same scene with the root at scale 1. Only rounding differs: bounds
/// at 3× the measured (both scales alike): raster relative RMSE 5e-5 (measured 1.74e-5), mean
/// FLIP 5e-6 (1.58e-6); traced relative RMSE at 16 spp, same seeds, 3e-5 (9.0e-6). An absolute
/// length left in the shadow path takes the shadows away: before cascades and light sizes
/// followed the camera's and the lights' scale, raster RMSE 0.100 and 0.077, FLIP 0.026 and
/// 0.011.
#[test]
fn a_scene_under_a_scaled_root_gives_the_frame_of_the_unscaled_scene() {
    let frames = |e: &mut Engine| (raster_frame(e), traced_frame(e, Integrator::Path, 16));
    let mut failures = Vec::new();
    for (name, s) in [("scaled_root_tiny.ron", 1e-4f32), ("scaled_root_huge.ron", 1e4)] {
        let mut scaled = engine(&hard(name));
        let (raster, traced) = frames(&mut scaled);
        let mut unscaled = engine(&hard(name));
        set_transform(&mut unscaled, "world", |t| t.scale = glam::Vec3::ONE);
        let bulb = unscaled.entity_by_name("bulb").expect("the bulb");
        unscaled.world_mut().get_mut::<PointLight>(bulb).expect("a point light").intensity /= s * s;
        let (raster_1, traced_1) = frames(&mut unscaled);
        let camera = unscaled.cameras()[0];
        let lens = unscaled.world().get::<Camera>(camera).expect("a camera").clone();
        let flip = candela_engine::image::flip(&raster_1, &raster, lens.exposure, lens.tonemap).mean;
        let (raster_error, traced_error) = (relative_rmse(&raster_1, &raster), relative_rmse(&traced_1, &traced));
        eprintln!("{name}: raster relative RMSE {raster_error:.2e}, mean FLIP {flip:.2e}; traced {traced_error:.2e}");
        if raster_error > 5e-5 || flip > 5e-6 || traced_error > 3e-5 {
            failures.push(format!("{name}: raster {raster_error:.2e} (FLIP {flip:.2e}), traced {traced_error:.2e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

fn set_transform(e: &mut Engine, name: &str, change: impl FnOnce(&mut Transform)) {
    let entity = e.entity_by_name(name).unwrap_or_else(|| panic!("no entity '{name}'"));
    change(&mut e.world_mut().get_mut::<Transform>(entity).unwrap());
}

/// A one-sided cube mirrored on x is the cube itself, seen the same: windings come out
/// clockwise under a mirror, and back-face culling takes them reversed. Bound: raster relative
/// RMSE ≤ 2e-5, traced ≤ 1e-7 (16 spp, same seeds) — the same solid; only which triangle owns
/// a sample on a face's diagonal, and rounding, differ (measured 5.5e-6 and 2.1e-8). Without the reversal the raster pass culls the
/// cube's front faces and shows its inside: the whole block, ~0.1 of the frame.
#[test]
fn a_mirrored_cube_looks_like_the_cube() {
    let path = hard("mirrored_and_flattened.ron");
    let (mut mirrored, mut plain) = (engine(&path), engine(&path));
    set_transform(&mut plain, "block", |t| t.scale = t.scale.abs());
    let raster_error = relative_rmse(&raster_frame(&mut plain), &raster_frame(&mut mirrored));
    let traced_error = relative_rmse(
        &traced_frame(&mut plain, Integrator::Path, 16),
        &traced_frame(&mut mirrored, Integrator::Path, 16),
    );
    eprintln!("mirrored cube: raster relative RMSE {raster_error:.2e}, traced {traced_error:.2e}");
    assert!(raster_error <= 2e-5 && traced_error <= 1e-7, "raster {raster_error}, traced {traced_error}");
}

/// A one-sided emitting panel mirrored in z shines towards −z, as the same square turned half
/// a turn about its y axis does (the square is symmetric in x, so the two are one surface
/// with one front). Bound: raster relative RMSE ≤ 1e-2. The two triangulate the square along
/// different diagonals: the diffuse integral (Lambert's polygon formula) agrees to rounding,
/// but the glossy part of the block's Blinn-Phong takes one representative direction per
/// triangle (`raster::cpu::shade`), which depends on the triangulation (a first bound of 1e-3,
/// declared without that in mind, measured 4.5e-3). Traced: the mean within 1% — the
/// light is sampled on different triangles, so the noise differs, not the expectation (64 spp
/// of `direct` over 12,288 pixels: the mean's noise is ~0.2%). A mirror that lit the +z side
/// instead lights the other half of the floor: a change of the mean of ~50%.
#[test]
fn a_mirrored_one_sided_emitter_shines_from_its_mirrored_side() {
    let path = hard("mirrored_and_flattened.ron");
    let (mut mirrored, mut turned) = (engine(&path), engine(&path));
    set_transform(&mut turned, "panel", |t| {
        t.rotation *= glam::Quat::from_rotation_y(std::f32::consts::PI);
        t.scale = t.scale.abs();
    });
    let raster_error = relative_rmse(&raster_frame(&mut turned), &raster_frame(&mut mirrored));
    let (a, b) =
        (traced_frame(&mut turned, Integrator::Direct, 64), traced_frame(&mut mirrored, Integrator::Direct, 64));
    let mean_error = (b.mean().x / a.mean().x - 1.0).abs();
    eprintln!("mirrored panel: raster relative RMSE {raster_error:.2e}, traced mean {mean_error:.2e}");
    assert!(raster_error <= 1e-2 && mean_error <= 1e-2, "raster {raster_error}, traced mean {mean_error}");
}

/// A zero scale flattens the ball and the emitting quad (a zero-area light): no pass draws or
/// lights with them — both frames are the frames without them, bit for bit — and the frame
/// report names them.
#[test]
fn a_flattened_entity_is_drawn_by_no_pass_and_named_in_the_report() {
    let path = hard("mirrored_and_flattened.ron");
    let (mut flattened, mut without) = (engine(&path), engine(&path));
    for name in ["flat_ball", "flat_lamp"] {
        let entity = without.entity_by_name(name).unwrap();
        without.world_mut().despawn(entity);
    }
    assert_eq!(raster_frame(&mut flattened), raster_frame(&mut without));
    assert_eq!(traced_frame(&mut flattened, Integrator::Path, 4), traced_frame(&mut without, Integrator::Path, 4));
    let report = flattened.run_frame();
    let propagate = report.pass(candela_engine::frame::PassId::Propagate).unwrap();
    assert_eq!(propagate.counts["flattened_entities"], 2);
    for name in ["flat_ball", "flat_lamp"] {
        let named = format!("entity '{name}'");
        assert!(propagate.skipped_parts.iter().any(|p| p.what == named && p.reason.contains("zero scale")), "{name}");
    }
}
