//! What the user asked a frame to compute, as the passes read it: raster frames, traced frames
//! or both (`RenderMode`), and how traced frames are traced (`TraceOptions`, `BvhBuild`). The
//! raster, shadow and post passes read the mode to know whether to run; the tracer reads its
//! options. Written by the caller (CLI, compare, sweep, tests), never by a pass.

use bevy_ecs::resource::Resource;

use crate::components::Integrator;
use crate::sampling::SamplerKind;

/// Raster frames, traced frames, or both. Without this resource (or with the default) only
/// raster frames are drawn, plus traced references for cameras with a `Reference` component.
#[derive(Resource, Debug, Clone, Copy, PartialEq)]
pub struct RenderMode {
    pub raster: bool,
    pub trace: Option<TraceOptions>,
}

impl Default for RenderMode {
    fn default() -> Self {
        RenderMode { raster: true, trace: None }
    }
}

impl RenderMode {
    /// Whether this mode draws raster frames (false for `--mode trace`).
    pub fn rasterizes(mode: Option<&RenderMode>) -> bool {
        mode.is_none_or(|m| m.raster)
    }
}

/// What the trace pass computes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TraceOptions {
    /// Samples per pixel per frame.
    pub spp: u32,
    /// Longest path in segments, as in Mitsuba 3: −1 unbounded, 1 only emitters seen
    /// directly, 2 direct lighting, …
    pub max_depth: i32,
    pub integrator: Integrator,
    pub sampler: SamplerKind,
    pub seed: u64,
    /// Path depth from which Russian roulette may end paths.
    pub rr_depth: u32,
}

impl Default for TraceOptions {
    fn default() -> Self {
        TraceOptions {
            spp: 16,
            max_depth: -1,
            integrator: Integrator::Path,
            sampler: SamplerKind::Independent,
            seed: 0,
            rr_depth: 5,
        }
    }
}

impl TraceOptions {
    /// Whether a path of `segments` segments may contribute.
    pub fn allows(&self, segments: u32) -> bool {
        self.max_depth < 0 || segments as i64 <= self.max_depth as i64
    }
}

/// How the tracer's BVHs are built (the `bvh` quality knob).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BvhBuild {
    /// Binned surface-area heuristic.
    #[default]
    Sah,
    /// Split at the centroid median of the longest axis.
    Median,
    /// No acceleration: leaves in input order under nodes whose boxes are all the whole mesh's,
    /// so every ray tests every primitive through the same traversal code (the sweep's
    /// `bvh=none`, for timing).
    BruteForce,
}
