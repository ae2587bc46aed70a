//! `candela bench shadows SCENE`: what shadow quality costs. For every shadow-map resolution and
//! filter, the raster frame's time (shadow pass + raster pass, median of warm runs, the maps
//! rendered every frame as in a scene whose lights or casters move) and its error (mean FLIP,
//! RMSE) against the traced `direct` reference, rendered once.
//!
//! Every light with shadows gets the resolution and filter under test (`shadow::ShadowLights`,
//! which also says what size PCSS assumes for lights the scene gives none).

use std::path::PathBuf;

use candela_engine::components::{Camera, Integrator, ShadowFilter};
use candela_engine::frame::{PassId, RenderMode, TraceOptions};
use candela_engine::image::{flip, rmse};
use candela_engine::shadow::ShadowMaps;

use crate::error::Error;
use crate::shadow::ShadowLights;
use crate::trace::trace_frame;

#[derive(Clone, Debug)]
pub struct ShadowBench {
    pub scene: PathBuf,
    /// Samples per pixel of the traced reference.
    pub spp: u32,
    pub resolutions: Vec<u32>,
    pub filters: Vec<ShadowFilter>,
    /// Timed frames per setting (after one warm-up frame); the median is reported.
    pub runs: usize,
    pub threads: usize,
    /// Where the passes run (`None`: the scene's `backend:` setting).
    pub backend: Option<candela_engine::backend::BackendChoice>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ShadowBenchRow {
    pub resolution: u32,
    pub filter: String,
    pub shadow_ms: f64,
    pub raster_ms: f64,
    pub frame_ms: f64,
    pub flip: f32,
    pub rmse: f32,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ShadowBenchResult {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub reference_spp: u32,
    pub threads: usize,
    /// The backend that drew the frames (`cpu`, or `wgpu` and the adapter).
    pub backend: String,
    /// The same frame with shadows off, for scale.
    pub unshadowed: ShadowBenchRow,
    pub rows: Vec<ShadowBenchRow>,
}

/// A filter's name as the RON scene and the CLI write it.
pub fn filter_label(filter: &ShadowFilter) -> String {
    match *filter {
        ShadowFilter::Hard => "Hard".into(),
        ShadowFilter::Pcf { taps, radius } => format!("Pcf {taps} r{radius}"),
        ShadowFilter::Pcss { taps, .. } => format!("Pcss {taps}"),
    }
}

pub fn run_shadow_bench(config: &ShadowBench) -> Result<ShadowBenchResult, Error> {
    let crate::SceneCamera { mut engine, camera } =
        crate::engine_and_first_camera(&config.scene, config.threads, config.backend)?;
    let (width, height, exposure, tonemap) = {
        let c = engine.world().get::<Camera>(camera).expect("camera");
        (c.width, c.height, c.exposure, c.tonemap)
    };
    let options = TraceOptions { spp: config.spp, integrator: Integrator::Direct, ..TraceOptions::default() };
    let reference = trace_frame(&mut engine, camera, options)?.film;
    engine.world_mut().insert_resource(RenderMode::default());
    // Time every frame's shadow maps, as in a scene whose lights or casters move.
    engine.world_mut().resource_mut::<ShadowMaps>().reuse = false;

    let original = ShadowLights::find(engine.world_mut());
    if original.0.is_empty() {
        return Err(Error::Invalid(format!("{}: no light has shadows: true", config.scene.display())));
    }
    let measure = |engine: &mut candela_engine::Engine, resolution: u32, filter: String| {
        engine.run_frame(); // Warm: allocations, caches.
        let mut shadow_ms = Vec::new();
        let mut raster_ms = Vec::new();
        for _ in 0..config.runs.max(1) {
            let report = engine.run_frame();
            shadow_ms.push(report.pass(PassId::Shadow).and_then(|p| p.ms).unwrap_or(0.0));
            raster_ms.push(report.pass(PassId::Raster).and_then(|p| p.ms).unwrap_or(0.0));
        }
        let film = engine.frame(camera).expect("raster film");
        let (shadow_ms, raster_ms) = (super::median(&mut shadow_ms), super::median(&mut raster_ms));
        ShadowBenchRow {
            resolution,
            filter,
            shadow_ms,
            raster_ms,
            frame_ms: shadow_ms + raster_ms,
            flip: flip(&reference, film, exposure, tonemap).mean,
            rmse: rmse(&reference, film),
        }
    };

    original.apply(engine.world_mut(), None);
    let unshadowed = measure(&mut engine, 0, "off".into());
    let mut rows = Vec::new();
    for &resolution in &config.resolutions {
        for filter in &config.filters {
            original.apply(engine.world_mut(), Some((Some(resolution), Some(*filter))));
            rows.push(measure(&mut engine, resolution, filter_label(filter)));
        }
    }
    Ok(ShadowBenchResult {
        scene: super::display_name(&config.scene),
        width,
        height,
        reference_spp: config.spp,
        threads: engine.world().resource::<candela_engine::backend::Backend>().threads(),
        backend: engine.backend().to_string(),
        unshadowed,
        rows,
    })
}
