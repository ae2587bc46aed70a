//! The raster pipeline's layouts and its pipelines, one per target and motion output, built on
//! first use and kept with the device (`GpuContext::shared`) for every engine on it.

use std::collections::HashMap;
use std::sync::Mutex;

use candela_engine::backend::gpu::buffer_entry;
use candela_engine::backend::{GpuContext, GpuError};

use super::shader::raster_source;

/// The HDR target. Where the adapter can render into `Rgba32Float` single-sampled, frames
/// without MSAA use it (exact f32 radiance, as the CPU). `Rgba32Float` cannot be multisampled
/// in core wgpu (and llvmpipe's GL cannot render into it at all), so the other frames use
/// `Rgba16Float`: 2⁻¹¹ relative precision, normal values from 6.1·10⁻⁵ to 65504. Bright
/// emitters survive by `output_scale`: radiance is multiplied by a power of two (exact) that
/// keeps the brightest emission four times below f16's largest value, and divided out on
/// readback.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Target {
    pub samples: u32,
    pub full_float: bool,
}

impl Target {
    pub fn new(gpu: &GpuContext, samples: u32) -> Target {
        let features = gpu.adapter.get_texture_format_features(wgpu::TextureFormat::Rgba32Float);
        let renderable = features.allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT);
        Target { samples, full_float: samples == 1 && renderable }
    }

    pub fn format(self) -> wgpu::TextureFormat {
        if self.full_float { wgpu::TextureFormat::Rgba32Float } else { wgpu::TextureFormat::Rgba16Float }
    }

    /// What the shader multiplies radiance by before writing it, for a frame whose brightest
    /// emitted radiance is `max_emission`: 1 while that stays under 65504/4 (the headroom
    /// leaves lit surfaces brighter than the emitters unclipped), else the power of two that
    /// brings it there. A scale of 1 keeps dark values normal in f16 (a smaller fixed scale
    /// would push radiance below 0.016·2^k into f16's subnormals, which some GPUs flush).
    pub fn output_scale(self, max_emission: f32) -> f32 {
        const CEILING: f32 = 65504.0 / 4.0;
        if self.full_float || max_emission <= CEILING {
            return 1.0;
        }
        (CEILING / max_emission).log2().floor().exp2()
    }

    /// TAA's motion vectors, in pixels: `Rg32Float` beside a full-float target, else
    /// `Rg16Float` (±65504 px at 2⁻¹¹ relative precision).
    pub fn motion_format(self) -> wgpu::TextureFormat {
        if self.full_float { wgpu::TextureFormat::Rg32Float } else { wgpu::TextureFormat::Rg16Float }
    }
}

pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// What a frame's shaders need, as pipeline-overridable constants of `raster.wgsl`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Features {
    pub shadows: bool,
    pub area_lights: bool,
    pub vertex_lighting: bool,
    pub motion: bool,
    pub textures: bool,
    /// Whether any drawn material has an alpha cut-out.
    pub cutouts: bool,
    /// The texture pool takes more than one binding.
    pub split_texture_pool: bool,
    /// The pipeline for blended draws (`Material::blends`): colour composited by the fragment's
    /// alpha over what is there, depth tested but not written, no motion written.
    pub blending: bool,
    /// An environment map lights the view (`raster::image_based`).
    pub image_based: bool,
}

/// Bind group layouts: 0 the view (uniforms, materials, lights, shadows, the texture pool's
/// parts, the image-based light), 1 the vertex pool, 2 a draw.
#[derive(Debug)]
pub struct Layouts {
    pub view: wgpu::BindGroupLayout,
    pub mesh: wgpu::BindGroupLayout,
    pub draw: wgpu::BindGroupLayout,
    pub pipeline: wgpu::PipelineLayout,
    pub module: wgpu::ShaderModule,
    pipelines: Mutex<HashMap<(Target, Features), wgpu::RenderPipeline>>,
}

fn storage(binding: u32) -> wgpu::BindGroupLayoutEntry {
    let read = wgpu::BufferBindingType::Storage { read_only: true };
    buffer_entry(binding, wgpu::ShaderStages::VERTEX_FRAGMENT, read, false)
}

fn uniform(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    buffer_entry(binding, wgpu::ShaderStages::VERTEX_FRAGMENT, wgpu::BufferBindingType::Uniform, dynamic)
}

impl Layouts {
    pub fn new(gpu: &GpuContext) -> Result<Layouts, GpuError> {
        let device = &gpu.device;
        // Storage buffers the vertex stage binds (Gouraud lighting reads them all): the tables of
        // group 0 with the texture pool's parts, and the vertex pool's four.
        let needed = 12 + candela_engine::texture::gpu::TEXTURE_POOL_PARTS as u32;
        let have = device.limits().max_storage_buffers_per_shader_stage;
        if have < needed {
            return Err(GpuError::Unsupported {
                adapter: gpu.summary.to_string(),
                what: format!("bind {needed} storage buffers per shader stage (it allows {have})"),
            });
        }
        gpu.scoped("raster", || {
            let view = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("raster view"),
                entries: &[
                    uniform(0, false),
                    storage(1),
                    storage(2),
                    storage(3),
                    storage(4),
                    storage(5),
                    storage(6),
                    storage(7),
                    storage(8),
                    storage(9),
                    storage(10),
                    storage(11),
                    storage(12),
                    uniform(13, false),
                ],
            });
            let mesh = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("raster mesh"),
                entries: &[storage(0), storage(1), storage(2), storage(3)],
            });
            let draw = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("raster draw"),
                entries: &[uniform(0, true)],
            });
            let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("raster"),
                bind_group_layouts: &[Some(&view), Some(&mesh), Some(&draw)],
                immediate_size: 0,
            });
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("raster.wgsl"),
                source: wgpu::ShaderSource::Wgsl(raster_source().into()),
            });
            Layouts { view, mesh, draw, pipeline, module, pipelines: Mutex::new(HashMap::new()) }
        })
    }

    /// The pipeline drawing into `target` with `features` (a motion-vector target when asked).
    pub fn pipeline(
        &self,
        gpu: &GpuContext,
        target: Target,
        features: Features,
    ) -> Result<wgpu::RenderPipeline, GpuError> {
        let mut pipelines = self.pipelines.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(p) = pipelines.get(&(target, features)) {
            return Ok(p.clone());
        }
        let p = self.build(gpu, target, features)?;
        pipelines.insert((target, features), p.clone());
        Ok(p)
    }

    fn build(&self, gpu: &GpuContext, target: Target, features: Features) -> Result<wgpu::RenderPipeline, GpuError> {
        let motion = features.motion;
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        let constants = [
            ("SHADOWS", flag(features.shadows)),
            ("AREA_LIGHTS", flag(features.area_lights)),
            ("VERTEX_LIGHTING", flag(features.vertex_lighting)),
            ("MOTION", flag(features.motion)),
            ("TEXTURES", flag(features.textures)),
            ("CUTOUTS", flag(features.cutouts)),
            ("IMAGE_BASED", flag(features.image_based)),
            ("TEXTURE_PART_SHIFT", candela_engine::texture::gpu::part_shift(gpu) as f64),
            ("TEXTURE_POOL_SPLIT", flag(features.split_texture_pool)),
        ];
        let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
        let blend = features.blending.then_some(wgpu::BlendState::ALPHA_BLENDING);
        let color = Some(wgpu::ColorTargetState { format: target.format(), blend, write_mask: wgpu::ColorWrites::ALL });
        // The nearest opaque surface owns a pixel's motion: a blended one writes none.
        let motion_writes = if features.blending { wgpu::ColorWrites::empty() } else { wgpu::ColorWrites::ALL };
        let motion_target =
            Some(wgpu::ColorTargetState { format: target.motion_format(), blend: None, write_mask: motion_writes });
        let targets = [color, motion_target];
        let targets = if motion { &targets[..] } else { &targets[..1] };
        gpu.scoped("raster", || {
            gpu.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("raster"),
                layout: Some(&self.pipeline),
                vertex: wgpu::VertexState {
                    module: &self.module,
                    entry_point: Some("vs_main"),
                    compilation_options: options.clone(),
                    buffers: &[],
                },
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    // Counter-clockwise in NDC is front-facing, as on the CPU; one-sided
                    // materials discard back faces in the fragment stage (materials vary per
                    // draw, culling is per pipeline).
                    front_face: wgpu::FrontFace::Ccw,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    // Reversed Z: nearer is greater, cleared to 0 (the far plane).
                    depth_write_enabled: Some(!features.blending),
                    depth_compare: Some(wgpu::CompareFunction::Greater),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState { count: target.samples, ..Default::default() },
                fragment: Some(wgpu::FragmentState {
                    module: &self.module,
                    entry_point: Some("fs_main"),
                    compilation_options: options.clone(),
                    targets,
                }),
                multiview_mask: None,
                cache: None,
            })
        })
    }
}
