//! Failure handling on the wgpu backend: a device lost mid-run moves the run to the CPU from
//! the next frame (said in the report), and frames are bit-identical run to run on one
//! adapter.

use candela_engine::backend::{BackendKind, GpuContext, gpu};
use candela_engine::frame::PassId;
use candela_tests::gpu::{on_every_adapter, use_gpu};
use candela_tests::{engine, frame_on, render, scene};

#[test]
fn a_lost_device_moves_the_run_to_the_cpu_from_the_next_frame() {
    on_every_adapter("device loss", |shared| {
        // A device of its own: destroying the shared one would break the other tests.
        let adapter = gpu::adapters()
            .into_iter()
            .find(|a| a.get_info().backend.to_str() == shared.summary.api)
            .expect("the same adapter");
        let own = std::sync::Arc::new(GpuContext::new(adapter).expect("a second device"));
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
        let adapter = gpu::adapters()
            .into_iter()
            .find(|a| a.get_info().backend.to_str() == shared.summary.api)
            .expect("the same adapter");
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
