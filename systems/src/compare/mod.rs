//! `candela compare`: a camera's raster frame against its traced reference — images, a FLIP
//! heatmap, a difference image, every metric, and a self-contained HTML page to look at them.
//!
//! Files written into the output folder:
//!
//! | file | what |
//! |---|---|
//! | `raster.exr`, `raster.png` | the raster frame (linear; displayed with the camera's exposure and tonemap) |
//! | `traced.exr`, `traced.png` | the traced reference |
//! | `flip.png` | per-pixel FLIP error, FLIP's magma colour map (black 0 … yellow 1) |
//! | `diff.png` | \|raster − traced\| of the displayed images, ×4 so small differences show |
//! | `metrics.json` | `Metrics` (RMSE, relMSE, PSNR, SSIM, mean/p95/max FLIP) and both frames' times |
//! | `report.html` | the metrics table and a slider/toggle between raster, traced, FLIP and difference; images inline |

mod report;

use std::path::{Path, PathBuf};

use candela_engine::components::{Camera, Tonemap};
use candela_engine::frame::{PassId, RenderMode, TraceOptions};
use candela_engine::image::{
    Comparison, Film, Metrics, TraceFilm, compare_with_flip, display_srgb8, flip_heatmap, write_exr, write_png,
    write_rgb8_png,
};

use crate::error::Error;

#[derive(Clone, Debug)]
pub struct CompareConfig {
    pub scene: PathBuf,
    pub trace: TraceOptions,
    pub out: PathBuf,
    pub threads: usize,
    /// Where the passes run (`None`: the scene's `backend:` setting).
    pub backend: Option<candela_engine::backend::BackendChoice>,
}

/// What a comparison measured.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CompareResult {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub integrator: String,
    pub metrics: Metrics,
    /// Shadow + raster + post passes.
    pub raster_ms: f64,
    /// Prepare + trace passes.
    pub traced_ms: f64,
}

pub fn run_compare(config: &CompareConfig) -> Result<CompareResult, Error> {
    let crate::SceneCamera { mut engine, camera } =
        crate::engine_and_first_camera(&config.scene, config.threads, config.backend)?;
    let (exposure, tonemap) = {
        let c = engine.world().get::<Camera>(camera).expect("camera");
        (c.exposure, c.tonemap)
    };
    engine.world_mut().insert_resource(RenderMode { raster: true, trace: Some(config.trace) });
    let report = engine.run_frame();
    Error::from_report(&report)?;
    let raster = engine.frame(camera).ok_or(Error::PassDidNotRun(PassId::Raster))?.clone();
    let traced = engine.world().get::<TraceFilm>(camera).ok_or(Error::PassDidNotRun(PassId::Trace))?.mean();
    let Comparison { metrics, flip } = compare_with_flip(&traced, &raster, exposure, tonemap);
    let result = CompareResult {
        scene: config.scene.display().to_string(),
        width: raster.width(),
        height: raster.height(),
        spp: config.trace.spp,
        integrator: format!("{:?}", config.trace.integrator).to_lowercase(),
        metrics,
        raster_ms: report.ms_of(&PassId::RASTER_FRAME),
        traced_ms: report.ms_of(&PassId::TRACED_FRAME),
    };
    write_outputs(&config.out, &raster, &traced, &flip, &result, exposure, tonemap)?;
    Ok(result)
}

fn write_outputs(
    dir: &Path,
    raster: &Film,
    traced: &Film,
    flip: &candela_engine::image::FlipError,
    result: &CompareResult,
    exposure: f32,
    tonemap: Tonemap,
) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(Error::io(dir))?;
    let (w, h) = (raster.width(), raster.height());
    write_exr(raster, &dir.join("raster.exr"))?;
    write_png(raster, &dir.join("raster.png"), exposure, tonemap)?;
    write_exr(traced, &dir.join("traced.exr"))?;
    write_png(traced, &dir.join("traced.png"), exposure, tonemap)?;
    let heatmap = flip_heatmap(flip);
    write_rgb8_png(&heatmap, w, h, &dir.join("flip.png"))?;
    let (a, b) = (display_srgb8(raster, exposure, tonemap), display_srgb8(traced, exposure, tonemap));
    let diff: Vec<u8> = a.iter().zip(&b).map(|(x, y)| (x.abs_diff(*y) as u32 * 4).min(255) as u8).collect();
    write_rgb8_png(&diff, w, h, &dir.join("diff.png"))?;
    let json = serde_json::to_string_pretty(result).expect("serialises");
    let path = dir.join("metrics.json");
    std::fs::write(&path, json + "\n").map_err(Error::io(&path))?;
    let page =
        report::html(result, [("raster", &a), ("traced", &b), ("FLIP", &heatmap), ("difference ×4", &diff)], w, h);
    let path = dir.join("report.html");
    std::fs::write(&path, page).map_err(Error::io(&path))
}
