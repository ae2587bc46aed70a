//! FXAA and TAA on wgpu against their CPU twins, on the same films: a frame of aliased edges,
//! and for TAA that frame resolved against a shifted history with motion vectors.

use candela_engine::components::Tonemap;
use candela_engine::image::Film;
use candela_systems::post::Filters;
use candela_systems::post::gpu::GpuPost;
use candela_systems::post::{fxaa, taa};
use candela_tests::gpu::on_every_adapter;
use glam::Vec2;

/// The share of pixels that differ by more than 1e-4 (relative), and the largest difference.
fn differences(a: &Film, b: &Film) -> (f64, f32) {
    let mut differ = 0;
    let mut worst = 0f32;
    for (p, q) in a.pixels().iter().zip(b.pixels()) {
        let d = (*p - *q).abs().max_element() / p.max_element().max(1e-3);
        worst = worst.max(d);
        if d > 1e-4 {
            differ += 1;
        }
    }
    (differ as f64 / a.pixels().len() as f64, worst)
}

#[test]
fn gpu_fxaa_and_taa_match_the_cpu() {
    // Aliased slanted edges between bright and dark regions, over a gradient.
    let (w, h) = (160usize, 96usize);
    let mut film = Film::new(w as u32, h as u32);
    for y in 0..h {
        for x in 0..w {
            let (fx, fy) = (x as f32, y as f32);
            let inside = fy > 20.0 + 0.3 * fx || (fx - 100.0).powi(2) + (fy - 40.0).powi(2) < 400.0;
            let base = glam::Vec3::new(fx / w as f32, fy / h as f32, 0.3);
            film.pixels_mut()[y * w + x] = if inside { base * 4.0 } else { base * 0.05 };
        }
    }
    // A history one pixel to the left, and motion vectors that say so (some point off-screen).
    let mut history = Film::new(film.width(), film.height());
    for y in 0..h {
        for x in 0..w {
            history.pixels_mut()[y * w + x] = film.pixels()[y * w + x.saturating_sub(1)] * 0.9;
        }
    }
    let motion: Vec<Vec2> = (0..w * h).map(|i| Vec2::new(if i % 7 == 0 { 1e4 } else { 1.0 }, 0.25)).collect();
    let cpu_fxaa = fxaa::fxaa(&film, 0.5, Tonemap::Aces);
    let cpu_taa = taa::resolve(&film, &motion, &history, 3, 0.1);
    // Both filters change the frame (else agreeing would prove nothing).
    assert!(differences(&film, &cpu_fxaa).0 > 1e-3 && differences(&film, &cpu_taa).0 > 0.1);
    on_every_adapter("post", |gpu| {
        let post = GpuPost::new(gpu.clone()).expect("the post pipelines");
        let (share, worst) = differences(&cpu_fxaa, &post.fxaa(&film, 0.5, Tonemap::Aces).expect("fxaa"));
        println!("fxaa on {}: {share:.1e} of pixels differ, worst {worst:.1e}", gpu.summary);
        // Luma goes through WGSL's pow and exp2 (a few ULP): a pixel whose contrast sits on a
        // threshold may take the other branch. At most 1 pixel in 1000.
        assert!(share <= 1e-3, "fxaa: {share} of the pixels differ (worst {worst})");
        let (share, worst) = differences(&cpu_taa, &post.taa(&film, &motion, &history, 3, 0.1).expect("taa"));
        println!("taa on {}: {share:.1e} of pixels differ, worst {worst:.1e}", gpu.summary);
        // Bilinear weights and one blend: the same arithmetic, equal to rounding.
        assert!(worst <= 1e-5, "taa: pixels differ by {worst}");
    });
}
