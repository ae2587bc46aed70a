//! `candela bench trace SCENE --spp N [--runs R]`: path-traced samples per second on a scene file
//! (a frame of N spp at the scene's resolution after a warm-up frame of 1 spp that builds the
//! BVHs; with R runs, the fastest of R such frames).

use std::path::PathBuf;

use candela_engine::components::Camera;
use candela_engine::frame::{PassId, RenderMode, TraceOptions};

use crate::error::Error;

#[derive(Clone, Debug)]
pub struct TraceBench {
    pub scene: PathBuf,
    pub spp: u32,
    pub threads: usize,
    /// Where the passes run (`None`: the scene's `backend:` setting).
    pub backend: Option<candela_engine::backend::BackendChoice>,
    /// Timed frames; the fastest is reported (0 counts as 1).
    pub runs: usize,
    /// Trace the scene with its materials' textures removed.
    pub untextured: bool,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct TraceBenchResult {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub threads: usize,
    /// Where the trace pass ran (the backend, with its adapter).
    pub backend: String,
    pub runs: usize,
    pub prepare_ms: f64,
    pub trace_ms: f64,
    pub samples_per_s: f64,
}

pub fn run_trace_bench(config: &TraceBench) -> Result<TraceBenchResult, Error> {
    let crate::SceneCamera { mut engine, camera } =
        crate::engine_and_first_camera(&config.scene, config.threads, config.backend)?;
    if config.untextured {
        candela_engine::material::strip_textures(
            &mut engine
                .world_mut()
                .resource_mut::<candela_engine::assets::Assets<candela_engine::material::Material>>(),
        );
    }
    let (width, height) = {
        let c = engine.world().get::<Camera>(camera).expect("camera");
        (c.width, c.height)
    };
    let warm = TraceOptions { spp: 1, ..TraceOptions::default() };
    engine.world_mut().insert_resource(RenderMode { raster: false, trace: Some(warm) });
    let first = engine.run_frame();
    Error::from_report(&first)?;
    let prepare_ms = first.pass(PassId::Prepare).and_then(|p| p.ms).unwrap_or(0.0);
    // New options reset the film, so the first timed frame traces exactly `spp` samples; each
    // further frame of the static scene adds `spp` more to the same film, the same work.
    engine
        .world_mut()
        .insert_resource(RenderMode { raster: false, trace: Some(TraceOptions { spp: config.spp, ..warm }) });
    let runs = config.runs.max(1);
    let mut trace_ms = f64::INFINITY;
    for _ in 0..runs {
        let report = engine.run_frame();
        Error::from_report(&report)?;
        trace_ms =
            trace_ms.min(report.pass(PassId::Trace).and_then(|p| p.ms).ok_or(Error::PassDidNotRun(PassId::Trace))?);
    }
    Ok(TraceBenchResult {
        scene: super::display_name(&config.scene),
        width,
        height,
        spp: config.spp,
        threads: engine.world().resource::<candela_engine::backend::Backend>().threads(),
        backend: engine.world().resource::<candela_engine::backend::Backend>().to_string(),
        runs,
        prepare_ms,
        trace_ms,
        samples_per_s: (width as f64 * height as f64 * config.spp as f64) / (trace_ms * 1e-3),
    })
}
