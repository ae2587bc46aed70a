//! The `prepare` and `trace` passes: a physically based reference of the same ECS scene the
//! raster pass draws. `extract` is the edge: it turns the World into the plain-data `scene`
//! (instances, BVHs from `bvh/{build, wide, traverse}`, `intersect`ion kernels, the `lights`
//! table); past it, the camera, integrators and film accumulation are plain Rust with tests
//! beside them.
//!
//! The trace pass runs for cameras with a `Reference` component, or for every camera when the
//! `RenderMode` asks for traced frames (`candela render --mode trace|both`). Static scenes
//! accumulate samples over frames; any change of the scene or the camera resets the film.

pub mod bvh;
pub mod camera;
pub mod extract;
pub mod footprint;
pub mod gpu;
pub mod integrators;
pub mod intersect;
pub mod lights;
pub mod scene;

use std::hash::{Hash, Hasher};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::backend::{Backend, BackendKind, DeviceState};
use candela_engine::components::{Camera, GlobalTransform, Reference, RenderOrigin};
use candela_engine::frame::{
    BvhBuild, FrameReport, PassId, PassInfo, PassTimer, RenderMode, SceneFeatures, TraceOptions,
};
use candela_engine::image::{Film, FilmKey, TraceFilm, accumulate};
use candela_engine::material::Material;
use candela_engine::material::gpu::GpuMaterials;
use candela_engine::mesh::gpu::GpuMeshes;
use candela_engine::sampling::PixelSampler;
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::GpuTextures;
use candela_engine::{Engine, Plugin};
use glam::Vec2;
use rayon::prelude::*;

use self::camera::TraceCamera;
pub use self::extract::PreparedScene;
use self::extract::{BlasCache, prepare_trace_scene};
use self::footprint::FootprintModel;
use self::integrators::radiance;
use self::scene::TraceScene;

#[derive(Debug, Clone, Copy, Default)]
pub struct TracePlugin;

impl Plugin for TracePlugin {
    fn build(&self, engine: &mut Engine) {
        let world = engine.world_mut();
        world.init_resource::<BlasCache>();
        world.init_resource::<PreparedScene>();
        world.init_resource::<BvhBuild>();
        world.init_resource::<TraceControl>();
        engine.add_pass(PassInfo::cpu(PassId::Prepare, trace_needed), prepare_trace_scene);
        engine.add_pass(PassInfo::cpu_and_wgpu(PassId::Trace, trace_needed), trace_cameras);
        engine.add_pass_on(PassId::Trace, BackendKind::Wgpu, trace_cameras_on_gpu);
    }
}

fn trace_needed(world: &World) -> Result<(), String> {
    let features = world.resource::<SceneFeatures>();
    if features.cameras == 0 {
        return Err("the scene has no camera".into());
    }
    if world.get_resource::<RenderMode>().is_some_and(|m| m.trace.is_some()) || features.references > 0 {
        Ok(())
    } else {
        Err("no camera has a Reference and --mode is raster".into())
    }
}

/// Lets a caller stop a long render between sample passes (Ctrl-C) and watch its progress.
#[derive(Resource, Debug, Clone, Default)]
pub struct TraceControl {
    pub stop: Arc<AtomicBool>,
    /// Camera-ray samples completed, over all frames.
    pub samples: Arc<AtomicU64>,
}

/// Cameras as the trace pass sees them.
type TracedCameras<'w, 's> = Query<
    'w,
    's,
    (Entity, &'static Camera, &'static GlobalTransform, Option<&'static Reference>, Option<&'static mut TraceFilm>),
>;

/// Per-camera sample counts of one frame of the pass, for the report.
#[derive(Debug, Default)]
struct TracedViews {
    views: u64,
    samples: u64,
    spp: u64,
}

/// Adds each traced camera's samples to its film with `add` (the CPU's `trace_into` or the
/// GPU's), resetting films whose scene, camera or options changed. Stops at the first error.
fn trace_views(
    commands: &mut Commands,
    cameras: &mut TracedCameras,
    mode: Option<&RenderMode>,
    prepared: &PreparedScene,
    origin: &RenderOrigin,
    mut add: impl FnMut(&mut TraceFilm, &TraceCamera, &TraceOptions, &mut u64) -> Result<(), String>,
) -> (TracedViews, Result<(), String>) {
    let mut counts = TracedViews::default();
    for (entity, camera, global, reference, film) in cameras.iter_mut() {
        let options = match (mode.and_then(|m| m.trace), reference) {
            (Some(o), _) => o,
            (None, Some(r)) => {
                TraceOptions { spp: r.spp, max_depth: r.max_depth, integrator: r.integrator, ..TraceOptions::default() }
            }
            (None, None) => continue,
        };
        let world_from_view = origin.relative(global);
        let key = FilmKey { options, scene_version: prepared.version, camera: camera_signature(camera, global) };
        let trace_camera = TraceCamera::new(camera, &world_from_view);
        let mut accumulate = |film: &mut TraceFilm, samples: &mut u64| {
            if film.key != Some(key) {
                *film = TraceFilm::new(camera.width, camera.height);
                film.key = Some(key);
            }
            add(film, &trace_camera, &options, samples).map(|()| film.spp)
        };
        counts.views += 1;
        let done = match film {
            Some(mut film) => accumulate(&mut film, &mut counts.samples),
            None => {
                let mut film = TraceFilm::default();
                let done = accumulate(&mut film, &mut counts.samples);
                commands.entity(entity).insert(film);
                done
            }
        };
        match done {
            Ok(spp) => counts.spp = counts.spp.max(spp),
            Err(e) => return (counts, Err(e)),
        }
    }
    (counts, Ok(()))
}

/// Reports what `trace_views` traced, and its error if it stopped at one.
fn report_traced(report: &mut FrameReport, timer: PassTimer, (counts, result): (TracedViews, Result<(), String>)) {
    report.ran(
        PassId::Trace,
        timer.ms(),
        &[("views", counts.views), ("samples", counts.samples), ("spp_accumulated", counts.spp)],
    );
    if let Err(e) = result {
        report.failed(PassId::Trace, &e);
    }
}

#[allow(clippy::too_many_arguments)] // A system's parameters are its dependency list.
fn trace_cameras(
    mut commands: Commands,
    mut cameras: TracedCameras,
    mode: Option<Res<RenderMode>>,
    prepared: Res<PreparedScene>,
    control: Res<TraceControl>,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let traced = trace_views(
        &mut commands,
        &mut cameras,
        mode.as_deref(),
        &prepared,
        &origin,
        |film, camera, options, samples| {
            trace_into(film, &prepared.scene, camera, options, &control, &backend, samples);
            Ok(())
        },
    );
    report_traced(&mut report, timer, traced);
}

/// The trace pass on wgpu (`gpu::GpuTracer`): the same films, keys and sample streams as the
/// CPU twin. A failure is recorded in the report; a lost device moves the run to the CPU from
/// the next frame.
#[allow(clippy::too_many_arguments)] // A system's parameters are its dependency list.
fn trace_cameras_on_gpu(
    mut commands: Commands,
    mut cameras: TracedCameras,
    mode: Option<Res<RenderMode>>,
    prepared: Res<PreparedScene>,
    control: Res<TraceControl>,
    backend: Res<Backend>,
    origin: Res<RenderOrigin>,
    (materials, textures): (Res<Assets<Material>>, Res<Assets<Texture>>),
    (mut pool, mut table, mut meshes): (ResMut<GpuTextures>, ResMut<GpuMaterials>, ResMut<GpuMeshes>),
    mut report: ResMut<FrameReport>,
    mut state: Local<Option<DeviceState<gpu::GpuTracer>>>,
) {
    let timer = PassTimer::start();
    let Some(device) = backend.gpu() else { return };
    let tracer = match DeviceState::for_device(&mut state, device, gpu::GpuTracer::new) {
        Ok(tracer) => tracer,
        Err(e) => return report.failed(PassId::Trace, &e.to_string()),
    };
    // The texture pool is the raster pass's too: whichever runs first in a frame uploads it.
    let texture_bytes = match pool.sync(device, &textures) {
        Ok(bytes) => bytes,
        Err(e) => return report.failed(PassId::Trace, &e.to_string()),
    };
    let (texture_pool, layout) = pool.current().expect("synced");
    // The material table is the raster pass's too, as the pool is.
    let materials_uploaded = table.sync(device, &materials, layout);
    let material_table = table.buffer().expect("synced");
    let mut uploads = gpu::TraceUploads::default();
    let traced = trace_views(
        &mut commands,
        &mut cameras,
        mode.as_deref(),
        &prepared,
        &origin,
        |film, camera, options, samples| {
            tracer.upload(&prepared.scene, (&mut meshes, layout), &mut uploads).map_err(|e| e.to_string())?;
            let tables = (material_table, texture_pool);
            tracer.trace_into(film, camera, options, &control, tables, samples).map_err(|e| e.to_string())
        },
    );
    let uploaded = [
        ("scenes_uploaded", uploads.scenes),
        ("bytes_uploaded", uploads.bytes),
        ("geometry_bytes_uploaded", uploads.geometry_bytes),
        ("pool_bytes_copied_on_device", uploads.pool_bytes_copied_on_device),
        ("materials_uploaded", materials_uploaded),
        ("texture_bytes_uploaded", texture_bytes),
    ];
    report_traced(&mut report, timer, traced);
    report.ran(PassId::Trace, 0.0, &uploaded);
}

fn camera_signature(camera: &Camera, global: &GlobalTransform) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    // What the primary rays depend on: resolution, projection and the f64 world placement,
    // exactly as bits.
    let placement = glam::DMat4::from(global.0).to_cols_array().map(f64::to_bits);
    (camera.width, camera.height, camera.clip_from_view().to_cols_array().map(f32::to_bits), placement).hash(&mut h);
    h.finish()
}

/// Adds `options.spp` samples per pixel, one pass over the image per sample so that a stop
/// request leaves every pixel with the same count.
pub fn trace_into(
    film: &mut TraceFilm,
    scene: &TraceScene,
    camera: &TraceCamera,
    options: &TraceOptions,
    control: &TraceControl,
    backend: &Backend,
    samples: &mut u64,
) {
    let (w, h) = (film.width as usize, film.height as usize);
    let footprint = FootprintModel::new(camera, options.spp);
    for _ in 0..options.spp {
        if control.stop.load(Ordering::Relaxed) {
            break;
        }
        let sample = film.spp;
        // Each row adds its samples straight into the film; no per-pass buffers.
        let (sum, sum_sq) = (&mut film.sum, &mut film.sum_sq);
        backend.install(|| {
            sum.par_chunks_mut(w).zip(sum_sq.par_chunks_mut(w)).enumerate().for_each(|(y, (sum, sum_sq))| {
                for x in 0..w {
                    let pixel = (y * w + x) as u64;
                    let mut sampler =
                        PixelSampler::new(options.sampler, options.seed, pixel, sample, options.spp as u64);
                    let jitter = sampler.next_2d();
                    let film_pos = Vec2::new((x as f32 + jitter.x) / w as f32, (y as f32 + jitter.y) / h as f32);
                    accumulate(
                        &mut sum[x],
                        &mut sum_sq[x],
                        radiance(scene, camera.ray(film_pos), &mut sampler, options, &footprint),
                    );
                }
            })
        });
        film.spp += 1;
        *samples += (w * h) as u64;
        control.samples.fetch_add((w * h) as u64, Ordering::Relaxed);
    }
}

/// One traced frame: the camera's mean film and what the trace pass took.
#[derive(Clone, Debug)]
pub struct TracedFrame {
    pub film: Film,
    pub trace_ms: f64,
}

/// Traces one frame of `camera` with `options` and nothing rasterized. New options reset the
/// film, so the frame has exactly `options.spp`.
pub fn trace_frame(engine: &mut Engine, camera: Entity, options: TraceOptions) -> Result<TracedFrame, crate::Error> {
    engine.world_mut().insert_resource(RenderMode { raster: false, trace: Some(options) });
    let report = engine.run_frame();
    crate::Error::from_report(&report)?;
    let trace_ms = report.pass(PassId::Trace).and_then(|p| p.ms).ok_or(crate::Error::PassDidNotRun(PassId::Trace))?;
    let film = engine.world().get::<TraceFilm>(camera).ok_or(crate::Error::PassDidNotRun(PassId::Trace))?.mean();
    Ok(TracedFrame { film, trace_ms })
}
