//! Failure handling on the wgpu backend: a device lost mid-run moves the run to the CPU from
//! the next frame (said in the report), and frames are bit-identical run to run on one
//! adapter.

use candela_engine::assets::Assets;
use candela_engine::backend::{AdapterSummary, BackendKind, GpuContext, gpu};
use candela_engine::frame::PassId;
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::{GpuTextures, pool_bytes};
use candela_tests::gpu::{on_every_adapter, own_device, use_gpu};
use candela_tests::{On, engine, frame_on, render, scene, set_first_camera, trace_only};

#[test]
fn a_lost_device_moves_the_run_to_the_cpu_from_the_next_frame() {
    on_every_adapter("device loss", |shared| {
        // A device of its own: destroying the shared one would break the other tests.
        let own = own_device(shared, None);
        let mut e = engine(&scene("cornell_box.ron"));
        use_gpu(&mut e, &own);
        let first = e.run_frame();
        assert_eq!(first.pass(PassId::Raster).and_then(|p| p.backend), Some(BackendKind::Wgpu));
        let camera = e.cameras()[0];
        let before = e.frame(camera).expect("a film").clone();
        own.device.destroy();
        // The frame in flight when the device goes: the raster pass fails, says so, and the
        // film keeps its last picture.
        let lost = e.run_frame();
        let raster_errors: Vec<&String> = lost.errors.iter().filter(|m| m.starts_with("raster")).collect();
        let moved = lost.fallback.is_some();
        assert!(!raster_errors.is_empty() || moved, "{lost:?}");
        // Every frame after that runs on the CPU and draws the same picture the CPU draws.
        let after = e.run_frame();
        assert!(after.errors.is_empty(), "{:?}", after.errors);
        assert_eq!(after.pass(PassId::Raster).and_then(|p| p.backend), Some(BackendKind::Cpu));
        assert!(lost.fallback.is_some() || after.fallback.is_some(), "the move is reported once");
        let cpu = render(&mut engine(&scene("cornell_box.ron")));
        let film = e.frame(camera).expect("a film");
        assert_eq!(film.pixels(), cpu.pixels(), "the CPU frame after the loss");
        assert_eq!(before.width(), film.width());
    });
}

#[test]
fn the_same_adapter_gives_the_same_bits_run_to_run() {
    on_every_adapter("determinism", |gpu| {
        let frame = || {
            let mut e = engine(&scene("shadows_point.ron"));
            use_gpu(&mut e, gpu);
            frame_on(&mut e, BackendKind::Wgpu, &[PassId::Shadow, PassId::Raster]);
            let camera = e.cameras()[0];
            e.frame(camera).expect("a film").clone()
        };
        let (a, b) = (frame(), frame());
        assert!(a.pixels() == b.pixels(), "two runs on {} differ", gpu.summary);
    });
}

#[test]
fn an_msaa_count_the_adapter_lacks_is_an_error_or_under_auto_the_nearest_it_has() {
    on_every_adapter("msaa support", |shared| {
        let counts = shared.sample_counts(wgpu::TextureFormat::Rgba16Float);
        let Some(&missing) = [2u32, 8, 16].iter().find(|n| !counts.contains(n)) else {
            return println!("  every MSAA count is supported: nothing to refuse");
        };
        let scene = |e: &mut candela_engine::Engine| {
            let camera = e.cameras()[0];
            e.world_mut().get_mut::<candela_engine::components::Camera>(camera).expect("camera").msaa = missing;
        };
        let mut strict = engine(&scene_path());
        scene(&mut strict);
        use_gpu(&mut strict, shared);
        let report = strict.run_frame();
        assert!(report.errors.iter().any(|m| m.contains(&format!("MSAA {missing}"))), "{:?}", report.errors);
        // Under `auto` (a context that adapts), the nearest count the adapter has, reported.
        let adapter =
            gpu::adapters().into_iter().find(|a| AdapterSummary::of(a) == shared.summary).expect("the adapter");
        let mut adapting = GpuContext::new(adapter).expect("a device");
        adapting.adapts = true;
        let mut e = engine(&scene_path());
        scene(&mut e);
        use_gpu(&mut e, &std::sync::Arc::new(adapting));
        let report = e.run_frame();
        assert!(report.errors.is_empty(), "{:?}", report.errors);
        let raster = report.pass(PassId::Raster).expect("raster ran");
        assert!(raster.skipped_parts.iter().any(|p| p.what == format!("MSAA {missing}")), "{raster:?}");
    });
}

#[test]
fn auto_takes_a_hardware_gpu_or_else_the_cpu_with_a_note() {
    use candela_engine::backend::{Backend, BackendChoice};
    let chosen = Backend::choose(BackendChoice::Auto, 0).expect("auto always gives a backend");
    let hardware = gpu::adapters().iter().any(|a| candela_engine::backend::AdapterSummary::of(a).is_hardware());
    if hardware {
        assert_eq!(chosen.backend.kind(), BackendKind::Wgpu);
        assert!(chosen.backend.gpu().expect("a device").summary.is_hardware());
    } else {
        assert_eq!(chosen.backend.kind(), BackendKind::Cpu);
        assert!(chosen.note.expect("the fallback is said").contains("no hardware GPU"));
    }
}

fn scene_path() -> std::path::PathBuf {
    scene("cornell_box.ron")
}

/// The trace pass's device lost mid-run: the frame in flight fails and says so (its samples are
/// not added: the film keeps the count it had), and the run goes on on the CPU, accumulating
/// into the same film.
#[test]
fn a_lost_device_moves_the_trace_pass_to_the_cpu_and_keeps_the_film() {
    use candela_engine::frame::TraceOptions;
    use candela_engine::image::TraceFilm;
    on_every_adapter("trace device loss", |shared| {
        let own = own_device(shared, None);
        let on = On::Wgpu(&own);
        let mut e = on.place(engine(&scene("cornell_box.ron")));
        let options = TraceOptions { spp: 4, seed: 3, ..TraceOptions::default() };
        assert_eq!(on.trace(&mut e, 32, 32, options).spp, 4);
        let camera = e.cameras()[0];
        let spp = |e: &candela_engine::Engine| e.world().get::<TraceFilm>(camera).expect("a film").spp;
        own.device.destroy();
        let lost = e.run_frame();
        let trace_errors = lost.errors.iter().filter(|m| m.starts_with("trace")).count();
        assert!(trace_errors > 0 || lost.fallback.is_some(), "{lost:?}");
        if trace_errors > 0 {
            assert_eq!(spp(&e), 4, "the failed frame added no samples");
        }
        let after = e.run_frame();
        assert!(after.errors.is_empty(), "{:?}", after.errors);
        assert_eq!(after.pass(PassId::Trace).and_then(|p| p.backend), Some(BackendKind::Cpu));
        let film = e.world().get::<TraceFilm>(camera).expect("a film");
        assert!(film.spp == 8 || film.spp == 12, "the CPU's samples join the GPU's: {}", film.spp);
        // Lit and finite: the Cornell box's mean is about 0.24 (`trace.rs`); a film of lost or
        // zeroed samples would be 0 or not finite.
        assert!(film.mean().all_finite() && film.mean().mean().x > 0.01);
    });
}

/// Work over the device's limits is refused before allocation with the figure, never a
/// validation panic: on a device limited to 1024-texel sides and 64 KiB storage buffers, a
/// 2048-wide frame names its size and the limit, a traced scene whose BVH needs more than
/// 64 KiB names the buffer and the limit, and a texture pool over its four bindings names its
/// size and theirs.
#[test]
fn work_over_the_device_limits_is_refused_with_the_figures() {
    use candela_engine::frame::TraceOptions;
    on_every_adapter("limits", |shared| {
        let limits = wgpu::Limits {
            max_texture_dimension_2d: 1024,
            max_storage_buffer_binding_size: 1 << 16,
            ..shared.adapter.limits()
        };
        let small = own_device(shared, Some(limits));
        let mut wide = On::Wgpu(&small).place(engine(&scene("cornell_box.ron")));
        set_first_camera(&mut wide, |c| c.width = 2048);
        let report = wide.run_frame();
        let message = report.errors.join("\n");
        assert!(message.contains("2048×256") && message.contains("1024"), "{message}");

        let mut bunny = On::Wgpu(&small).place(engine(&scene("bunny.ron")));
        trace_only(&mut bunny, 16, 16, TraceOptions { spp: 1, ..TraceOptions::default() });
        let report = bunny.run_frame();
        let message = report.errors.join("\n");
        assert!(message.contains("the traced scene's") && message.contains("65536 bytes"), "{message}");

        let textured = engine(&scene("textured.ron"));
        let textures = textured.world().resource::<Assets<Texture>>();
        let refused = GpuTextures::default().sync(&small, textures).expect_err("over four bindings of 64 KiB");
        assert!(refused.to_string().contains("4 bindings of 0.06 MiB hold 0.25 MiB"), "{refused}");
    });
}

/// A texture pool larger than one binding is split across several: on a device whose bindings
/// hold a third of `textured.ron`'s pool, the pool takes two or three parts of the largest power
/// of two words that fit, each a buffer of its own, whose contents are the pool's words; and
/// the scene's raster frame there (a pipeline that picks each word's part) is the unlimited
/// device's (one part), bit for bit. (The tracer reads the pool with the same `texture_word`,
/// which `the_wgsl_filters_match_the_rust_ones` runs split in a compute shader; a traced frame
/// here would compile the tracer once more, minutes on llvmpipe without a shader cache.)
#[test]
fn a_texture_pool_over_one_binding_is_split_across_several() {
    on_every_adapter("texture pool parts", |shared| {
        let textured = engine(&scene("textured.ron"));
        let textures = textured.world().resource::<Assets<Texture>>();
        let (words, _) = pool_bytes(textures);
        let part = (words.len() as u64 / 3).next_power_of_two();
        let limits = wgpu::Limits { max_storage_buffer_binding_size: part, ..shared.adapter.limits() };
        let small = own_device(shared, Some(limits));
        let mut pool = GpuTextures::default();
        assert_eq!(pool.sync(&small, textures).expect("the pool fits four parts"), words.len() as u64);
        let (parts, _) = pool.current().expect("synced");
        assert_eq!(4u64 << parts.part_shift, part, "parts of the largest power of two that fits");
        let used = words.len().div_ceil(part as usize);
        assert!((2..=4).contains(&used), "{used} parts");
        let mut read = Vec::new();
        for buffer in &parts.parts[..used] {
            read.extend(small.copy_and_read(buffer).expect("the part reads back"));
        }
        let expected: Vec<u32> =
            words.0.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        assert_eq!(&read[..expected.len()], &expected[..], "the parts hold the pool's words in order");

        let frames = |gpu: &std::sync::Arc<GpuContext>| {
            let mut e = engine(&scene("textured.ron"));
            // Shadow maps that fit the small bindings too.
            let lights = candela_systems::shadow::ShadowLights::find(e.world_mut());
            lights.apply(e.world_mut(), Some((Some(64), None)));
            set_first_camera(&mut e, |c| (c.width, c.height) = (48, 36));
            use_gpu(&mut e, gpu);
            frame_on(&mut e, BackendKind::Wgpu, &[PassId::Raster]);
            let camera = e.cameras()[0];
            e.frame(camera).expect("a film").clone()
        };
        assert!(frames(&small).pixels() == frames(shared).pixels(), "the raster frame differs with a split pool");
    });
}
