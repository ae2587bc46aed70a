//! Meshes as the GPU passes read them: one vertex pool per device (`GpuMeshes`), shared by the
//! raster, shadow and trace passes. Every mesh is a slice of the same storage buffers —
//! positions as packed xyz f32 triples, normals as frames (two vec4s a vertex: the normal, then the
//! tangent and bitangent sign of `mesh::tangents`), uvs as two vec4s a vertex (sets 0 and 1,
//! `uv_pair`, then the vertex colour, white without), and indices three u32
//! per triangle that name vertices of the whole pool (a slice's own indices plus its first
//! vertex) — so a pass binds the pool once and draws a mesh as the vertex range of its
//! triangles (`MeshSlice::vertex_range`), and the tracer reads a hit's normals and uvs from
//! the triangle it hit (`MeshSlice::first_triangle` + the triangle's index).
//!
//! A mesh goes up once per device, when a pass first asks for it, and again only when its
//! asset changes (`Assets::changed_at`). The pool grows by doubling: the new buffers get the
//! old contents by a copy on the device, so slices keep their place and nothing is uploaded
//! twice. A changed mesh's new data goes to the end; what it leaves is reclaimed at the start
//! of a frame (`compact_vertex_pool`, in Prepare, before any pass holds a slice) once it is as
//! much as the live data, by rebuilding the pool from the live meshes. That moves slices:
//! `layout` counts rebuilds, so a pass that wrote slice offsets into its own records knows to
//! rewrite them.

use std::collections::HashMap;
use std::ops::Range;
use std::sync::Arc;

use glam::{Vec2, Vec3, Vec4};

use super::{Mesh, uv_pair};
use crate::assets::{Assets, Handle};
use crate::backend::{GpuContext, GpuError};
use crate::gpu_bytes::GpuBytes;

/// Bytes of a vertex in each attribute buffer, and of a triangle's indices.
const POSITION_SIZE: u64 = 12;
const NORMAL_SIZE: u64 = 32;
const UV_SIZE: u64 = 32;
const TRIANGLE_SIZE: u64 = 12;
/// The smallest pool, in vertices and triangles: small scenes never grow it.
const MIN_CAPACITY: u32 = 1 << 12;

/// Bytes `vertices` and `triangles` take in the pool's buffers.
fn pool_bytes(vertices: u32, triangles: u32) -> u64 {
    vertices as u64 * (POSITION_SIZE + NORMAL_SIZE + UV_SIZE) + triangles as u64 * TRIANGLE_SIZE
}

/// Where one mesh lies in the pool.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshSlice {
    pub first_vertex: u32,
    pub vertices: u32,
    pub first_triangle: u32,
    pub triangles: u32,
}

impl MeshSlice {
    /// The `vertex_index` range that draws the slice's triangles (three per triangle, pulled
    /// by index from the pool).
    pub fn vertex_range(&self) -> Range<u32> {
        3 * self.first_triangle..3 * (self.first_triangle + self.triangles)
    }
}

/// The vertex data of one mesh, borrowed: what the pool stores of it.
#[derive(Clone, Copy, Debug)]
pub struct MeshData<'a> {
    pub positions: &'a [Vec3],
    pub normals: &'a [Vec3],
    pub uvs: &'a [Vec2],
    pub uvs1: Option<&'a [Vec2]>,
    pub tangents: &'a [Vec4],
    pub colors: Option<&'a [Vec4]>,
    pub triangles: &'a [[u32; 3]],
}

impl<'a> MeshData<'a> {
    pub fn of(mesh: &'a Mesh) -> MeshData<'a> {
        MeshData {
            positions: mesh.positions(),
            normals: mesh.normals(),
            uvs: mesh.uvs(),
            uvs1: mesh.uvs1(),
            tangents: mesh.tangents(),
            colors: mesh.colors(),
            triangles: mesh.triangles(),
        }
    }

    fn vertices(&self) -> u32 {
        self.positions.len() as u32
    }

    fn bytes(&self) -> u64 {
        pool_bytes(self.vertices(), self.triangles.len() as u32)
    }
}

/// What the pool stores a mesh under: an asset of the scene, or data a caller without assets
/// keys itself (tests, benches).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshKey {
    Asset(usize),
    Own(usize),
}

/// The pool's buffers on one device. Replaced (a new `Arc`) when the pool grows; bind groups
/// made from it stay valid for the slices they were made with.
#[derive(Debug)]
pub struct VertexPool {
    pub positions: wgpu::Buffer,
    pub normals: wgpu::Buffer,
    pub uvs: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    vertex_capacity: u32,
    triangle_capacity: u32,
}

impl VertexPool {
    fn new(gpu: &GpuContext, vertex_capacity: u32, triangle_capacity: u32) -> Result<VertexPool, GpuError> {
        let (v, t) = (vertex_capacity as u64, triangle_capacity as u64);
        gpu.check_buffer("the vertex pool's positions", v * POSITION_SIZE)?;
        gpu.check_buffer("the vertex pool's indices", t * TRIANGLE_SIZE)?;
        let buffer = |label, size| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            })
        };
        Ok(VertexPool {
            positions: buffer("pool positions", v * POSITION_SIZE),
            normals: buffer("pool normals", v * NORMAL_SIZE),
            uvs: buffer("pool uvs", v * UV_SIZE),
            indices: buffer("pool indices", t * TRIANGLE_SIZE),
            vertex_capacity,
            triangle_capacity,
        })
    }

    /// The buffers in binding order: positions, normals, indices, uvs.
    pub fn buffers(&self) -> [&wgpu::Buffer; 4] {
        [&self.positions, &self.normals, &self.indices, &self.uvs]
    }

    /// Writes `mesh` at `slice`.
    fn write(&self, gpu: &GpuContext, slice: MeshSlice, mesh: MeshData) {
        let mut positions = GpuBytes::with_capacity(mesh.positions.len() * POSITION_SIZE as usize);
        let mut normals = GpuBytes::with_capacity(mesh.normals.len() * NORMAL_SIZE as usize);
        let mut uvs = GpuBytes::with_capacity(mesh.uvs.len() * UV_SIZE as usize);
        for (i, ((p, n), t)) in mesh.positions.iter().zip(mesh.normals).zip(mesh.tangents).enumerate() {
            positions.f32s(&p.to_array());
            normals.f32s(&n.extend(0.0).to_array()).f32s(&t.to_array());
            let color = mesh.colors.map_or(Vec4::ONE, |c| c[i]);
            uvs.f32s(&uv_pair(mesh.uvs, mesh.uvs1, i).to_array()).f32s(&color.to_array());
        }
        let mut indices = GpuBytes::with_capacity(mesh.triangles.len() * TRIANGLE_SIZE as usize);
        for t in mesh.triangles {
            indices.u32s(&t.map(|i| i + slice.first_vertex));
        }
        let v = slice.first_vertex as u64;
        for (buffer, size, bytes) in [
            (&self.positions, POSITION_SIZE, &positions),
            (&self.normals, NORMAL_SIZE, &normals),
            (&self.uvs, UV_SIZE, &uvs),
        ] {
            if !bytes.0.is_empty() {
                gpu.queue.write_buffer(buffer, v * size, &bytes.0);
            }
        }
        if !indices.0.is_empty() {
            gpu.queue.write_buffer(&self.indices, slice.first_triangle as u64 * TRIANGLE_SIZE, &indices.0);
        }
    }

    /// Copies the first `vertices` and `triangles` of `self` into `to`, on the device.
    fn copy_into(&self, gpu: &GpuContext, to: &VertexPool, vertices: u32, triangles: u32) {
        let mut encoder = gpu.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pool") });
        let (v, t) = (vertices as u64, triangles as u64);
        for (from, into, bytes) in [
            (&self.positions, &to.positions, v * POSITION_SIZE),
            (&self.normals, &to.normals, v * NORMAL_SIZE),
            (&self.uvs, &to.uvs, v * UV_SIZE),
            (&self.indices, &to.indices, t * TRIANGLE_SIZE),
        ] {
            if bytes > 0 {
                encoder.copy_buffer_to_buffer(from, 0, into, 0, bytes);
            }
        }
        gpu.queue.submit([encoder.finish()]);
    }
}

/// A pass's bind group of the pool, made again only when the pool is a new one (it grew, or
/// the device changed): the raster and shadow passes keep one each, of their own layouts.
#[derive(Debug, Default)]
pub struct PoolBindGroup(Option<(Arc<VertexPool>, wgpu::BindGroup)>);

impl PoolBindGroup {
    /// The group of `pool`, made by `make` when the one kept is of another pool.
    pub fn of(&mut self, pool: &Arc<VertexPool>, make: impl FnOnce(&VertexPool) -> wgpu::BindGroup) -> wgpu::BindGroup {
        if let Some((bound, group)) = &self.0
            && Arc::ptr_eq(bound, pool)
        {
            return group.clone();
        }
        let group = make(pool);
        self.0 = Some((pool.clone(), group.clone()));
        group
    }
}

/// What the pool uploaded for a pass, for its report.
#[derive(Debug, Default, Clone, Copy)]
pub struct MeshUploads {
    /// Meshes written into the pool.
    pub meshes: u64,
    pub bytes: u64,
    /// Bytes the pool moved on the device when it grew.
    pub bytes_copied_on_device: u64,
}

/// The per-device vertex pool: every mesh the GPU passes read, each once (see the module).
#[derive(bevy_ecs::resource::Resource, Debug, Default)]
pub struct GpuMeshes {
    device: Option<Arc<GpuContext>>,
    pool: Option<Arc<VertexPool>>,
    /// Vertices and triangles in use (live and left by changed meshes).
    used: (u32, u32),
    /// Of `used`, what changed meshes left behind.
    dead: (u32, u32),
    /// Each stored mesh: its change tick when written, and where.
    slices: HashMap<MeshKey, (u64, MeshSlice)>,
    /// Rebuilds so far (slices moved); growth by copying keeps it.
    layout: u64,
}

impl GpuMeshes {
    /// `handle`'s mesh in the pool on `gpu`, written if it is not there yet or its asset
    /// changed since.
    pub fn get(
        &mut self,
        gpu: &Arc<GpuContext>,
        assets: &Assets<Mesh>,
        handle: Handle<Mesh>,
        uploads: &mut MeshUploads,
    ) -> Result<MeshSlice, GpuError> {
        let mesh = MeshData::of(assets.get(handle));
        self.slice_of(gpu, MeshKey::Asset(handle.index()), assets.changed_at(handle), mesh, uploads)
    }

    /// The slice of the mesh stored under `key` at change tick `tick`, writing `mesh` there if
    /// the pool holds no such slice. (A rebuild needs every live mesh's data again, so it
    /// happens only from `get`, whose assets hold them: `slice_of` grows by copying.)
    pub fn slice_of(
        &mut self,
        gpu: &Arc<GpuContext>,
        key: MeshKey,
        tick: u64,
        mesh: MeshData,
        uploads: &mut MeshUploads,
    ) -> Result<MeshSlice, GpuError> {
        self.use_device(gpu);
        match self.slices.get(&key) {
            Some(&(written, slice)) if written == tick => return Ok(slice),
            Some(&(_, old)) => {
                self.dead.0 += old.vertices;
                self.dead.1 += old.triangles;
            }
            None => {}
        }
        let needed = (self.used.0 as u64 + mesh.vertices() as u64, self.used.1 as u64 + mesh.triangles.len() as u64);
        if needed.0 > u32::MAX as u64 || needed.1 > u32::MAX as u64 {
            return Err(GpuError::Unsupported {
                adapter: gpu.summary.to_string(),
                what: format!("hold {} vertices and {} triangles in one vertex pool (u32 indices)", needed.0, needed.1),
            });
        }
        let capacity = self.pool.as_ref().map_or((0, 0), |p| (p.vertex_capacity, p.triangle_capacity));
        if needed.0 > capacity.0 as u64 || needed.1 > capacity.1 as u64 {
            self.grow(gpu, (needed.0 as u32, needed.1 as u32), uploads)?;
        }
        let slice = MeshSlice {
            first_vertex: self.used.0,
            vertices: mesh.vertices(),
            first_triangle: self.used.1,
            triangles: mesh.triangles.len() as u32,
        };
        self.pool.as_ref().expect("grown").write(gpu, slice, mesh);
        self.used = (self.used.0 + slice.vertices, self.used.1 + slice.triangles);
        self.slices.insert(key, (tick, slice));
        uploads.meshes += 1;
        uploads.bytes += mesh.bytes();
        Ok(slice)
    }

    /// A pool with room for `needed` (doubling, capped at what one binding holds), holding
    /// what the current one does.
    fn grow(&mut self, gpu: &GpuContext, needed: (u32, u32), uploads: &mut MeshUploads) -> Result<(), GpuError> {
        let max_binding = gpu.device.limits().max_storage_buffer_binding_size;
        let room = |needed: u32, element: u64| {
            let most = (max_binding / element).min(u32::MAX as u64) as u32;
            needed.max(MIN_CAPACITY).checked_next_power_of_two().unwrap_or(u32::MAX).min(most).max(needed)
        };
        let grown = VertexPool::new(gpu, room(needed.0, POSITION_SIZE), room(needed.1, TRIANGLE_SIZE))?;
        if let Some(old) = &self.pool {
            old.copy_into(gpu, &grown, self.used.0, self.used.1);
            uploads.bytes_copied_on_device += pool_bytes(self.used.0, self.used.1);
        }
        self.pool = Some(Arc::new(grown));
        Ok(())
    }

    /// Forgets another device's pool.
    fn use_device(&mut self, gpu: &Arc<GpuContext>) {
        if !self.device.as_ref().is_some_and(|d| Arc::ptr_eq(d, gpu)) {
            *self = GpuMeshes { device: Some(gpu.clone()), layout: self.layout + 1, ..GpuMeshes::default() };
        }
    }

    /// The pool's buffers on `gpu` (an empty pool where no mesh is stored yet), to bind.
    pub fn pool_on(&mut self, gpu: &Arc<GpuContext>, uploads: &mut MeshUploads) -> Result<Arc<VertexPool>, GpuError> {
        self.use_device(gpu);
        if self.pool.is_none() {
            self.grow(gpu, (0, 0), uploads)?;
        }
        Ok(self.pool.clone().expect("grown"))
    }

    /// Counts rebuilds that moved slices: a pass that keeps slice offsets in its own records
    /// rewrites them when this changes.
    pub fn layout(&self) -> u64 {
        self.layout
    }

    /// Vertices and triangles the pool holds, and of them what changed meshes left unused.
    pub fn occupancy(&self) -> ((u32, u32), (u32, u32)) {
        (self.used, self.dead)
    }

    /// Rebuilds the pool from the live meshes of `assets` when changed meshes left at least as
    /// much unused as is live (every stored mesh must be an asset: own meshes are not
    /// rebuilt, so a pool holding any is left as it is). Slices move; `layout` changes.
    pub fn compact(
        &mut self,
        gpu: &Arc<GpuContext>,
        assets: &Assets<Mesh>,
        uploads: &mut MeshUploads,
    ) -> Result<(), GpuError> {
        let live = (self.used.0 - self.dead.0, self.used.1 - self.dead.1);
        let wasteful = self.dead.0 > 0 && (self.dead.0 >= live.0 || self.dead.1 >= live.1);
        let stored: Option<Vec<usize>> = self
            .slices
            .keys()
            .map(|k| match k {
                MeshKey::Asset(index) => Some(*index),
                MeshKey::Own(_) => None,
            })
            .collect();
        let Some(mut stored) = stored.filter(|_| wasteful) else { return Ok(()) };
        stored.sort_unstable();
        self.pool = None;
        self.used = (0, 0);
        self.dead = (0, 0);
        self.slices.clear();
        self.layout += 1;
        self.grow(gpu, live, uploads)?;
        for handle in stored.into_iter().filter_map(|index| assets.handle_at(index)) {
            self.get(gpu, assets, handle, uploads)?;
        }
        Ok(())
    }
}

/// Prepare's upkeep of the pool: rebuilt from the live meshes when changed meshes left as much
/// unused as is live (see the module). Runs before any pass takes a slice for the frame.
pub fn compact_vertex_pool(
    backend: bevy_ecs::system::Res<crate::backend::Backend>,
    assets: bevy_ecs::system::Res<Assets<Mesh>>,
    mut pool: bevy_ecs::system::ResMut<GpuMeshes>,
    mut report: bevy_ecs::system::ResMut<crate::frame::FrameReport>,
) {
    let Some(gpu) = backend.gpu() else { return };
    if let Err(e) = pool.compact(gpu, &assets, &mut MeshUploads::default()) {
        report.errors.push(format!("the vertex pool: {e}"));
    }
}
