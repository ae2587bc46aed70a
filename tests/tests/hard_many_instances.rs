//! ≥ 10⁷ triangles through instancing (`scenes/hard/many_instances.ron`: thirty-two entities
//! sharing one generated 327,680-triangle mesh) render in both passes within the memory the
//! engine estimates for them. A file of its own, so that the process's peak memory is this
//! test's alone.

use std::time::Instant;

use candela_engine::components::Integrator;
use candela_engine::frame::{PassId, RenderMode, TraceOptions};
use candela_systems::memory::MemoryEstimate;
use candela_tests::engine;
use candela_tests::hard::{hard, raster_frame, traced_frame};

/// A figure of this process from Linux's `/proc/self/status` (`VmRSS`, `VmHWM`), in MiB. On
/// Linux a missing figure fails the test (the bound must be checked where it can be); elsewhere
/// there is none to read.
fn status_mib(field: &str) -> Option<f64> {
    let read = || -> Option<f64> {
        let status = std::fs::read_to_string("/proc/self/status").ok()?;
        let line = status.lines().find(|l| l.starts_with(field))?;
        Some(line.split_whitespace().nth(1)?.parse::<f64>().ok()? / 1024.0)
    };
    let figure = read();
    assert!(figure.is_some() || !cfg!(target_os = "linux"), "{field} cannot be read from /proc/self/status");
    figure
}

/// The memory the render adds to the loaded scene is at most what `MemoryEstimate` says (its
/// figures are upper estimates: `systems/src/memory.rs`), and near what was measured.
///
/// Measured (2 threads, test build): the scene loads at 18 MiB resident; the raster and traced
/// frames add 513 MiB at peak against an estimate of 1367 MiB (the rasterizer's vertices and
/// triangles 1320 MiB, the one BVH 30 MiB). Bound on the added memory: 800 MiB, about 1.5× the
/// measurement: a copy of the mesh (10 MiB) or of its BVH (30 MiB) per instance adds 310 or
/// 930 MiB and breaks it.
#[test]
fn ten_million_instanced_triangles_render_in_both_passes_within_the_estimated_memory() {
    let start = Instant::now();
    let mut e = engine(&hard("many_instances.ron"));
    // The rasterizer's buffers are per thread: the bound is for the machine's 2.
    e.set_threads(2).expect("a pool of 2");
    let loaded = start.elapsed().as_secs_f64();
    let trace = TraceOptions { spp: 4, integrator: Integrator::Path, seed: 7, ..TraceOptions::default() };
    e.world_mut().insert_resource(RenderMode { raster: true, trace: Some(trace) });
    let estimate = MemoryEstimate::of(e.world_mut());
    let estimate_mib = estimate.total() as f64 / (1u64 << 20) as f64;
    let resident = status_mib("VmRSS:");

    let raster = raster_frame(&mut e);
    let report = e.run_frame();
    let triangles = report.pass(PassId::Raster).unwrap().counts["triangles"];
    let raster_ms = report.pass(PassId::Raster).unwrap().ms.unwrap();
    let traced_start = Instant::now();
    let traced = traced_frame(&mut e, Integrator::Path, 4);
    let traced_s = traced_start.elapsed().as_secs_f64();
    let peak = status_mib("VmHWM:");
    eprintln!(
        "{triangles} triangles: load {loaded:.1} s, raster {raster_ms:.0} ms/frame, traced frame (BVH build + 4 spp) \
         {traced_s:.1} s; resident after load {resident:?} MiB, peak {peak:?} MiB, estimate {estimate_mib:.0} MiB"
    );
    for item in &estimate.items {
        eprintln!("  {:>8.1} MiB  {}", item.bytes as f64 / (1u64 << 20) as f64, item.what);
    }
    assert!(triangles >= 10_000_000, "{triangles} triangles submitted");
    assert!(raster.all_finite() && traced.all_finite());
    assert!(raster.mean().x > 0.01 && traced.mean().x > 0.01, "the spheres are lit");
    if let (Some(resident), Some(peak)) = (resident, peak) {
        let added = peak - resident;
        assert!(added <= estimate_mib, "the render added {added:.0} MiB, over the estimate of {estimate_mib:.0} MiB");
        assert!(added <= 800.0, "the render added {added:.0} MiB (measured 513 MiB)");
    }
}
