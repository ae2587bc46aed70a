//! `candela bench`: fixed workloads whose numbers compare with other renderers run the same way
//! on the same machine. Speed is measured here, never asserted in tests.

mod load;
mod raster;
mod ray_export;
mod rays;
mod shadow;
mod trace;

use std::path::Path;

pub use load::{LoadBench, LoadBenchResult, run_load_bench};
pub use raster::{BenchCamera, RasterBench, RasterBenchResult, bench_camera, run_raster_bench};
pub use rays::{RaysBench, RaysBenchResult, run_rays_bench};
pub use shadow::{ShadowBench, ShadowBenchResult, ShadowBenchRow, filter_label, run_shadow_bench};
pub use trace::{TraceBench, TraceBenchResult, run_trace_bench};

/// The median of timings (sorts them).
pub(crate) fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn display_name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| path.display().to_string())
}
