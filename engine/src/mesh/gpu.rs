//! A mesh as the GPU passes read it: positions and normals as packed xyz f32 triples, uvs as
//! packed pairs, and indices three u32 per triangle (the `positions`, `normals`, `uvs` and
//! `indices` storage buffers of the raster and shadow shaders, which pull vertices by index),
//! and `GpuMeshes`, which keeps them on the device once for both passes.

use std::collections::HashMap;
use std::sync::Arc;

use glam::Vec3;

use super::Mesh;
use crate::assets::{Assets, Handle};
use crate::backend::{GpuContext, GpuError};
use crate::gpu_bytes::GpuBytes;

/// Bytes of one packed element (an xyz triple or a triangle's indices): the least a storage
/// binding of them holds.
pub const GPU_TRIPLE_SIZE: usize = 12;

fn triples(v: &[Vec3]) -> GpuBytes {
    let mut out = GpuBytes::with_capacity(v.len() * GPU_TRIPLE_SIZE);
    for p in v {
        out.f32s(&[p.x, p.y, p.z]);
    }
    out
}

impl Mesh {
    pub fn gpu_positions(&self) -> GpuBytes {
        triples(self.positions())
    }

    pub fn gpu_normals(&self) -> GpuBytes {
        triples(self.normals())
    }

    pub fn gpu_uvs(&self) -> GpuBytes {
        let mut out = GpuBytes::with_capacity(self.uvs().len() * 8);
        for uv in self.uvs() {
            out.f32s(&[uv.x, uv.y]);
        }
        out
    }

    pub fn gpu_indices(&self) -> GpuBytes {
        let mut out = GpuBytes::with_capacity(self.triangles().len() * GPU_TRIPLE_SIZE);
        for t in self.triangles() {
            out.u32s(t);
        }
        out
    }
}

/// A mesh on one device: the four storage buffers the GPU passes pull vertices from.
#[derive(Debug)]
pub struct GpuMesh {
    pub positions: wgpu::Buffer,
    pub normals: wgpu::Buffer,
    pub uvs: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub triangles: u32,
}

/// Every mesh the GPU passes draw, uploaded once per device and shared by them (the raster and
/// shadow passes bind the same buffers), re-uploaded only when its asset changes
/// (`Assets::changed_at`).
#[derive(bevy_ecs::resource::Resource, Debug, Default)]
pub struct GpuMeshes {
    device: Option<Arc<GpuContext>>,
    /// Mesh asset index → (the asset's change tick when uploaded, the buffers).
    meshes: HashMap<usize, (u64, Arc<GpuMesh>)>,
}

/// What `GpuMeshes::get` uploaded, for the report of the pass that asked first.
#[derive(Debug, Default, Clone, Copy)]
pub struct MeshUploads {
    pub meshes: u64,
    pub bytes: u64,
}

impl GpuMeshes {
    /// `handle`'s mesh (`mesh`, from `assets`) on `gpu`, uploaded if it is not there yet or its
    /// asset changed since.
    pub fn get(
        &mut self,
        gpu: &Arc<GpuContext>,
        assets: &Assets<Mesh>,
        handle: Handle<Mesh>,
        uploads: &mut MeshUploads,
    ) -> Result<Arc<GpuMesh>, GpuError> {
        if !self.device.as_ref().is_some_and(|d| Arc::ptr_eq(d, gpu)) {
            self.meshes.clear();
            self.device = Some(gpu.clone());
        }
        let tick = assets.changed_at(handle);
        if let Some((uploaded, mesh)) = self.meshes.get(&handle.index())
            && *uploaded == tick
        {
            return Ok(mesh.clone());
        }
        let gpu_mesh = Arc::new(GpuMesh::new(gpu, assets.get(handle), uploads)?);
        self.meshes.insert(handle.index(), (tick, gpu_mesh.clone()));
        Ok(gpu_mesh)
    }
}

impl GpuMesh {
    /// `mesh` uploaded to `gpu` (counted in `uploads`).
    pub fn new(gpu: &GpuContext, mesh: &Mesh, uploads: &mut MeshUploads) -> Result<GpuMesh, GpuError> {
        let (positions, normals, uvs, indices) =
            (mesh.gpu_positions(), mesh.gpu_normals(), mesh.gpu_uvs(), mesh.gpu_indices());
        gpu.check_buffer("a mesh's positions", positions.len() as u64)?;
        gpu.check_buffer("a mesh's indices", indices.len() as u64)?;
        uploads.meshes += 1;
        uploads.bytes += (positions.len() + normals.len() + uvs.len() + indices.len()) as u64;
        Ok(GpuMesh {
            positions: gpu.storage_with("positions", &positions.0, GPU_TRIPLE_SIZE),
            normals: gpu.storage_with("normals", &normals.0, GPU_TRIPLE_SIZE),
            uvs: gpu.storage_with("uvs", &uvs.0, 8),
            indices: gpu.storage_with("indices", &indices.0, GPU_TRIPLE_SIZE),
            triangles: mesh.triangles().len() as u32,
        })
    }
}
