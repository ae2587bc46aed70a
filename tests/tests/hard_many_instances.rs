//! ≥ 10⁷ triangles through instancing (`scenes/hard/many_instances.ron`: twelve entities sharing
//! one 871k-triangle mesh) render in both passes within the machine's memory. A file of its
//! own, so that the process's peak memory is this test's alone.

use std::time::Instant;

use candela_engine::components::Integrator;
use candela_engine::frame::PassId;
use candela_tests::engine;
use candela_tests::hard::{hard, raster_frame, traced_frame};

/// The process's peak resident memory (Linux's VmHWM), in MiB.
fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    Some(line.split_whitespace().nth(1)?.parse::<f64>().ok()? / 1024.0)
}

/// Bound on peak memory: 2 GiB, a twelfth of the machine's 24. What the scene needs: the shared
/// mesh (~30 MB) and its BVH (~60 MB) once, and the rasterizer's per-instance vertex outputs
/// (12 × 435k vertices × ~60 B ≈ 0.3 GB). A per-instance copy of the mesh or its BVH, or a
/// per-triangle buffer that grows with the instances, would pass it.
#[test]
fn ten_million_instanced_triangles_render_in_both_passes_within_memory() {
    let start = Instant::now();
    let mut e = engine(&hard("many_instances.ron"));
    let loaded = start.elapsed().as_secs_f64();
    let raster = raster_frame(&mut e);
    let report = e.run_frame();
    let triangles = report.pass(PassId::Raster).unwrap().counts["triangles"];
    let raster_ms = report.pass(PassId::Raster).unwrap().ms.unwrap();
    let traced_start = Instant::now();
    let traced = traced_frame(&mut e, Integrator::Path, 4);
    let traced_s = traced_start.elapsed().as_secs_f64();
    let peak = peak_mib();
    eprintln!(
        "{triangles} triangles: load {loaded:.1} s, raster {raster_ms:.0} ms/frame, traced frame (BVH build + 4 spp) \
         {traced_s:.1} s, peak {peak:?} MiB"
    );
    assert!(triangles >= 10_000_000, "{triangles} triangles submitted");
    assert!(raster.all_finite() && traced.all_finite());
    assert!(raster.mean().x > 0.01 && traced.mean().x > 0.01, "the dragons are lit");
    if let Some(peak) = peak {
        assert!(peak < 2048.0, "peak memory {peak:.0} MiB");
    }
}
