//! A mesh as the GPU passes read it: positions and normals as packed xyz f32 triples, uvs as
//! packed pairs, and indices three u32 per triangle (the `positions`, `normals`, `uvs` and
//! `indices` storage buffers of the raster and shadow shaders, which pull vertices by index).

use glam::Vec3;

use super::Mesh;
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
