//! What holds over many frames and far from the origin on wgpu, against the CPU: a static
//! scene's traced film accumulates over frames as one render with the sum of their samples;
//! TAA resolves end to end (raster, motion vectors, history, post all on the GPU) to the
//! CPU's frame; a scene 10⁷ m from the origin gives the frame it gives at the origin.

use bevy_ecs::prelude::*;
use candela_engine::backend::BackendKind;
use candela_engine::components::{AntiAliasing, Camera, Transform};
use candela_engine::frame::{PassId, TraceOptions};
use candela_engine::image::{Film, TraceFilm, flip};
use candela_tests::gpu::on_every_adapter;
use candela_tests::hard::{hard, relative_rmse};
use candela_tests::{On, engine, frame_on, scene, set_first_camera};
use glam::DVec3;

/// Two GPU frames of 64 spp on a static scene are one render of 128: the second frame continues
/// the first one's sample streams (sample indices 64…127 of the same seed), so the film equals
/// the one-frame render of 128 spp with that seed — to rounding, as the GPU sums batches of 16
/// samples in f32 either way (bound 1e-6 relative per pixel; measured: identical). So frames
/// 1 + 2 are one render with the sum in distribution too, and the CPU-against-GPU equality of
/// a one-frame render (`trace.rs`) carries over. A second frame that restarted the film, or
/// repeated the first frame's samples, is off by the whole noise.
#[test]
fn gpu_frames_accumulate_into_one_render_with_the_sum_of_their_samples() {
    on_every_adapter("trace accumulation", |gpu| {
        let on = On::Wgpu(gpu);
        // The film after `frames` frames of `spp` each (a static scene accumulates).
        let film_after = |name: &str, spp: u32, frames: usize| -> TraceFilm {
            let mut e = on.place(engine(&scene(name)));
            let options = TraceOptions { spp, seed: 9, ..TraceOptions::default() };
            let mut film = on.trace(&mut e, 32, 32, options);
            for _ in 1..frames {
                film = on.trace(&mut e, 32, 32, options);
            }
            film
        };
        for name in ["cornell_box.ron", "cornell_spheres.ron"] {
            let (two, one) = (film_after(name, 64, 2), film_after(name, 128, 1));
            assert_eq!(two.spp, 128, "{name}: 2 × 64 samples");
            let worst = two
                .mean()
                .pixels()
                .iter()
                .zip(one.mean().pixels())
                .map(|(a, b)| (*a - *b).abs().max_element() / b.max_element().max(1e-6))
                .fold(0.0f32, f32::max);
            println!("  {name}: 2 × 64 spp against 1 × 128 spp, worst pixel {worst:.1e} relative");
            assert!(worst <= 1e-6, "{name} on {}: frames 1 + 2 differ from one render by {worst}", gpu.summary);
        }
    });
}

/// TAA end to end: 8 frames of `aa_edges.ron` with the camera stepping sideways, on the GPU and
/// on the CPU, give the same resolved frame. A history that is not reprojected (the camera
/// moves 0.4 px a frame) or not clamped smears every edge, FLIP 0.05 or more.
#[test]
fn taa_on_the_gpu_resolves_to_the_cpus_frame() {
    let run = |on: On| -> (Film, Camera) {
        let mut e = on.place(engine(&scene("aa_edges.ron")));
        set_first_camera(&mut e, |c| c.aa = AntiAliasing::Taa { blend: 0.1 });
        let camera = e.cameras()[0];
        for _ in 0..8 {
            frame_on(&mut e, on.backend(), &[PassId::Raster, PassId::Post]);
            e.world_mut().get_mut::<Transform>(camera).unwrap().translation.x += 0.004;
        }
        frame_on(&mut e, on.backend(), &[PassId::Raster, PassId::Post]);
        let lens = e.world().get::<Camera>(camera).unwrap().clone();
        (e.frame(camera).expect("a film").clone(), lens)
    };
    let (cpu, lens) = run(On::Cpu);
    on_every_adapter("taa end to end", |gpu| {
        let (ours, _) = run(On::Wgpu(gpu));
        let f = flip(&cpu, &ours, lens.exposure, lens.tonemap).mean;
        println!("  mean FLIP {f:.2e} against the CPU's TAA frame");
        // 4e-4: 3× the measured 1.24e-4 on llvmpipe GL, whose frames go through
        // Rgba16Float (`parity.rs`; lavapipe: 0, identical frames; Mesa 22.3.6).
        assert!(f <= 4e-4, "on {}: mean FLIP {f}", gpu.summary);
    });
}

/// `far_from_origin.ron` on the GPU, at the origin and at 10⁷ m on every axis, gives the same
/// raster frame: the GPU passes too see only camera-relative f32 positions. Bound: relative RMSE
/// 5e-3, the CPU's bound for this scene with the sun's cascades on (`hard_placement.rs`: their
/// texel grid is the world's, so moving the scene shifts its shadow edges by < 1 texel). With
/// f32 world positions on the GPU the comb's teeth, 1 mm apart at 10⁷, would fall on one
/// another: RMSE of order 1.
#[test]
fn far_from_the_origin_the_gpu_gives_the_frame_of_the_origin() {
    const FAR: f64 = 1e7;
    let at = |site: f64, gpu: &std::sync::Arc<candela_engine::backend::GpuContext>| -> Film {
        let mut e = engine(&hard("far_from_origin.ron"));
        let world = e.world_mut();
        let mut roots = world.query_filtered::<&mut Transform, Without<candela_engine::components::ChildOf>>();
        for mut t in roots.iter_mut(world) {
            t.translation += DVec3::splat(site - FAR);
        }
        let mut e = On::Wgpu(gpu).place(e);
        frame_on(&mut e, BackendKind::Wgpu, &[PassId::Shadow, PassId::Raster]);
        let camera = e.cameras()[0];
        e.frame(camera).expect("a film").clone()
    };
    on_every_adapter("far from origin", |gpu| {
        let (origin, far) = (at(0.0, gpu), at(FAR, gpu));
        let error = relative_rmse(&origin, &far);
        println!("  relative RMSE {error:.2e} between the origin and 10⁷ m");
        assert!(error <= 5e-3, "on {}: relative RMSE {error}", gpu.summary);
    });
}
