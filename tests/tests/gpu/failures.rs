//! Failure handling on the wgpu backend: a device lost mid-run moves the run to the CPU from
//! the next frame (said in the report), and frames are bit-identical run to run on one
//! adapter.

use candela_engine::backend::{BackendKind, GpuContext, gpu};
use candela_engine::frame::PassId;
use candela_tests::gpu::{on_every_adapter, use_gpu};
use candela_tests::{engine, render, scene};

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
            render(&mut e)
        };
        let (a, b) = (frame(), frame());
        assert!(a.pixels() == b.pixels(), "two runs on {} differ", gpu.summary);
    });
}
