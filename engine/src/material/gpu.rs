//! Materials as the GPU reads them: the 160-byte `Material` record of `bsdf.wgsl` (64 bytes of
//! parameters, then the base and specular colour slots' `TextureRef`s), written field by field in little-endian order (a hand-checked layout: bytemuck's derives emit `unsafe impl`,
//! which this crate forbids). `gpu_layout` tests check the sizes against naga's own layout of
//! the WGSL struct.

use glam::Vec3;

use super::{Material, ShadingFrequency, Surface};
use crate::gpu_bytes::GpuBytes;
use crate::texture::gpu::{GPU_TEXTURE_REF_SIZE, TextureLayout, write_texture_ref};

/// The WGSL source of the BRDFs (`bsdf.wgsl`), to be prepended to shaders that shade.
pub const BSDF_WGSL: &str = include_str!("bsdf.wgsl");

/// The WGSL source of BSDF sampling for the tracer (`scatter.wgsl`); it needs `BSDF_WGSL` and
/// `sampling::warp::WARP_WGSL` before it.
pub const SCATTER_WGSL: &str = include_str!("scatter.wgsl");

/// Bytes per material record.
pub const GPU_MATERIAL_SIZE: usize = 64 + 2 * GPU_TEXTURE_REF_SIZE;

impl Material {
    /// Appends this material's `Material` record (see `bsdf.wgsl` for the fields by surface);
    /// `textures` places its textures in the pool (empty for an untextured material).
    pub fn write_gpu(&self, out: &mut GpuBytes, textures: &TextureLayout) {
        let (kind, a, b) = match self.surface {
            Surface::Black => (0, [0.0; 4], [0.0; 4]),
            Surface::Diffuse(d) => (1, rgb(d.albedo, 0.0), [0.0; 4]),
            Surface::BlinnPhong(p) => (2, rgb(p.diffuse, p.shininess), rgb(p.specular, 0.0)),
            Surface::Conductor(c) => (3, rgb(c.eta, c.ggx.alpha_x), rgb(c.k, c.ggx.alpha_y)),
            Surface::Dielectric(d) => (4, [d.ior, d.ggx.alpha_x, d.ggx.alpha_y, 0.0], [0.0; 4]),
            Surface::Pbr(p) => (5, rgb(p.base_color, p.metallic), [p.roughness, 0.0, 0.0, 0.0]),
        };
        let shading = match self.shading {
            ShadingFrequency::Flat => 0,
            ShadingFrequency::Gouraud => 1,
            ShadingFrequency::Phong => 2,
        };
        out.u32s(&[kind, shading, self.two_sided as u32, 0]);
        out.f32s(&rgb(self.emission, 0.0));
        out.f32s(&a);
        out.f32s(&b);
        // The emission slot has no texture on the GPU yet: scenes cannot give one (validation).
        debug_assert!(self.textures.emission.is_none(), "emission textures are refused when scenes load");
        write_texture_ref(out, self.textures.base.as_ref(), textures);
        write_texture_ref(out, self.textures.specular.as_ref(), textures);
    }
}

fn rgb(c: Vec3, w: f32) -> [f32; 4] {
    [c.x, c.y, c.z, w]
}
