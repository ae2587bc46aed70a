//! What the hard-case tests (`tests/tests/hard_*.rs`) share: the scenes of `scenes/hard/` and
//! one frame of either pass.

use std::path::PathBuf;

use candela_engine::Engine;
use candela_engine::components::Integrator;
use candela_engine::frame::{RenderMode, TraceOptions};
use candela_engine::image::{Film, TraceFilm};

/// `scenes/hard/<name>`.
pub fn hard(name: &str) -> PathBuf {
    crate::repo_root().join("scenes/hard").join(name)
}

/// One raster frame of the first camera.
pub fn raster_frame(e: &mut Engine) -> Film {
    e.world_mut().insert_resource(RenderMode::default());
    crate::render(e)
}

/// One traced frame of the first camera: `spp` samples with a fixed seed.
pub fn traced_frame(e: &mut Engine, integrator: Integrator, spp: u32) -> Film {
    let options = TraceOptions { spp, integrator, seed: 7, ..TraceOptions::default() };
    e.world_mut().insert_resource(RenderMode { raster: false, trace: Some(options) });
    e.run_frame();
    let camera = e.cameras()[0];
    e.world().get::<TraceFilm>(camera).expect("a traced film").mean()
}

/// RMSE over the reference's mean (red channel), so bounds read as fractions of the picture.
pub fn relative_rmse(reference: &Film, test: &Film) -> f32 {
    candela_engine::image::rmse(reference, test) / reference.mean().x.max(1e-12)
}
