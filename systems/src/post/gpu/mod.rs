//! FXAA and TAA on wgpu: the twins of `post/fxaa.rs` and `post/taa.rs` as compute shaders
//! (`post.wgsl`). The film comes from host memory (the raster pass reads it back, on either
//! backend) and goes back there, so the passes keep exchanging the engine's `Film`.

use std::sync::Arc;

use candela_engine::backend::gpu::buffer_entry;
use candela_engine::backend::{GpuContext, GpuError};

use super::Filters;
use candela_engine::components::Tonemap;
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::image::{Film, tonemap_gpu_code};
use glam::{Vec2, Vec3};

pub const POST_WGSL: &str = include_str!("post.wgsl");

/// The post shader: the display mapping's twin, then `post.wgsl`.
fn post_source() -> String {
    use candela_engine::wgsl::{TONEMAP, assemble};
    assemble(&[&TONEMAP], &[POST_WGSL])
}

/// The three entry points and their shared layout, per device (`GpuContext::shared`).
#[derive(Debug)]
struct Pipelines {
    layout: wgpu::BindGroupLayout,
    luma: wgpu::ComputePipeline,
    fxaa: wgpu::ComputePipeline,
    taa: wgpu::ComputePipeline,
}

impl Pipelines {
    fn new(gpu: &GpuContext) -> Result<Pipelines, GpuError> {
        let device = &gpu.device;
        gpu.scoped("post", || {
            let buffer = |binding, ty| buffer_entry(binding, wgpu::ShaderStages::COMPUTE, ty, false);
            let read = wgpu::BufferBindingType::Storage { read_only: true };
            let write = wgpu::BufferBindingType::Storage { read_only: false };
            let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("post"),
                entries: &[
                    buffer(0, wgpu::BufferBindingType::Uniform),
                    buffer(1, read),
                    buffer(2, write),
                    buffer(3, read),
                    buffer(4, read),
                    buffer(5, write),
                ],
            });
            let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("post"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            let source = post_source();
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("post.wgsl"),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
            let pipeline = |entry| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: Some(&pipeline_layout),
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                })
            };
            Pipelines { luma: pipeline("luma_main"), fxaa: pipeline("fxaa_main"), taa: pipeline("taa_main"), layout }
        })
    }
}

/// The post pass's GPU state for one device.
#[derive(Debug)]
pub struct GpuPost {
    gpu: Arc<GpuContext>,
    pipelines: Arc<Pipelines>,
}

fn pixels(film: &Film) -> GpuBytes {
    let mut out = GpuBytes::with_capacity(film.pixels().len() * 16);
    for p in film.pixels() {
        out.f32s(&[p.x, p.y, p.z, 0.0]);
    }
    out
}

/// What one dispatch reads: the film, TAA's history and motion, and the parameters.
struct Inputs<'a> {
    film: &'a Film,
    history: Option<&'a Film>,
    motion: Option<&'a [Vec2]>,
    exposure: f32,
    tonemap: Tonemap,
    frames: u32,
    blend: f32,
}

impl GpuPost {
    pub fn new(gpu: Arc<GpuContext>) -> Result<GpuPost, GpuError> {
        let pipelines = gpu.shared(|| Pipelines::new(&gpu))?;
        Ok(GpuPost { gpu, pipelines })
    }

    /// Uploads `inputs`, runs `passes` in order over every pixel, reads the output back.
    fn run(&self, inputs: &Inputs, passes: &[&wgpu::ComputePipeline]) -> Result<Film, GpuError> {
        let gpu = &self.gpu;
        if let Some(why) = gpu.lost() {
            return Err(GpuError::Lost(why));
        }
        let (w, h) = (inputs.film.width(), inputs.film.height());
        let count = w as u64 * h as u64;
        gpu.check_buffer(&format!("a {w}×{h} film"), count * 16)?;
        let staging = gpu.scoped("post", || {
            let device = &gpu.device;
            let mut params = GpuBytes::new();
            params.u32s(&[w, h, tonemap_gpu_code(inputs.tonemap), inputs.frames]);
            params.f32s(&[inputs.exposure, inputs.blend, 0.0, 0.0]);
            let storage = wgpu::BufferUsages::STORAGE;
            let params = gpu.buffer_with("post params", wgpu::BufferUsages::UNIFORM, &params.0);
            let film = gpu.buffer_with("film", storage, &pixels(inputs.film).0);
            let history = gpu.buffer_with("history", storage, &inputs.history.map_or(vec![0; 16], |f| pixels(f).0));
            let mut motion = GpuBytes::new();
            for m in inputs.motion.unwrap_or(&[Vec2::ZERO]) {
                motion.f32s(&[m.x, m.y]);
            }
            let motion = gpu.buffer_with("motion", storage, &motion.0);
            let buffer = |label, size, usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            let lumas = buffer("lumas", count * 4, storage);
            let out = buffer("post out", count * 16, storage | wgpu::BufferUsages::COPY_SRC);
            let staging =
                buffer("post readback", count * 16, wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ);
            let group =
                gpu.bind_buffers("post", &self.pipelines.layout, &[&params, &film, &lumas, &history, &motion, &out]);
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("post") });
            for pipeline in passes {
                let mut pass = encoder.begin_compute_pass(&Default::default());
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &group, &[]);
                // 64 pixels a workgroup, in rows of at most 65535 workgroups (the least limit).
                let groups = count.div_ceil(64) as u32;
                let row = groups.min(65535);
                pass.dispatch_workgroups(row, groups.div_ceil(row), 1);
            }
            encoder.copy_buffer_to_buffer(&out, 0, &staging, 0, count * 16);
            gpu.queue.submit([encoder.finish()]);
            staging
        })?;
        let words = gpu.read_buffer(&staging)?;
        let mut film = Film::new(w, h);
        for (p, v) in film.pixels_mut().iter_mut().zip(words.chunks_exact(4)) {
            *p = Vec3::new(f32::from_bits(v[0]), f32::from_bits(v[1]), f32::from_bits(v[2]));
        }
        Ok(film)
    }
}

/// FXAA and TAA on the GPU, the twins of `fxaa::fxaa` and `taa::resolve`.
impl Filters for GpuPost {
    /// `fxaa::fxaa` on the GPU.
    fn fxaa(&self, film: &Film, exposure: f32, tonemap: Tonemap) -> Result<Film, GpuError> {
        let inputs = Inputs { film, history: None, motion: None, exposure, tonemap, frames: 0, blend: 0.0 };
        self.run(&inputs, &[&self.pipelines.luma, &self.pipelines.fxaa])
    }

    /// `taa::resolve` on the GPU.
    fn taa(&self, current: &Film, motion: &[Vec2], history: &Film, frames: u32, blend: f32) -> Result<Film, GpuError> {
        let inputs = Inputs {
            film: current,
            history: Some(history),
            motion: Some(motion),
            exposure: 0.0,
            tonemap: Tonemap::None,
            frames,
            blend,
        };
        self.run(&inputs, &[&self.pipelines.taa])
    }
}

#[cfg(test)]
mod tests {
    /// The post module parses and validates with naga, with no adapter.
    #[test]
    fn the_post_shader_validates() {
        crate::wgsl::validate(&super::post_source());
    }
}
