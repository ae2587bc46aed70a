//! Helpers for Candela's headless integration tests: locate the repository's scenes, build
//! engines from RON text, and read films back.

pub mod closed_form;
pub mod cutouts;
pub mod emission_textures;
pub mod environment;
pub mod environment_maps;
pub mod flat_textures;
pub mod gltf;
pub mod gltf_files;
pub mod gltf_samples;
pub mod gltf_validator;
pub mod gpu;
pub mod hard;
pub mod image_based;
pub mod normal_maps;
pub mod occlusion_maps;
pub mod reference;
pub mod shadow_cases;
pub mod solid_textures;
pub mod stats;
pub mod textured_parameters;
pub mod uv_sets;
pub mod vertex_colors;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use candela_engine::Engine;
use candela_engine::backend::{BackendKind, GpuContext};
use candela_engine::components::{Camera, GlobalTransform, RenderOrigin};
use candela_engine::frame::{FrameReport, PassId, RenderMode, TraceOptions};
use candela_engine::image::{Film, TraceFilm};
use candela_engine::scene::SceneError;

/// The repository root (the workspace directory).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ sits in the workspace").to_owned()
}

/// `scenes/<name>` in the repository.
pub fn scene(name: &str) -> PathBuf {
    repo_root().join("scenes").join(name)
}

/// `../shared/assets/<relative>` beside the checkout: test data (Khronos glTF samples, the
/// Stanford meshes) that a user's clone does not have. `None` with the reason printed when it
/// is absent, so the test skips; with `CANDELA_REQUIRE_ASSETS=1` (CI) absence fails instead.
pub fn shared_asset(test: &str, relative: &str) -> Option<PathBuf> {
    let path = repo_root().join("../shared/assets").join(relative);
    if path.exists() {
        return Some(path);
    }
    let required = std::env::var("CANDELA_REQUIRE_ASSETS").is_ok_and(|v| v == "1");
    assert!(!required, "{test}: CANDELA_REQUIRE_ASSETS=1 but {} does not exist", path.display());
    println!("{test}: skipped, {} does not exist (the shared assets beside the checkout)", path.display());
    None
}

/// A fresh directory under the system temp dir, unique per call.
pub fn temp_dir(tag: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("candela-test-{}-{tag}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A fully wired engine for a scene file; panics with the loader's message on failure.
pub fn engine(path: &Path) -> Engine {
    candela_systems::engine_for_scene_file(path).unwrap_or_else(|e| panic!("{e}"))
}

/// Writes `ron` to the scene file `dir/name.ron` and returns its path.
pub fn write_scene(dir: &Path, name: &str, ron: &str) -> PathBuf {
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, ron).expect("write scene");
    path
}

/// The raster frame (the raster pass alone) of `e`'s first camera on `on`.
pub fn raster_frame(on: &On, e: &mut Engine) -> Film {
    e.world_mut().insert_resource(RenderMode::default());
    frame_on(e, on.backend(), &[PassId::Raster]);
    let camera = e.cameras()[0];
    e.frame(camera).expect("a film").clone()
}

/// Writes `ron` to a temporary scene file (beside any `files` it refers to) and loads it.
pub fn engine_from_ron(ron: &str) -> Result<Engine, SceneError> {
    let dir = temp_dir("scene");
    let path = dir.join("scene.ron");
    std::fs::write(&path, ron).expect("write scene");
    candela_systems::engine_for_scene_file(&path)
}

/// Runs one frame and checks where it ran: no pass failed, and every pass of `passes` ran, on
/// `backend`. A GPU test uses it so that a pass the plan sent to the CPU (a pass falls back
/// when it does not list the backend) cannot pass as CPU against CPU.
pub fn frame_on(engine: &mut Engine, backend: BackendKind, passes: &[PassId]) -> FrameReport {
    let report = engine.run_frame();
    assert!(report.errors.is_empty(), "frame {}: {:?}", report.index, report.errors);
    for &pass in passes {
        let record = report.pass(pass).unwrap_or_else(|| panic!("the {pass} pass is not in the report"));
        assert!(record.ran, "the {pass} pass did not run: {record:?}");
        assert_eq!(record.backend, Some(backend), "the {pass} pass ran on {:?}, not {backend:?}", record.backend);
    }
    report
}

/// The backend a shared test body runs on: the CPU tests pass `On::Cpu`, the GPU tests
/// `On::Wgpu` for each adapter (`gpu::on_every_adapter`).
#[derive(Clone, Copy, Debug)]
pub enum On<'a> {
    Cpu,
    Wgpu(&'a Arc<GpuContext>),
}

impl On<'_> {
    /// The relative error a raster film carries beyond round-off: none on the CPU; on wgpu,
    /// where a target cannot be `Rgba32Float` (llvmpipe GL renders into `Rgba16Float`,
    /// `raster::gpu::pipeline::Target`), one f16 step, 2⁻¹⁰ relative (conversion may truncate;
    /// measured 6.1e-4 there).
    pub fn film_precision(&self) -> f32 {
        match self {
            On::Cpu => 0.0,
            On::Wgpu(_) => 1.0 / 1024.0,
        }
    }

    pub fn backend(&self) -> BackendKind {
        match self {
            On::Cpu => BackendKind::Cpu,
            On::Wgpu(_) => BackendKind::Wgpu,
        }
    }

    /// `e`, moved onto this backend.
    pub fn place(&self, mut e: Engine) -> Engine {
        if let On::Wgpu(gpu) = self {
            gpu::use_gpu(&mut e, gpu);
        }
        e
    }

    /// An engine for the scene `ron` on this backend.
    pub fn engine(&self, ron: &str) -> Engine {
        self.place(engine_from_ron(ron).unwrap_or_else(|e| panic!("{e}")))
    }

    /// Traces one frame of the first camera at `width`×`height` with `options` (`trace_only`),
    /// checking that the trace pass ran here (`frame_on`); its film, mean and variance.
    pub fn trace(&self, e: &mut Engine, width: u32, height: u32, options: TraceOptions) -> TraceFilm {
        trace_only(e, width, height, options);
        frame_on(e, self.backend(), &[PassId::Trace]);
        let camera = e.cameras()[0];
        e.world().get::<TraceFilm>(camera).expect("a traced film").clone()
    }
}

/// Sets the first camera to `width`×`height` and the frames to trace it with `options`, no
/// raster frame. What is already so is left untouched, so a static scene's film goes on
/// accumulating when this is called again before each frame.
pub fn trace_only(e: &mut Engine, width: u32, height: u32, options: TraceOptions) {
    let camera = e.cameras()[0];
    if e.world().get::<Camera>(camera).map(|c| (c.width, c.height)) != Some((width, height)) {
        let mut c = e.world_mut().get_mut::<Camera>(camera).expect("a camera");
        (c.width, c.height) = (width, height);
    }
    let mode = RenderMode { raster: false, trace: Some(options) };
    if e.world().get_resource::<RenderMode>() != Some(&mode) {
        e.world_mut().insert_resource(mode);
    }
}

/// Changes the first camera with `f`.
pub fn set_first_camera(e: &mut Engine, f: impl FnOnce(&mut Camera)) {
    let camera = e.cameras()[0];
    f(&mut e.world_mut().get_mut::<Camera>(camera).expect("a camera"));
}

/// Runs one frame and returns the first camera's film.
pub fn render(engine: &mut Engine) -> Film {
    engine.run_frame();
    let camera = engine.cameras()[0];
    engine.frame(camera).expect("the camera has a film").clone()
}

pub use candela_engine::image::luminance;

/// A perspective camera as a hand-derived pinhole, the projection tests' oracle (written from
/// the conventions in DESIGN.md, not from the engine's matrices): placed at `eye` looking at
/// `target` with `up` ≈ up, a vertical field of view `fov_y_degrees`, `width`×`height` pixels.
#[derive(Clone, Copy, Debug)]
pub struct Pinhole {
    pub eye: glam::Vec3,
    pub target: glam::Vec3,
    pub up: glam::Vec3,
    pub fov_y_degrees: f32,
    pub width: u32,
    pub height: u32,
}

impl Pinhole {
    /// The view basis: forward f = (target − eye)/|…|, right r = f × up/|…|, true up u = r × f.
    fn basis(&self) -> (glam::Vec3, glam::Vec3, glam::Vec3) {
        let f = (self.target - self.eye).normalize();
        let r = f.cross(self.up).normalize();
        (f, r, r.cross(f))
    }

    /// tan of the half fields of view (x, y); x is y's times the aspect.
    fn half_tans(&self) -> (f32, f32) {
        let ty = (0.5 * self.fov_y_degrees.to_radians()).tan();
        (ty * self.width as f32 / self.height as f32, ty)
    }

    /// Where `p` lands in pixel coordinates (x right, y down; pixel (0, 0) covers [0, 1)²): the
    /// perspective divide by the depth along f, then [−1, 1] across the view to pixels.
    pub fn pixel(&self, p: glam::Vec3) -> glam::Vec2 {
        let (f, r, u) = self.basis();
        let (tx, ty) = self.half_tans();
        let d = p - self.eye;
        let (x, y) = (d.dot(r) / (d.dot(f) * tx), d.dot(u) / (d.dot(f) * ty));
        glam::Vec2::new((x + 1.0) * 0.5 * self.width as f32, (1.0 - y) * 0.5 * self.height as f32)
    }

    /// The unit direction of the ray through pixel coordinates `pixel` (the inverse of `pixel`).
    pub fn ray(&self, pixel: glam::Vec2) -> glam::Vec3 {
        let (f, r, u) = self.basis();
        let (tx, ty) = self.half_tans();
        let x = 2.0 * pixel.x / self.width as f32 - 1.0;
        let y = 1.0 - 2.0 * pixel.y / self.height as f32;
        (f + r * (x * tx) + u * (y * ty)).normalize()
    }
}

/// A camera's world-from-view placement in f32 *world* coordinates (test scenes sit near the
/// world's origin; passes see the same camera in render space, `render_from_view`).
pub fn world_from_view(engine: &Engine, camera: bevy_ecs::entity::Entity) -> glam::Mat4 {
    let global = engine.world().get::<GlobalTransform>(camera).expect("a placed camera");
    RenderOrigin::default().relative(global)
}

/// A camera's placement in this frame's render space, as the passes see it.
pub fn render_from_view(engine: &Engine, camera: bevy_ecs::entity::Entity) -> glam::Mat4 {
    let global = engine.world().get::<GlobalTransform>(camera).expect("a placed camera");
    engine.world().resource::<RenderOrigin>().relative(global)
}

/// A camera's clip-from-world matrix, world in f32 world coordinates (see `world_from_view`).
pub fn clip_from_world(engine: &Engine, camera: bevy_ecs::entity::Entity) -> glam::Mat4 {
    let lens = engine.world().get::<Camera>(camera).expect("a camera");
    lens.clip_from_world(&world_from_view(engine, camera))
}

/// One frame drawn by both the raster pass and the trace pass with `options`: (raster, traced,
/// the frame's report).
pub fn raster_and_traced(
    engine: &mut Engine,
    options: candela_engine::frame::TraceOptions,
) -> (Film, Film, candela_engine::frame::FrameReport) {
    engine.world_mut().insert_resource(candela_engine::frame::RenderMode { raster: true, trace: Some(options) });
    let report = engine.run_frame();
    let camera = engine.cameras()[0];
    let raster = engine.frame(camera).expect("raster film").clone();
    let traced = engine.world().get::<candela_engine::image::TraceFilm>(camera).expect("traced film").mean();
    (raster, traced, report)
}
