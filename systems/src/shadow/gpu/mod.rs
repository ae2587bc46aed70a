//! Shadow depth maps on wgpu: the twin of `shadow/cpu.rs`, behind the same call
//! (`render_depth(view, casters) → DepthMap`), so the pass's fitting, culling, reuse and
//! reporting are the same code on both backends. `depth.wgsl` stores linear depth along each
//! texel's ray, as the CPU does, and the map's nearest depth after its texels. The map stays on
//! the device (`DepthMap::on_device`): the GPU raster pass copies it into its tables there, and
//! only a tool that looks at the depths on the host reads it back.

use std::sync::Arc;

use candela_engine::backend::gpu::buffer_entry;
use candela_engine::backend::{GpuContext, GpuError};
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::mesh::gpu::{GpuMeshes, MeshData, MeshKey, MeshSlice, MeshUploads, PoolBindGroup, VertexPool};
use candela_engine::shadow::{DepthMap, ShadowProjection, ShadowView};
use candela_engine::texture::gpu::{TEXTURE_POOL_PARTS, TexturePool, part_shift, pool_declarations};
use candela_engine::wgsl::{TEXTURE, assemble};

use super::Caster;

pub const DEPTH_WGSL: &str = include_str!("depth.wgsl");
const CUTOUT_WGSL: &str = include_str!("cutout.wgsl");

/// The cut-out depth shader's source: `depth.wgsl` with the texture filters, the material
/// records, the pool (group 3, after the materials and the uvs) and `cutout.wgsl`.
fn cutout_source() -> String {
    let pool = pool_declarations(3, [2, 3, 4, 5]);
    assemble(&[&TEXTURE], &[&pool, DEPTH_WGSL, CUTOUT_WGSL])
}

/// Bytes of a caster's uniform record (`Caster` in depth.wgsl): its placement and material.
const CASTER_SIZE: u64 = 80;

/// Per-device layouts and the pipelines (`GpuContext::shared`).
#[derive(Debug)]
struct Pipeline {
    view: wgpu::BindGroupLayout,
    mesh: wgpu::BindGroupLayout,
    caster: wgpu::BindGroupLayout,
    /// The cut-out depth pass's surfaces: the material table, the pool's uvs, the texture pool.
    surfaces: wgpu::BindGroupLayout,
    cutout_layout: wgpu::PipelineLayout,
    pipeline: wgpu::RenderPipeline,
    /// Made on the first cut-out caster: llvmpipe compiles a pipeline when it is made, and
    /// most scenes have none.
    cutout: std::sync::OnceLock<wgpu::RenderPipeline>,
    nearest: wgpu::ComputePipeline,
}

/// The engine's material table and texture pool, which cut-out casters' alpha tests read.
#[derive(Debug, Clone, Copy)]
pub struct CasterSurfaces<'a> {
    pub material_table: &'a wgpu::Buffer,
    pub texture_pool: &'a TexturePool,
}

/// Invocations of `nearest_depth` per workgroup (its `@workgroup_size`).
const NEAREST_GROUP: u32 = 256;
/// Words each `nearest_depth` invocation folds (at most; the grid is capped).
const NEAREST_RUN: u32 = 64;

fn entry(binding: u32, ty: wgpu::BufferBindingType, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    buffer_entry(binding, wgpu::ShaderStages::VERTEX_FRAGMENT, ty, dynamic)
}

impl Pipeline {
    fn new(gpu: &GpuContext) -> Result<Pipeline, GpuError> {
        let device = &gpu.device;
        let storage = wgpu::BufferBindingType::Storage { read_only: true };
        gpu.scoped("shadow", || {
            let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
                device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(label), entries })
            };
            let depths = wgpu::BufferBindingType::Storage { read_only: false };
            // The depths are written by the fragment stage only (vertex-stage writes are an
            // optional feature).
            let depths = buffer_entry(1, wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE, depths, false);
            let uniform = buffer_entry(
                0,
                wgpu::ShaderStages::VERTEX_FRAGMENT | wgpu::ShaderStages::COMPUTE,
                wgpu::BufferBindingType::Uniform,
                false,
            );
            let view = layout("shadow view", &[uniform, depths]);
            let mesh = layout("shadow mesh", &[entry(0, storage, false), entry(1, storage, false)]);
            let caster = layout("shadow caster", &[entry(0, wgpu::BufferBindingType::Uniform, true)]);
            let surfaces: Vec<_> = (0..2 + TEXTURE_POOL_PARTS as u32).map(|b| entry(b, storage, false)).collect();
            let surfaces = layout("shadow cut-out surfaces", &surfaces);
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("depth.wgsl"),
                source: wgpu::ShaderSource::Wgsl(DEPTH_WGSL.into()),
            });
            let pipeline_layout = |label, groups: &[Option<&wgpu::BindGroupLayout>]| {
                device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some(label),
                    bind_group_layouts: groups,
                    immediate_size: 0,
                })
            };
            let plain = pipeline_layout("shadow", &[Some(&view), Some(&mesh), Some(&caster)]);
            let cutout_layout =
                pipeline_layout("shadow cut-out", &[Some(&view), Some(&mesh), Some(&caster), Some(&surfaces)]);
            let pipeline = depth_pipeline(device, &plain, &module, ("vs_main", "fs_main"), &Default::default());
            let nearest_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("shadow nearest"),
                bind_group_layouts: &[Some(&view)],
                immediate_size: 0,
            });
            let nearest = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("shadow nearest"),
                layout: Some(&nearest_layout),
                module: &module,
                entry_point: Some("nearest_depth"),
                compilation_options: Default::default(),
                cache: None,
            });
            Pipeline {
                view,
                mesh,
                caster,
                surfaces,
                cutout_layout,
                pipeline,
                cutout: std::sync::OnceLock::new(),
                nearest,
            }
        })
    }

    /// The cut-out casters' pipeline, made on first use.
    fn cutout(&self, gpu: &GpuContext) -> &wgpu::RenderPipeline {
        self.cutout.get_or_init(|| {
            let module = gpu.device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("cutout.wgsl"),
                source: wgpu::ShaderSource::Wgsl(cutout_source().into()),
            });
            // Split reads are right for an unsplit pool too (every word is in part 0).
            let constants = [("TEXTURE_PART_SHIFT", part_shift(gpu) as f64), ("TEXTURE_POOL_SPLIT", 1.0)];
            let options = wgpu::PipelineCompilationOptions { constants: &constants, ..Default::default() };
            depth_pipeline(&gpu.device, &self.cutout_layout, &module, ("vs_cutout", "fs_cutout"), &options)
        })
    }
}

/// A depth pipeline of `module`'s `(vertex, fragment)` entry points.
fn depth_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    (vertex, fragment): (&str, &str),
    options: &wgpu::PipelineCompilationOptions,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("shadow"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vertex),
            compilation_options: options.clone(),
            buffers: &[],
        },
        // Both faces cast, as on the CPU.
        primitive: wgpu::PrimitiveState { cull_mode: None, ..Default::default() },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fragment),
            compilation_options: options.clone(),
            targets: &[],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The GPU shadow renderer's state for one device: the pipeline and the bind group of the
/// engine's vertex pool (`GpuMeshes`, the raster and trace passes' too).
#[derive(Debug)]
pub struct GpuShadows {
    gpu: Arc<GpuContext>,
    pipeline: Arc<Pipeline>,
    /// The bind group of the pool it draws from.
    pool_group: PoolBindGroup,
    /// A pool of its own for casters given without the engine's (`render_depth`), keyed by
    /// `Caster::mesh_id`.
    own: GpuMeshes,
}

impl GpuShadows {
    pub fn new(gpu: Arc<GpuContext>) -> Result<GpuShadows, GpuError> {
        let pipeline = gpu.shared(|| Pipeline::new(&gpu))?;
        Ok(GpuShadows { gpu, pipeline, pool_group: PoolBindGroup::default(), own: GpuMeshes::default() })
    }

    /// `view`'s depth map of `casters`, each caster's mesh put in this renderer's own pool
    /// (once per `mesh_id`): for callers without the engine's (tests).
    /// Cut-out casters need the engine's material table and texture pool: they are refused.
    pub fn render_depth(&mut self, view: ShadowView, casters: &[Caster]) -> Result<DepthMap, GpuError> {
        if casters.iter().any(|c| c.cutout.is_some()) {
            let what = "draw a cut-out caster's shadow without the engine's material table".into();
            return Err(GpuError::Unsupported { adapter: self.gpu.summary.to_string(), what });
        }
        let mut uploads = MeshUploads::default();
        let slices = casters
            .iter()
            .map(|c| self.own.slice_of(&self.gpu, MeshKey::Own(c.mesh_id), 0, MeshData::of(c.mesh), &mut uploads))
            .collect::<Result<Vec<_>, _>>()?;
        let pool = self.own.pool_on(&self.gpu, &mut uploads)?;
        self.render_depth_of(view, casters, (&pool, &slices), None)
    }

    /// `view`'s depth map of `casters`, on the device; `slices[c]` is caster c's mesh in
    /// `pool`; `surfaces` what cut-out casters read (required where there is one).
    pub fn render_depth_of(
        &mut self,
        view: ShadowView,
        casters: &[Caster],
        (pool, slices): (&Arc<VertexPool>, &[MeshSlice]),
        surfaces: Option<CasterSurfaces>,
    ) -> Result<DepthMap, GpuError> {
        let gpu = self.gpu.clone();
        if let Some(why) = gpu.lost() {
            return Err(GpuError::Lost(why));
        }
        let res = view.resolution;
        gpu.check_texture("a shadow map", res, res)?;
        let layout = &self.pipeline.mesh;
        let group = self.pool_group.of(pool, |p| gpu.bind_buffers("shadow pool", layout, &[&p.positions, &p.indices]));
        // The texels and the nearest depth after them.
        let bytes = (res as u64 * res as u64 + 1) * 4;
        gpu.check_buffer(&format!("a {res}² shadow map"), bytes)?;
        let cutout_group = match surfaces {
            Some(s) if casters.iter().any(|c| c.cutout.is_some()) => {
                let bound: Vec<&wgpu::Buffer> =
                    [s.material_table, &pool.uvs].into_iter().chain(&s.texture_pool.parts).collect();
                Some(gpu.bind_buffers("shadow cut-out surfaces", &self.pipeline.surfaces, &bound))
            }
            _ => None,
        };
        let depths =
            gpu.scoped("shadow", || self.encode(&view, (&group, slices), casters, cutout_group.as_ref(), bytes))?;
        let triangles = casters.iter().map(|c| c.mesh.triangles().len() as u64).sum();
        Ok(DepthMap::on_device(view, gpu, depths, triangles))
    }

    /// Records and submits the map's draws and its nearest-depth reduction; returns the buffer
    /// the map is in (`DeviceDepth`'s layout).
    fn encode(
        &self,
        view: &ShadowView,
        (pool_group, slices): (&wgpu::BindGroup, &[MeshSlice]),
        casters: &[Caster],
        cutout_group: Option<&wgpu::BindGroup>,
        bytes: u64,
    ) -> wgpu::Buffer {
        let device = &self.gpu.device;
        let (size, perspective) = match view.projection {
            ShadowProjection::Orthographic { half_size, .. } => (half_size, 0.0),
            ShadowProjection::Perspective { tan_half_fov, .. } => (tan_half_fov, 1.0),
        };
        let mut uniform = GpuBytes::new();
        uniform.mat4(&view.clip_from_world()).mat4(&glam::Mat4::from(view.view_from_world));
        uniform.f32s(&[size, perspective, view.resolution as f32, 0.0]);
        let uniform = self.gpu.buffer_with("shadow view", wgpu::BufferUsages::UNIFORM, &uniform.0);
        let stride = CASTER_SIZE.next_multiple_of(device.limits().min_uniform_buffer_offset_alignment as u64);
        let mut transforms = GpuBytes::with_capacity(casters.len().max(1) * stride as usize);
        for c in casters {
            let material = c.cutout.map_or(0, |k| k.material_id as u32);
            transforms.mat4(&c.world_from_local).u32s(&[material, 0, 0, 0]).pad_to(stride as usize);
        }
        transforms.0.resize(transforms.len().max(stride as usize), 0);
        let transforms = self.gpu.buffer_with("casters", wgpu::BufferUsages::UNIFORM, &transforms.0);
        let depths = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow depths"),
            size: bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let view_group = self.gpu.bind_buffers("shadow view", &self.pipeline.view, &[&uniform, &depths]);
        let caster_group =
            self.gpu.dynamic_uniform_group("shadow casters", &self.pipeline.caster, &transforms, CASTER_SIZE);
        let depth = self.gpu.render_target(
            "shadow z",
            (view.resolution, view.resolution),
            wgpu::TextureFormat::Depth32Float,
            1,
            wgpu::TextureUsages::empty(),
        );
        let depth_view = depth.create_view(&Default::default());
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("shadow") });
        encoder.clear_buffer(&depths, 0, None);
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &view_group, &[]);
            pass.set_bind_group(1, pool_group, &[]);
            // Opaque casters first, then the cut-out ones through their pipeline.
            let cutout = cutout_group.map(|g| (g, self.pipeline.cutout(&self.gpu)));
            for cut in [false, true] {
                let pipeline = match (cut, cutout) {
                    (false, _) => &self.pipeline.pipeline,
                    (true, Some((group, pipeline))) => {
                        pass.set_bind_group(3, group, &[]);
                        pipeline
                    }
                    (true, None) => break,
                };
                pass.set_pipeline(pipeline);
                for (i, (slice, caster)) in slices.iter().zip(casters).enumerate() {
                    if slice.triangles == 0 || caster.cutout.is_some() != cut {
                        continue;
                    }
                    pass.set_bind_group(2, &caster_group, &[(i as u64 * stride) as u32]);
                    pass.draw(slice.vertex_range(), 0..1);
                }
            }
        }
        {
            let texels = view.resolution * view.resolution;
            let groups = texels
                .div_ceil(NEAREST_GROUP * NEAREST_RUN)
                .clamp(1, device.limits().max_compute_workgroups_per_dimension);
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("shadow nearest"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline.nearest);
            pass.set_bind_group(0, &view_group, &[]);
            pass.dispatch_workgroups(groups, 1, 1);
        }
        self.gpu.queue.submit([encoder.finish()]);
        depths
    }
}

#[cfg(test)]
mod tests {
    /// `depth.wgsl`, and the cut-out depth shader, parse and validate with naga, with no
    /// adapter.
    #[test]
    fn the_depth_shaders_validate() {
        crate::wgsl::validate(super::DEPTH_WGSL);
        crate::wgsl::validate(&super::cutout_source());
    }
}
