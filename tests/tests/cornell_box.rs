//! The Cornell box through the whole frame, headless.

use candela_engine::frame::PassId;
use candela_tests::{engine, luminance, scene};

#[test]
fn three_frames_show_red_left_green_right_and_the_light_brightest() {
    let mut e = engine(&scene("cornell_box.ron"));
    let reports = e.run_frames(3);
    assert_eq!(reports.len(), 3);
    let camera = e.cameras()[0];
    let film = e.frame(camera).unwrap();
    assert_eq!((film.width(), film.height()), (256, 256));
    assert!(film.all_finite(), "no NaN or ∞ anywhere");

    // Left wall (world −x is image left) and right wall, mid-height, where no box is in front.
    let left = film.mean_over(12, 100, 40, 150);
    let right = film.mean_over(216, 100, 244, 150);
    assert!(left.x > 3.0 * left.y && left.x > 3.0 * left.z, "left wall is red: {left}");
    assert!(right.y > 1.5 * right.x && right.y > 1.5 * right.z, "right wall is green: {right}");

    // The light quad projects to about x ∈ [107, 149], y ∈ [33, 40]: the brightest pixel is
    // there, and that region outshines the whole image by far.
    let (mut best, mut best_at) = (0.0, (0, 0));
    for y in 0..256 {
        for x in 0..256 {
            let l = luminance(film.get(x, y));
            if l > best {
                (best, best_at) = (l, (x, y));
            }
        }
    }
    assert!((100..157).contains(&best_at.0) && (25..48).contains(&best_at.1), "brightest pixel at {best_at:?}");
    let light = luminance(film.mean_over(112, 35, 144, 39));
    assert!(light > 10.0 * luminance(film.mean()), "light region {light}");
    // The emitter shows its radiance (luminance of (18.387, 13.9873, 6.75357) ≈ 14.4).
    assert!((light - 14.4).abs() < 0.2, "light region shows its radiance: {light}");
}

#[test]
fn walls_face_inward_and_boxes_are_drawn() {
    let mut e = engine(&scene("cornell_box.ron"));
    let report = e.run_frame();
    let raster = report.pass(PassId::Raster).unwrap();
    // 8 meshes: 5 walls + light (2 triangles each) + 2 cubes (12 each) = 36 triangles; walls and
    // light are one-sided and face the camera or sideways; cube back faces are culled.
    assert_eq!(raster.counts["triangles"], 36);
    assert!(raster.counts["triangles_backface_culled"] >= 10);
    let cull = report.pass(PassId::Cull).unwrap();
    assert_eq!(cull.counts["visible"], 8);
    assert_eq!(cull.counts["culled"], 0);
}
