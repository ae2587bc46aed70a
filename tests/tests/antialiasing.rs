//! Anti-aliasing ranked against a 64-sample supersampled reference, and TAA's behaviour on
//! moving objects.

use candela_engine::components::{AntiAliasing, Transform};
use candela_engine::image::{Film, rmse};
use candela_tests::{engine, engine_from_ron, luminance, render, scene, set_first_camera};
use glam::Vec3;

/// The first camera's frame after `frames` frames with `msaa` and `aa`.
fn frame_with(msaa: u32, aa: AntiAliasing, frames: usize) -> Film {
    let mut e = engine(&scene("aa_edges.ron"));
    set_first_camera(&mut e, |c| {
        c.msaa = msaa;
        c.aa = aa;
    });
    for _ in 1..frames {
        e.run_frame();
    }
    render(&mut e)
}

/// The scene at 8× the resolution, box-filtered down: 64 regularly placed samples per pixel.
fn supersampled() -> Film {
    let mut e = engine(&scene("aa_edges.ron"));
    set_first_camera(&mut e, |c| {
        c.width *= 8;
        c.height *= 8;
    });
    let big = render(&mut e);
    let (w, h) = (big.width() / 8, big.height() / 8);
    let mut small = Film::new(w, h);
    for y in 0..h {
        for x in 0..w {
            small.pixels_mut()[(y * w + x) as usize] = big.mean_over(x * 8, y * 8, x * 8 + 8, y * 8 + 8);
        }
    }
    small
}

#[test]
fn anti_aliasing_methods_rank_as_expected_against_supersampling() {
    let reference = supersampled();
    let error = |film: &Film| rmse(&reference, film);
    let none = error(&frame_with(1, AntiAliasing::None, 1));
    let fxaa = error(&frame_with(1, AntiAliasing::Fxaa, 1));
    let msaa4 = error(&frame_with(4, AntiAliasing::None, 1));
    let msaa16 = error(&frame_with(16, AntiAliasing::None, 1));
    let taa = error(&frame_with(1, AntiAliasing::Taa { blend: 0.1 }, 16));
    eprintln!(
        "RMSE vs 64× supersampling: none {none:.4}, FXAA {fxaa:.4}, MSAA4 {msaa4:.4}, MSAA16 {msaa16:.4}, TAA×16 {taa:.4}"
    );
    assert!(none > fxaa, "FXAA improves on no AA: {none} vs {fxaa}");
    assert!(msaa4 > msaa16, "16 samples beat 4: {msaa4} vs {msaa16}");
    assert!(none > msaa4);
    assert!(taa < none, "16 static TAA frames beat no AA: {taa} vs {none}");
}

#[test]
fn taa_leaves_no_ghost_trail_behind_a_moving_object() {
    // A bright square crossing a dark, lit floor at 3 pixels per frame.
    let ron = r#"Scene(
        materials: {"floor": Emissive(radiance: 0.1), "white": Emissive(radiance: 1.0)},
        entities: [
            (name: "camera", transform: Trs(translation: (0, 0, 5)),
             camera: (projection: Orthographic(height: 4, near: 0.1, far: 20), width: 160, height: 80, tonemap: None, aa: Taa())),
            (name: "floor", transform: Trs(translation: (0, 0, -1), scale: (5, 3, 1)), mesh: Quad, material: "floor"),
            (name: "square", transform: Trs(scale: 0.3), mesh: Quad, material: "white"),
        ],
    )"#;
    let mut taa = engine_from_ron(ron).unwrap();
    let mut plain = engine_from_ron(&ron.replace("aa: Taa()", "aa: None")).unwrap();
    // 160 px over 8 m: 20 px per metre; 3 px per frame is 0.15 m.
    let (step, px_per_m) = (0.15, 20.0);
    let mut worst = 0;
    for frame in 0..20 {
        let x = -2.0 + step * frame as f32;
        for e in [&mut taa, &mut plain] {
            let square = e.entity_by_name("square").unwrap();
            e.world_mut().get_mut::<Transform>(square).unwrap().translation = glam::DVec3::new(x as f64, 0.0, 0.0);
        }
        let (a, b) = (render(&mut taa), render(&mut plain));
        if frame < 4 {
            continue; // Let the history fill.
        }
        // The trailing edge's column, and how far behind it the TAA frame is brighter than the
        // frame without AA (which shows bare floor there).
        let trailing = ((x - 0.3 + 4.0) * px_per_m) as i64;
        for behind in 1..30 {
            let column = trailing - behind;
            if column < 0 {
                break;
            }
            let ghost =
                (30..50).any(|y| luminance(a.get(column as u32, y)) > luminance(b.get(column as u32, y)) + 0.05);
            if ghost {
                worst = worst.max(behind);
            }
        }
    }
    eprintln!("longest TAA trail: {worst} px");
    assert!(worst <= 2, "ghost trail of {worst} pixels behind the moving square");
}

#[test]
fn the_neighbourhood_clamp_drops_history_the_frame_no_longer_shows() {
    // Where an object was and no longer is, the remembered colour lies outside the current 3×3
    // neighbourhood and is clamped away at once (with the clamp disabled the test above measures a
    // 29-pixel trail, its whole window).
    use candela_systems::post::taa::resolve;
    let (w, h) = (40u32, 8u32);
    let mut history = Film::new(w, h);
    for y in 0..h {
        for x in 10..14 {
            history.pixels_mut()[(y * w + x) as usize] = Vec3::ONE; // Where the object was.
        }
    }
    let current = Film::new(w, h); // It has left.
    let motion = vec![glam::Vec2::ZERO; (w * h) as usize];
    let out = resolve(&current, &motion, &history, 20, 0.1);
    assert!(out.get(11, 4).x < 1e-6, "clamped to the empty neighbourhood: no ghost");
}
