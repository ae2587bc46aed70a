//! The raster pass on wgpu: the same draws, lights, shadow maps and view as the CPU twin
//! (`raster/cpu`), drawn by the GPU's rasterizer with `raster.wgsl`, read back into the
//! camera's film.
//!
//! What stays on the device between frames: the shadow tables of last frame's views (reused
//! while the shadow pass reuses its maps) and the pipelines; the vertex pool (`GpuMeshes`), the
//! material table (`GpuMaterials`) and the texture pool (`GpuTextures`) are the engine's,
//! shared with the shadow and trace passes. Lights and per-draw transforms are written each
//! frame; the report counts every upload.

mod pipeline;
pub mod shader;

use std::sync::Arc;

use candela_engine::backend::{GpuContext, GpuError, Readback};
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::image::Film;
use candela_engine::light::gpu::{
    GPU_EMISSIVE_TRIANGLE_SIZE, GPU_EMITTER_SIZE, GPU_PUNCTUAL_SIZE, NO_SHADOW, write_emissive_triangle, write_emitter,
    write_punctual,
};
use candela_engine::material::{Material, ShadingFrequency};
use candela_engine::mesh::gpu::{MeshSlice, PoolBindGroup, VertexPool};
use candela_engine::shadow::LightShadow;
use candela_engine::shadow::gpu::{DepthWords, GPU_SHADOW_LIGHT_SIZE, GPU_SHADOW_MAP_SIZE, ShadowTables};
use candela_engine::texture::gpu::{TextureLayout, TexturePool};
use glam::{Mat3, Vec2, Vec3};

use self::pipeline::{DEPTH_FORMAT, Features, Layouts, Target};
use super::image_based::ImageBasedSource;
use super::{Draw, DrawnView, Eye, Lighting, View};

/// Bytes of the WGSL `Draw` uniform (two mat4, a mat3x3 of three 16-byte columns, two u32,
/// rounded up to the struct's 16-byte alignment).
const DRAW_UNIFORM_SIZE: u64 = 192;
/// Bytes of the WGSL `View` uniform: three mat4 and three vec4.
const VIEW_UNIFORM_SIZE: usize = 240;
/// Bytes of the WGSL `ImageBased` uniform (`image_based.wgsl`).
const IMAGE_BASED_SIZE: usize = 288;

/// Upload counts of one frame, for the report.
#[derive(Debug, Default, Clone, Copy)]
pub struct Uploads {
    /// Views whose shadow tables were already on the device.
    pub shadow_tables_reused: u64,
    pub bytes: u64,
    /// Of `bytes`: the depths of shadow maps in host memory (those the CPU rendered).
    pub shadow_depth_bytes: u64,
    /// Depths of maps the GPU shadow pass rendered, copied into the tables on the device.
    pub shadow_depth_bytes_copied: u64,
}

/// A view's shadow tables on the device (`shadow_lights`, `shadow_maps`, `shadow_depths`,
/// `shadow_pattern`), with the maps they hold, in record order.
#[derive(Debug)]
struct ShadowBuffers {
    sources: Vec<Arc<LightShadow>>,
    buffers: [wgpu::Buffer; 4],
}

impl ShadowBuffers {
    fn holds(&self, sources: &[Arc<LightShadow>]) -> bool {
        self.sources.len() == sources.len() && self.sources.iter().zip(sources).all(|(a, b)| Arc::ptr_eq(a, b))
    }
}

/// Every distinct shadow-map set `lights` uses, in the order of their records (punctual lights,
/// then emitters).
fn shadow_sources(lights: &Lighting) -> Vec<Arc<LightShadow>> {
    let mut sources: Vec<Arc<LightShadow>> = Vec::new();
    let used = lights.punctual.iter().map(|p| &p.shadow).chain(lights.area.iter().map(|a| &a.shadow));
    for shadow in used.flatten() {
        if !sources.iter().any(|s| Arc::ptr_eq(s, shadow)) {
            sources.push(shadow.clone());
        }
    }
    sources
}

/// The record index of a light's maps among `sources` (`NO_SHADOW` for none).
fn shadow_record(sources: &[Arc<LightShadow>], shadow: &Option<Arc<LightShadow>>) -> u32 {
    shadow.as_ref().map_or(NO_SHADOW, |s| sources.iter().position(|x| Arc::ptr_eq(x, s)).expect("listed") as u32)
}

/// What the GPU raster pass keeps between frames, for one device.
#[derive(Debug)]
pub struct GpuRaster {
    gpu: Arc<GpuContext>,
    layouts: Arc<Layouts>,
    /// The bind group of the engine's vertex pool.
    pool_group: PoolBindGroup,
    /// Shadow tables used last frame, and this frame so far.
    shadows_before: Vec<Arc<ShadowBuffers>>,
    shadows_now: Vec<Arc<ShadowBuffers>>,
}

/// The frame's materials, and the engine's material table and texture pool on the device.
#[derive(Debug, Clone, Copy)]
pub struct Surfaces<'a> {
    pub materials: &'a [Material],
    pub material_table: &'a wgpu::Buffer,
    pub texture_pool: &'a TexturePool,
    /// Where each texture asset's records start in the pool.
    pub texture_layout: &'a TextureLayout,
}

/// The pipelines one view draws with: the opaque one, the blending one if a draw blends, and
/// which draws do.
struct Pipelines<'a> {
    opaque: &'a wgpu::RenderPipeline,
    blending: Option<&'a wgpu::RenderPipeline>,
    blended: &'a [bool],
}

impl GpuRaster {
    pub fn new(gpu: Arc<GpuContext>) -> Result<GpuRaster, GpuError> {
        let layouts = gpu.shared(|| Layouts::new(&gpu))?;
        Ok(GpuRaster {
            gpu,
            layouts,
            pool_group: PoolBindGroup::default(),
            shadows_before: Vec::new(),
            shadows_now: Vec::new(),
        })
    }

    /// Starts a frame: last frame's shadow tables stay candidates for reuse, older ones go.
    pub fn begin_frame(&mut self) {
        self.shadows_before = std::mem::take(&mut self.shadows_now);
    }

    /// The device's tables of `sources`: last frame's (or an earlier view's) when they hold the
    /// same maps, else uploaded.
    fn shadow_buffers(
        &mut self,
        sources: Vec<Arc<LightShadow>>,
        uploads: &mut Uploads,
    ) -> Result<Arc<ShadowBuffers>, GpuError> {
        if let Some(found) = self.shadows_now.iter().chain(&self.shadows_before).find(|b| b.holds(&sources)) {
            let found = found.clone();
            uploads.shadow_tables_reused += 1;
            if !self.shadows_now.iter().any(|b| Arc::ptr_eq(b, &found)) {
                self.shadows_now.push(found.clone());
            }
            return Ok(found);
        }
        let tables = ShadowTables::new(&sources, Some(&self.gpu));
        self.gpu.check_buffer("the shadow maps", tables.depth_words() as u64 * 4)?;
        let buffers = [
            self.storage("shadow lights", &tables.lights, GPU_SHADOW_LIGHT_SIZE, uploads),
            self.storage("shadow maps", &tables.maps, GPU_SHADOW_MAP_SIZE, uploads),
            self.depth_array(&tables, uploads),
            self.storage("shadow pattern", &tables.pattern, 8, uploads),
        ];
        let made = Arc::new(ShadowBuffers { sources, buffers });
        self.shadows_now.push(made.clone());
        Ok(made)
    }

    /// The depth array of `tables` on the device: the words of host maps written, those of
    /// device maps copied there.
    fn depth_array(&self, tables: &ShadowTables, uploads: &mut Uploads) -> wgpu::Buffer {
        let device = &self.gpu.device;
        let array = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadow depths"),
            size: tables.depth_words().max(1) as u64 * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder =
            device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("shadow depths") });
        for (first, words) in &tables.depths {
            let offset = *first as u64 * 4;
            match words {
                DepthWords::Host(bytes) => {
                    self.gpu.queue.write_buffer(&array, offset, &bytes.0);
                    uploads.bytes += bytes.len() as u64;
                    uploads.shadow_depth_bytes += bytes.len() as u64;
                }
                DepthWords::Device(map) => {
                    encoder.copy_buffer_to_buffer(map, 0, &array, offset, map.size());
                    uploads.shadow_depth_bytes_copied += map.size();
                }
            }
        }
        self.gpu.queue.submit([encoder.finish()]);
        array
    }

    fn storage(&self, label: &str, bytes: &GpuBytes, element: usize, uploads: &mut Uploads) -> wgpu::Buffer {
        uploads.bytes += bytes.len().max(element) as u64;
        self.gpu.storage_with(label, &bytes.0, element)
    }

    /// Draws `view` on the GPU and reads the film (and motion vectors, if asked) back.
    /// `meshes[d]` is `draws[d]`'s slice of the engine's vertex `pool` (`GpuMeshes`).
    pub fn render(
        &mut self,
        view: &View,
        draws: &[Draw],
        (pool, meshes): (&Arc<VertexPool>, &[MeshSlice]),
        surfaces: &Surfaces,
        lights: &Lighting,
        uploads: &mut Uploads,
    ) -> Result<DrawnView, GpuError> {
        let materials = surfaces.materials;
        let gpu = self.gpu.clone();
        if let Some(why) = gpu.lost() {
            return Err(GpuError::Lost(why));
        }
        let samples = self.sample_count(view.msaa)?;
        let view = &View { msaa: samples, ..*view };
        let target = Target::new(&gpu, samples);
        gpu.check_texture("a frame", view.width, view.height)?;
        let pool_group =
            self.pool_group.of(pool, |p| gpu.bind_buffers("vertex pool", &self.layouts.mesh, &p.buffers()));
        let max_emission = materials.iter().map(|m| m.emission.max_element()).fold(0.0, f32::max);
        let output_scale = target.output_scale(max_emission);
        let features = Features {
            shadows: lights.punctual.iter().any(|p| p.shadow.is_some())
                || lights.area.iter().any(|a| a.shadow.is_some()),
            area_lights: !lights.area.is_empty(),
            vertex_lighting: draws.iter().any(|d| materials[d.material as usize].shading != ShadingFrequency::Phong),
            motion: view.motion.is_some(),
            textures: draws.iter().any(|d| materials[d.material as usize].is_textured()),
            cutouts: draws.iter().any(|d| materials[d.material as usize].has_cutout()),
            split_texture_pool: surfaces.texture_pool.split,
            blending: false,
            image_based: lights.image_based.as_ref().is_some_and(|i| i.textures.is_some()),
        };
        let blended: Vec<bool> = draws.iter().map(|d| materials[d.material as usize].blends()).collect();
        let opaque = self.layouts.pipeline(&gpu, target, features)?;
        let blending = blended
            .iter()
            .any(|&b| b)
            .then(|| self.layouts.pipeline(&gpu, target, Features { blending: true, ..features }))
            .transpose()?;
        let pipelines = Pipelines { opaque: &opaque, blending: blending.as_ref(), blended: &blended };
        let sources = shadow_sources(lights);
        let shadows = gpu.scoped("raster", || self.shadow_buffers(sources, uploads))??;
        let result = gpu.scoped("raster", || {
            let inputs = (lights, shadows.as_ref(), surfaces);
            self.encode(view, (draws, &pool_group, meshes), inputs, (target, output_scale), &pipelines, uploads)
        });
        let (readbacks, motion_readback) = result??;
        let pixels = readbacks.finish(&gpu)?;
        let motion = motion_readback.map(|r| r.finish(&gpu)).transpose()?;
        let scale = 1.0 / output_scale;
        let mut film = Film::new(view.width, view.height);
        for (p, rgba) in film.pixels_mut().iter_mut().zip(pixels.chunks_exact(4)) {
            *p = Vec3::new(rgba[0], rgba[1], rgba[2]) * scale;
        }
        if let Some(image_based) = lights.image_based.as_ref().filter(|_| features.image_based) {
            composite_background(&mut film, &pixels, view, image_based);
        }
        let motion = motion.map(|m| {
            m.chunks_exact(2)
                .map(|v| Vec2::new(v[0], v[1]))
                .map(|v| if v.is_finite() { v } else { Vec2::ZERO })
                .collect()
        });
        Ok(DrawnView { film, motion, samples })
    }

    /// The MSAA count to draw `asked` with: itself where the adapter has it; else an error, or
    /// under `--backend auto` the nearest count it has (ties to the larger).
    fn sample_count(&self, asked: u32) -> Result<u32, GpuError> {
        let supported = self.gpu.sample_counts(Target::new(&self.gpu, asked).format());
        if supported.contains(&asked) {
            return Ok(asked);
        }
        if !self.gpu.adapts {
            return Err(GpuError::Unsupported {
                adapter: self.gpu.summary.to_string(),
                what: format!("draw with MSAA {asked} (it offers {supported:?})"),
            });
        }
        let distance = |n: u32| (n.ilog2() as i32 - asked.ilog2() as i32).abs();
        Ok(supported.iter().copied().min_by_key(|&n| (distance(n), std::cmp::Reverse(n))).unwrap_or(1))
    }

    #[allow(clippy::too_many_arguments)] // One view's inputs, as `render` received them.
    fn encode(
        &self,
        view: &View,
        (draws, pool_group, meshes): (&[Draw], &wgpu::BindGroup, &[MeshSlice]),
        (lights, shadows, surfaces): (&Lighting, &ShadowBuffers, &Surfaces),
        (target, output_scale): (Target, f32),
        pipelines: &Pipelines,
        uploads: &mut Uploads,
    ) -> Result<(Readback, Option<Readback>), GpuError> {
        let device = &self.gpu.device;
        let view_group = self.view_bind_group(view, (lights, shadows, surfaces), output_scale, uploads);
        let stride = DRAW_UNIFORM_SIZE.next_multiple_of(device.limits().min_uniform_buffer_offset_alignment as u64);
        let mut draw_bytes = GpuBytes::with_capacity(draws.len() * stride as usize);
        for d in draws {
            let normal_matrix = Mat3::from_mat4(d.world_from_local).inverse().transpose();
            draw_bytes.mat4(&d.world_from_local).mat4(&d.prev_world_from_local);
            for c in [normal_matrix.x_axis, normal_matrix.y_axis, normal_matrix.z_axis] {
                draw_bytes.f32s(&[c.x, c.y, c.z, 0.0]);
            }
            let mirrored = candela_engine::math::mirrors(&d.world_from_local);
            draw_bytes.u32s(&[d.material, mirrored as u32]).pad_to(stride as usize);
        }
        // A view with no draws still binds one draw's worth.
        draw_bytes.0.resize(draw_bytes.len().max(stride as usize), 0);
        uploads.bytes += draw_bytes.len() as u64;
        let draw_buffer = self.gpu.buffer_with("draws", wgpu::BufferUsages::UNIFORM, &draw_bytes.0);
        let draw_group = self.gpu.dynamic_uniform_group("draw", &self.layouts.draw, &draw_buffer, DRAW_UNIFORM_SIZE);
        let texture = |label: &str, format: wgpu::TextureFormat, samples: u32, copy: bool| {
            let usage = if copy { wgpu::TextureUsages::COPY_SRC } else { wgpu::TextureUsages::empty() };
            self.gpu.render_target(label, (view.width, view.height), format, samples, usage)
        };
        let multisampled = target.samples > 1;
        let color = texture("color", target.format(), target.samples, !multisampled);
        let resolved = multisampled.then(|| texture("resolved", target.format(), 1, true));
        let depth = texture("depth", DEPTH_FORMAT, target.samples, false);
        let motion = view.motion.map(|_| texture("motion", target.motion_format(), target.samples, !multisampled));
        let motion_resolved =
            view.motion.filter(|_| multisampled).map(|_| texture("motion resolved", target.motion_format(), 1, true));
        let views = |t: &wgpu::Texture| t.create_view(&Default::default());
        let (color_view, resolved_view, depth_view) = (views(&color), resolved.as_ref().map(views), views(&depth));
        let (motion_view, motion_resolved_view) = (motion.as_ref().map(views), motion_resolved.as_ref().map(views));
        fn attachment<'t>(
            view: &'t wgpu::TextureView,
            resolve: Option<&'t wgpu::TextureView>,
        ) -> Option<wgpu::RenderPassColorAttachment<'t>> {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        }
        let mut attachments = vec![attachment(&color_view, resolved_view.as_ref())];
        if let Some(m) = &motion_view {
            attachments.push(attachment(m, motion_resolved_view.as_ref()));
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("raster") });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("raster"),
                color_attachments: &attachments,
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations { load: wgpu::LoadOp::Clear(0.0), store: wgpu::StoreOp::Discard }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipelines.opaque);
            pass.set_bind_group(0, &view_group, &[]);
            pass.set_bind_group(1, pool_group, &[]);
            // The draws come opaque first, then blended back to front (`camera_draws`).
            let mut blending = false;
            for (d, slice) in meshes.iter().enumerate() {
                if slice.triangles == 0 {
                    continue;
                }
                if let (true, false, Some(p)) = (pipelines.blended[d], blending, pipelines.blending) {
                    pass.set_pipeline(p);
                    blending = true;
                }
                pass.set_bind_group(2, &draw_group, &[(d as u64 * stride) as u32]);
                pass.draw(slice.vertex_range(), 0..1);
            }
        }
        let film_source = resolved.as_ref().unwrap_or(&color);
        let film = Readback::record(&self.gpu, &mut encoder, film_source, target.format());
        let motion = motion_resolved
            .as_ref()
            .or(motion.as_ref())
            .map(|t| Readback::record(&self.gpu, &mut encoder, t, target.motion_format()));
        self.gpu.queue.submit([encoder.finish()]);
        Ok((film, motion))
    }

    /// Group 0: the view uniform, the materials, the lights and their shadow tables, the texture
    /// pool.
    fn view_bind_group(
        &self,
        view: &View,
        (lights, shadows, surfaces): (&Lighting, &ShadowBuffers, &Surfaces),
        output_scale: f32,
        uploads: &mut Uploads,
    ) -> wgpu::BindGroup {
        let shadow_index = |s: &Option<Arc<LightShadow>>| shadow_record(&shadows.sources, s);
        let mut punctual = GpuBytes::new();
        for source in &lights.punctual {
            write_punctual(&mut punctual, &source.light, shadow_index(&source.shadow), source.diffuse_only);
        }
        let (mut emitters, mut triangles) = (GpuBytes::new(), GpuBytes::new());
        let mut first = 0u32;
        for emitter in &lights.area {
            let tris = &emitter.triangles;
            write_emitter(&mut emitters, first, tris.len() as u32, shadow_index(&emitter.shadow));
            for t in tris {
                write_emissive_triangle(&mut triangles, t);
            }
            first += tris.len() as u32;
        }
        let (eye, eye_w) = match view.eye {
            Eye::Point(p) => (p, 1.0),
            Eye::Direction(d) => (d, 0.0),
        };
        let (unjittered, previous) = view
            .motion
            .map_or((view.clip_from_world, view.clip_from_world), |m| (m.clip_from_world, m.prev_clip_from_world));
        let mut uniform = GpuBytes::new();
        uniform.mat4(&view.clip_from_world).mat4(&previous).mat4(&unjittered);
        uniform.f32s(&[eye.x, eye.y, eye.z, eye_w]);
        // A map that is no texture asset lights as ambient light of its mean radiance.
        let fallback = lights.image_based.as_ref().filter(|i| i.textures.is_none()).map(|i| i.mean_radiance());
        let a = lights.ambient + fallback.unwrap_or(Vec3::ZERO);
        uniform.f32s(&[a.x, a.y, a.z, output_scale]);
        uniform.u32s(&[lights.punctual.len() as u32, lights.area.len() as u32, view.width, view.height]);
        debug_assert_eq!(uniform.len(), VIEW_UNIFORM_SIZE);
        let uniform = self.gpu.buffer_with("view", wgpu::BufferUsages::UNIFORM, &uniform.0);
        let image_based = image_based_record(lights.image_based.as_ref(), surfaces.texture_layout);
        uploads.bytes += image_based.len() as u64;
        let image_based = self.gpu.buffer_with("image-based light", wgpu::BufferUsages::UNIFORM, &image_based.0);
        let buffers = [
            self.storage("punctual lights", &punctual, GPU_PUNCTUAL_SIZE, uploads),
            self.storage("emitters", &emitters, GPU_EMITTER_SIZE, uploads),
            self.storage("emissive triangles", &triangles, GPU_EMISSIVE_TRIANGLE_SIZE, uploads),
        ];
        let bound: Vec<&wgpu::Buffer> = [&uniform, surfaces.material_table]
            .into_iter()
            .chain(&buffers)
            .chain(&shadows.buffers)
            .chain(&surfaces.texture_pool.parts)
            .chain([&image_based])
            .collect();
        self.gpu.bind_buffers("view", &self.layouts.view, &bound)
    }
}

/// The `ImageBased` record of `image_based.wgsl` (its layout is written there): all zero, and
/// so off, without a map the GPU can read.
pub fn image_based_record(source: Option<&ImageBasedSource>, layout: &TextureLayout) -> GpuBytes {
    let mut out = GpuBytes::new();
    match source.and_then(|s| s.textures.as_ref().map(|t| (s, t))) {
        None => {
            out.0.resize(IMAGE_BASED_SIZE, 0);
        }
        Some((source, (rungs, dfg))) => {
            let light = &source.light;
            out.u32s(&[1, layout.of(*dfg).0, light.settings().multiscatter as u32, 0]);
            let mut words = [0u32; 8];
            for (w, rung) in words.iter_mut().zip(rungs) {
                *w = layout.of(*rung).0;
            }
            out.u32s(&words);
            let m = Mat3::from_quat(source.map_from_world);
            for c in [m.x_axis, m.y_axis, m.z_axis] {
                out.f32s(&[c.x, c.y, c.z, 0.0]);
            }
            out.f32s(&[light.intensity(), 0.0, 0.0, 0.0]);
            for c in light.irradiance_coefficients().0 {
                out.f32s(&[c.x, c.y, c.z, 0.0]);
            }
            let (d, solid_angle, l) =
                light.sun().map_or((Vec3::ZERO, 0.0, Vec3::ZERO), |s| (s.direction, s.solid_angle, s.radiance));
            out.f32s(&[d.x, d.y, d.z, solid_angle, l.x, l.y, l.z, 0.0]);
        }
    }
    debug_assert_eq!(out.len(), IMAGE_BASED_SIZE);
    out
}

/// The map behind what the GPU drew: the film's alpha is the drawn coverage after the resolve
/// (cleared to 0, opaque fragments write 1, blending composites alpha "over"), so each pixel
/// gains (1 − coverage) times the map along the ray through its centre — the CPU's per-sample
/// background, to within the map's change across one pixel.
fn composite_background(film: &mut Film, rgba: &[f32], view: &View, image_based: &ImageBasedSource) {
    let world_from_clip = view.clip_from_world.inverse();
    let width = view.width as usize;
    for (i, (p, texel)) in film.pixels_mut().iter_mut().zip(rgba.chunks_exact(4)).enumerate() {
        let uncovered = (1.0 - texel[3]).clamp(0.0, 1.0);
        if uncovered > 0.0 {
            let centre = Vec2::new((i % width) as f32 + 0.5, (i / width) as f32 + 0.5);
            *p += image_based.background(view.ray_direction(&world_from_clip, centre)) * uncovered;
        }
    }
}
