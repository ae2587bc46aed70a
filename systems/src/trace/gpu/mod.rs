//! The trace pass on wgpu: the prepared `TraceScene` flattened into storage buffers (`scene`),
//! walked and shaded by `path.wgsl` (with `geometry.wgsl`, `traverse.wgsl`,
//! `light_sampling.wgsl` and the engine's BSDF, sampling and light twins), one sample per pixel
//! per dispatch so no dispatch runs long enough to meet a driver's watchdog.
//!
//! Accumulation: the GPU adds each sample into per-pixel f32 sums for a batch of at most
//! `BATCH` samples; the host folds each batch into the camera's f64 `TraceFilm`, so precision
//! does not fall with the sample count, and the variance image comes from the same sums as on
//! the CPU. A stop request (Ctrl-C) ends the run after the sample in flight; what was
//! accumulated is kept, every pixel with the same count.

pub mod scene;

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::Ordering;

use candela_engine::backend::{GpuContext, GpuError};
use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::image::TraceFilm;
use candela_engine::material::gpu::GPU_MATERIAL_SIZE;
use candela_engine::mesh::gpu::{GpuMeshes, MeshData, MeshKey, MeshSlice, MeshUploads, VertexPool};
use candela_engine::sampling::SamplerKind;
use candela_engine::texture::gpu::{TextureLayout, TexturePool, pool_bytes};
use glam::DVec3;

pub use self::scene::GpuScene;
use super::TraceControl;
use super::camera::TraceCamera;
use super::intersect::Ray;
use super::scene::TraceScene;

const GEOMETRY_WGSL: &str = include_str!("geometry.wgsl");
const LIGHT_SAMPLING_WGSL: &str = include_str!("light_sampling.wgsl");

/// The tracer's own WGSL, in the order it is assembled after the engine's twins.
const TRACE_SOURCES: [&str; 6] = [
    GEOMETRY_WGSL,
    include_str!("traverse.wgsl"),
    LIGHT_SAMPLING_WGSL,
    include_str!("light_table.wgsl"),
    include_str!("path.wgsl"),
    include_str!("footprint.wgsl"),
];

/// Samples summed in f32 on the GPU before the host folds them into its f64 film: 16 values
/// of similar size lose at most ~4 bits of the sum's 24, far below a sample's noise.
const BATCH: u32 = 16;
/// Bytes of `Params` in `path.wgsl`.
const PARAMS_SIZE: usize = 144;
/// Film bytes per pixel: Σ L and Σ L² as two vec4.
const FILM_PIXEL_SIZE: u64 = 32;
/// The compute shader's workgroup side (8×8 pixels).
const TILE: u32 = 8;

/// The whole shader: the engine's twins, then the tracer's files.
pub fn trace_shader_source() -> String {
    use candela_engine::wgsl::{BSDF, ENVIRONMENT, LIGHTS, SAMPLER, SCATTER, TEXTURE, assemble};
    let pool = candela_engine::texture::gpu::pool_declarations(0, [8, 12, 13, 14]);
    let sources: Vec<&str> = std::iter::once(pool.as_str()).chain(TRACE_SOURCES).collect();
    assemble(&[&BSDF, &SCATTER, &SAMPLER, &LIGHTS, &TEXTURE, &ENVIRONMENT], &sources)
}

/// The binding-free light sampler (`sample_light`, `light_pdf_point`) with what it needs, for
/// tests that run it against `Light::sample` and `Light::pdf_point`.
pub fn light_sampler_source(kernel: &str) -> String {
    use candela_engine::wgsl::{LIGHTS, WARP, assemble};
    assemble(&[&LIGHTS, &WARP], &[GEOMETRY_WGSL, LIGHT_SAMPLING_WGSL, kernel])
}

/// The two entry points, per device (`GpuContext::shared`): `probe`, and `trace_sample` for an
/// unsplit and a split texture pool (`TEXTURE_POOL_SPLIT`), each made when first needed.
#[derive(Debug)]
struct Pipelines {
    module: wgpu::ShaderModule,
    trace: [std::sync::Mutex<Option<wgpu::ComputePipeline>>; 2],
    probe: wgpu::ComputePipeline,
}

impl Pipelines {
    fn new(gpu: &GpuContext) -> Result<Pipelines, GpuError> {
        gpu.scoped("trace", || {
            let source = trace_shader_source();
            let module = gpu.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("trace"),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let probe = Pipelines::build(gpu, &module, "probe", false);
            Pipelines { module, trace: Default::default(), probe }
        })
    }

    fn build(gpu: &GpuContext, module: &wgpu::ShaderModule, entry: &str, split: bool) -> wgpu::ComputePipeline {
        let constants = [
            ("TEXTURE_PART_SHIFT", candela_engine::texture::gpu::part_shift(gpu) as f64),
            ("TEXTURE_POOL_SPLIT", split as u32 as f64),
        ];
        gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: None,
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() },
            cache: None,
        })
    }

    /// The trace entry point for a texture pool that is `split` or not.
    fn trace(&self, gpu: &GpuContext, split: bool) -> Result<wgpu::ComputePipeline, GpuError> {
        let mut slot = self.trace[split as usize].lock().unwrap_or_else(|p| p.into_inner());
        if let Some(pipeline) = slot.as_ref() {
            return Ok(pipeline.clone());
        }
        let pipeline = gpu.scoped("trace", || Pipelines::build(gpu, &self.module, "trace_sample", split))?;
        *slot = Some(pipeline.clone());
        Ok(pipeline)
    }
}

/// A scene on the device: its buffers and what the parameters say of it.
#[derive(Debug)]
struct Uploaded {
    /// The scene these buffers hold (compared by address: a re-extracted scene is a new Arc).
    source: Arc<TraceScene>,
    /// nodes, triangles, instances, lookup, lights, environment: bindings 1–4, 6 and 15 (5,
    /// the materials, 8 and 12–14, the texture pool, and 9–11, the vertex pool, are the engine's
    /// shared tables).
    buffers: [wgpu::Buffer; 6],
    /// Where each mesh (by address) lies in the vertex pool, as the instances say, and the
    /// pool to bind.
    slices: HashMap<usize, MeshSlice>,
    pool: Arc<VertexPool>,
    /// The meshes whose nodes and leaves the buffers hold (`GpuScene::meshes`), and how many
    /// bytes the node buffer has room for.
    meshes: Vec<usize>,
    node_capacity: usize,
    tlas_root: u32,
    instances: u32,
    lights: u32,
    environment: u32,
}

/// What one frame of the pass uploaded and traced, for the report.
#[derive(Debug, Default, Clone, Copy)]
pub struct TraceUploads {
    pub scenes: u64,
    pub bytes: u64,
    /// Of `bytes`, the meshes' nodes and leaf triangles, and what this pass was the first to
    /// put in the vertex pool (none when only instances, materials or lights changed, as on a
    /// camera move).
    pub geometry_bytes: u64,
    /// The vertex pool's growth, moved on the device.
    pub pool_bytes_copied_on_device: u64,
}

/// One ray query's answer (`GpuTracer::probe`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProbeHit {
    /// The closest hit before t_max: (t, instance, triangle index), or none.
    pub closest: Option<(f32, u32, u32)>,
    /// Whether anything blocks the ray before t_max (the occlusion walk, separately).
    pub occluded: bool,
}

/// The GPU tracer of one device: its pipelines and the last scene uploaded.
#[derive(Debug)]
pub struct GpuTracer {
    gpu: Arc<GpuContext>,
    pipelines: Arc<Pipelines>,
    scene: Option<Uploaded>,
}

impl GpuTracer {
    pub fn new(gpu: Arc<GpuContext>) -> Result<GpuTracer, GpuError> {
        let pipelines = gpu.shared(|| Pipelines::new(&gpu))?;
        Ok(GpuTracer { gpu, pipelines, scene: None })
    }

    /// Puts `scene` on the device unless it is already there, its meshes in the engine's
    /// vertex pool `meshes` (shared with the raster and shadow passes: a mesh they stored is not
    /// stored again). When the meshes are those already uploaded (instances moved, materials or
    /// lights changed) their part stays: only the top level's nodes are written after it, and
    /// the instances, lookups and lights.
    pub fn upload(
        &mut self,
        scene: &Arc<TraceScene>,
        (meshes, textures): (&mut GpuMeshes, &TextureLayout),
        uploads: &mut TraceUploads,
    ) -> Result<(), GpuError> {
        let gpu = self.gpu.clone();
        let mut pooled = MeshUploads::default();
        let mut slices = HashMap::new();
        for mesh in scene.instances.iter().map(|i| &i.mesh).filter(|m| m.sphere.is_none()) {
            let address = Arc::as_ptr(mesh) as usize;
            if slices.contains_key(&address) {
                continue;
            }
            let (key, tick) = match mesh.source {
                Some((asset, tick)) => (MeshKey::Asset(asset), tick),
                None => (MeshKey::Own(address), 0),
            };
            let data = MeshData {
                positions: &mesh.positions,
                normals: &mesh.normals,
                uvs: &mesh.uvs,
                uvs1: mesh.uvs1.as_deref(),
                tangents: &mesh.tangents,
                colors: mesh.colors.as_deref(),
                triangles: &mesh.triangles,
            };
            slices.insert(address, meshes.slice_of(&gpu, key, tick, data, &mut pooled)?);
        }
        let pool = meshes.pool_on(&gpu, &mut pooled)?;
        uploads.bytes += pooled.bytes;
        uploads.geometry_bytes += pooled.bytes;
        uploads.pool_bytes_copied_on_device += pooled.bytes_copied_on_device;
        if let Some(current) = self.scene.as_mut().filter(|s| Arc::ptr_eq(&s.source, scene) && s.slices == slices) {
            current.pool = pool;
            return Ok(());
        }
        let flat = GpuScene::new(scene, &slices, textures).map_err(|what| GpuError::Unsupported {
            adapter: gpu.summary.to_string(),
            what: format!("trace: {what}"),
        })?;
        let parts = [
            ("BVH nodes", &flat.nodes, scene::GPU_NODE_SIZE),
            ("leaf triangles", &flat.triangles, scene::GPU_LEAF_TRIANGLE_SIZE),
            ("instances", &flat.instances, scene::GPU_INSTANCE_SIZE),
            ("lookups", &flat.lookup, 4),
            ("lights", &flat.lights, scene::GPU_LIGHT_SIZE),
            ("environment table", &flat.environment_table, 4),
        ];
        for (what, bytes, _) in &parts {
            gpu.check_buffer(&format!("the traced scene's {what}"), bytes.len() as u64)?;
        }
        let kept = self.scene.take().filter(|s| s.meshes == flat.meshes && s.node_capacity >= flat.nodes.len());
        let buffers = gpu.scoped("trace", || match &kept {
            Some(old) => {
                let [nodes, triangles, ..] = &old.buffers;
                let geometry = flat.geometry_nodes as usize * scene::GPU_NODE_SIZE;
                gpu.queue.write_buffer(nodes, geometry as u64, &flat.nodes.0[geometry..]);
                let fresh = |i: usize| gpu.storage_with(parts[i].0, &parts[i].1.0, parts[i].2);
                [nodes.clone(), triangles.clone(), fresh(2), fresh(3), fresh(4), fresh(5)]
            }
            None => parts.map(|(what, bytes, element)| gpu.storage_with(what, &bytes.0, element)),
        })?;
        uploads.scenes += 1;
        let geometry = if kept.is_some() { 0 } else { flat.geometry_bytes() as u64 };
        uploads.bytes += flat.bytes() as u64 - (flat.geometry_bytes() as u64 - geometry);
        uploads.geometry_bytes += geometry;
        let node_capacity = kept.as_ref().map_or(flat.nodes.len(), |k| k.node_capacity);
        self.scene = Some(Uploaded {
            source: scene.clone(),
            buffers,
            slices,
            pool,
            meshes: flat.meshes,
            node_capacity,
            tlas_root: flat.tlas_root,
            instances: flat.instance_count,
            lights: flat.light_count,
            environment: flat.environment,
        });
        Ok(())
    }

    fn uploaded(&self) -> Result<&Uploaded, GpuError> {
        self.scene.as_ref().ok_or_else(|| GpuError::Lost("the trace pass ran before its scene was uploaded".into()))
    }

    /// The `Params` record: the camera, the film, the sample and the options.
    fn params(&self, camera: &TraceCamera, size: (u32, u32), sample: u32, options: &TraceOptions) -> GpuBytes {
        let scene = self.scene.as_ref().expect("uploaded before tracing");
        let mut p = GpuBytes::with_capacity(PARAMS_SIZE);
        for v in [camera.origin, camera.right, camera.up, camera.forward] {
            p.f32s(&[v.x, v.y, v.z, 0.0]);
        }
        let integrator = if options.integrator == Integrator::Direct { 1 } else { 0 };
        p.f32s(&camera.half.to_array()).u32s(&[camera.orthographic as u32, integrator]);
        p.u32s(&[size.0, size.1, sample, options.spp]);
        let sampler = match options.sampler {
            SamplerKind::Independent => 0,
            SamplerKind::Stratified => 1,
            SamplerKind::Sobol => 2,
        };
        p.u32s(&[options.seed as u32, (options.seed >> 32) as u32, sampler, options.max_depth as u32]);
        p.u32s(&[options.rr_depth, scene.lights, scene.environment, scene.instances]);
        p.u32s(&[scene.tlas_root, 0, 0, 0]);
        debug_assert_eq!(p.len(), PARAMS_SIZE);
        p
    }

    /// Adds `options.spp` samples per pixel to `film` (as `trace::trace_into` does on the CPU),
    /// from sample index `film.spp` on, so a film accumulated over frames continues its streams.
    pub fn trace_into(
        &mut self,
        film: &mut TraceFilm,
        camera: &TraceCamera,
        options: &TraceOptions,
        control: &TraceControl,
        (material_table, texture_pool): (&wgpu::Buffer, &TexturePool),
        samples: &mut u64,
    ) -> Result<(), GpuError> {
        let gpu = self.gpu.clone();
        if options.integrator == Integrator::Whitted {
            return Err(GpuError::Unsupported {
                adapter: gpu.summary.to_string(),
                what: "trace with the Whitted integrator on wgpu (path and direct run there; use --backend cpu)".into(),
            });
        }
        if let Some(why) = gpu.lost() {
            return Err(GpuError::Lost(why));
        }
        let (w, h) = (film.width, film.height);
        let pixels = w as u64 * h as u64;
        gpu.check_buffer("the traced film", pixels * FILM_PIXEL_SIZE)?;
        let scene = self.uploaded()?;
        let device = &gpu.device;
        let pipeline = self.pipelines.trace(&gpu, texture_pool.split)?;
        let (sums, staging, params, group) = gpu.scoped("trace", || {
            let buffer = |label, usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: pixels * FILM_PIXEL_SIZE,
                    usage,
                    mapped_at_creation: false,
                })
            };
            use wgpu::BufferUsages as U;
            let sums = buffer("trace sums", U::STORAGE | U::COPY_SRC | U::COPY_DST);
            let staging = buffer("trace readback", U::MAP_READ | U::COPY_DST);
            let params = gpu.buffer_with("trace params", U::UNIFORM, &[0; PARAMS_SIZE]);
            let [nodes, triangles, instances, lookup, lights, environment] = &scene.buffers;
            let layout = pipeline.get_bind_group_layout(0);
            let pool = &scene.pool;
            let group = gpu.bind_buffers(
                "trace",
                &layout,
                &[
                    &params,
                    nodes,
                    triangles,
                    instances,
                    lookup,
                    material_table,
                    lights,
                    &sums,
                    &texture_pool.parts[0],
                    &pool.indices,
                    &pool.normals,
                    &pool.uvs,
                    &texture_pool.parts[1],
                    &texture_pool.parts[2],
                    &texture_pool.parts[3],
                    environment,
                ],
            );
            (sums, staging, params, group)
        })?;
        // Adds a batch's sums (of `taken` samples) into the film.
        let mut fold = |film: &mut TraceFilm, taken: u32| -> Result<(), GpuError> {
            let words = gpu.read_buffer(&staging)?;
            for (i, pixel) in words.chunks_exact(8).enumerate() {
                let v = |k: usize| f32::from_bits(pixel[k]) as f64;
                film.sum[i] += DVec3::new(v(0), v(1), v(2));
                film.sum_sq[i] += DVec3::new(v(4), v(5), v(6));
            }
            film.spp += taken as u64;
            *samples += pixels * taken as u64;
            control.samples.fetch_add(pixels * taken as u64, Ordering::Relaxed);
            Ok(())
        };
        let stopped = || control.stop.load(Ordering::Relaxed);
        let mut remaining = options.spp;
        while remaining > 0 {
            // One batch: up to BATCH samples, one dispatch each (fewer on a stop request).
            let mut taken = 0u32;
            while taken < remaining.min(BATCH) && !stopped() {
                let sample = (film.spp + taken as u64) as u32;
                gpu.queue.write_buffer(&params, 0, &self.params(camera, (w, h), sample, options).0);
                gpu.scoped("trace", || {
                    let mut encoder = device.create_command_encoder(&Default::default());
                    {
                        let mut pass = encoder.begin_compute_pass(&Default::default());
                        pass.set_pipeline(&pipeline);
                        pass.set_bind_group(0, &group, &[]);
                        pass.dispatch_workgroups(w.div_ceil(TILE), h.div_ceil(TILE), 1);
                    }
                    gpu.queue.submit([encoder.finish()]);
                })?;
                // Each sample is waited for: on GL, wgpu holds the adapter's context while it
                // waits, and another thread's call that cannot take it within 6 s panics inside
                // wgpu (a batch of 16 samples on llvmpipe, beside other GPU work, took longer).
                // One sample's wait is short, and a stop request is seen after it.
                gpu.wait()?;
                taken += 1;
            }
            if taken == 0 {
                break;
            }
            gpu.scoped("trace", || {
                let mut encoder = device.create_command_encoder(&Default::default());
                encoder.copy_buffer_to_buffer(&sums, 0, &staging, 0, pixels * FILM_PIXEL_SIZE);
                encoder.clear_buffer(&sums, 0, None);
                gpu.queue.submit([encoder.finish()]);
            })?;
            fold(film, taken)?;
            remaining -= taken;
        }
        Ok(())
    }

    /// The closest hit and the occlusion of each (ray, t_max) in the uploaded scene, walked by
    /// the same WGSL the trace pass uses: the GPU's answers for the ray-level tests.
    pub fn probe(&self, rays: &[(Ray, f32)]) -> Result<Vec<ProbeHit>, GpuError> {
        let gpu = &self.gpu;
        let scene = self.uploaded()?;
        let mut bytes = GpuBytes::with_capacity(rays.len() * 32);
        for (ray, t_max) in rays {
            bytes.f32s(&[ray.origin.x, ray.origin.y, ray.origin.z, t_max.min(1e30)]);
            bytes.f32s(&[ray.dir.x, ray.dir.y, ray.dir.z, 0.0]);
        }
        let n = rays.len().max(1) as u64;
        // The walk's any-hit test reads the materials, their textures and the pool's uvs: a
        // probe brings its scene's own (the trace pass binds the engine's shared tables).
        let (words, layout) = pool_bytes(&scene.source.textures);
        let texture_pool = TexturePool::new(gpu, &words)?;
        if texture_pool.split {
            let what = "probe a scene whose textures need a split pool (the probe's pipeline reads one part)".into();
            return Err(GpuError::Unsupported { adapter: gpu.summary.to_string(), what });
        }
        let mut records = GpuBytes::new();
        for m in &scene.source.materials {
            m.write_gpu(&mut records, &layout);
        }
        let (hits, staging) = gpu.scoped("trace", || {
            use wgpu::BufferUsages as U;
            let mut params = GpuBytes::with_capacity(PARAMS_SIZE);
            params.f32s(&[0.0; 28]).u32s(&[0, 0, 0, scene.instances, scene.tlas_root, 0, 0, 0]);
            let params = gpu.buffer_with("probe params", U::UNIFORM, &params.0);
            let input = gpu.storage_with("probe rays", &bytes.0, 32);
            let buffer = |label, usage| {
                gpu.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size: n * 16,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let hits = buffer("probe hits", U::STORAGE | U::COPY_SRC);
            let staging = buffer("probe readback", U::MAP_READ | U::COPY_DST);
            let [nodes, triangles, instances, lookup, ..] = &scene.buffers;
            let layout = self.pipelines.probe.get_bind_group_layout(0);
            let materials = gpu.storage_with("probe materials", &records.0, GPU_MATERIAL_SIZE);
            let parts = &texture_pool.parts;
            let bindings = [
                (0, &params),
                (1, nodes),
                (2, triangles),
                (3, instances),
                (4, lookup),
                (5, &materials),
                (8, &parts[0]),
                (9, &scene.pool.indices),
                (11, &scene.pool.uvs),
                (12, &parts[1]),
                (13, &parts[2]),
                (14, &parts[3]),
                (16, &input),
                (17, &hits),
            ];
            let entries: Vec<wgpu::BindGroupEntry> = bindings
                .iter()
                .map(|&(binding, b)| wgpu::BindGroupEntry { binding, resource: b.as_entire_binding() })
                .collect();
            let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("probe"),
                layout: &layout,
                entries: &entries,
            });
            let mut encoder = gpu.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.pipelines.probe);
                pass.set_bind_group(0, &group, &[]);
                // Rows of at most 65535 workgroups of 64.
                let groups = (n as u32).div_ceil(64);
                pass.dispatch_workgroups(groups.min(65535), groups.div_ceil(65535), 1);
            }
            encoder.copy_buffer_to_buffer(&hits, 0, &staging, 0, n * 16);
            gpu.queue.submit([encoder.finish()]);
            (hits, staging)
        })?;
        let words = gpu.read_buffer(&staging)?;
        drop(hits);
        Ok(words
            .chunks_exact(4)
            .take(rays.len())
            .map(|w| {
                let t = f32::from_bits(w[0]);
                ProbeHit { closest: (t >= 0.0).then_some((t, w[1], w[2])), occluded: w[3] != 0 }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The light sampler validates alone: it reads no binding.
    #[test]
    fn the_light_sampler_needs_no_binding() {
        crate::wgsl::validate(&light_sampler_source(""));
    }

    /// The trace module parses and validates with naga, with no adapter, and the records the
    /// host writes byte by byte have the sizes naga lays their WGSL structs out with.
    #[test]
    fn the_trace_shader_validates_and_its_records_match_the_host() {
        let module = crate::wgsl::validate(&trace_shader_source());
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layouts");
        let size_of = |name: &str| {
            let (handle, _) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).expect(name);
            layouter[handle].size as usize
        };
        for (name, host) in [
            ("Params", PARAMS_SIZE),
            ("Node", scene::GPU_NODE_SIZE),
            ("LeafTriangle", scene::GPU_LEAF_TRIANGLE_SIZE),
            ("Instance", scene::GPU_INSTANCE_SIZE),
            ("TraceLight", scene::GPU_LIGHT_SIZE),
            ("Material", candela_engine::material::gpu::GPU_MATERIAL_SIZE),
        ] {
            assert_eq!(size_of(name), host, "{name}");
        }
    }
}
