//! Materials as the GPU reads them: the 528-byte `Material` record of `bsdf.wgsl` (96 bytes of
//! parameters, then a `TextureRef` for each slot of `TextureSlot::ALL`), written field by field in little-endian order (a hand-checked layout: bytemuck's derives emit `unsafe impl`,
//! which this crate forbids). `gpu_layout` tests check the sizes against naga's own layout of
//! the WGSL struct.

use glam::Vec3;

use super::{Material, ShadingFrequency, Surface, TextureSlot};
use crate::gpu_bytes::GpuBytes;
use crate::texture::gpu::{GPU_TEXTURE_REF_SIZE, TextureLayout, write_texture_ref};

/// The WGSL source of the BRDFs (`bsdf.wgsl`), to be prepended to shaders that shade.
pub const BSDF_WGSL: &str = include_str!("bsdf.wgsl");

/// The WGSL source of BSDF sampling for the tracer (`scatter.wgsl`); it needs `BSDF_WGSL` and
/// `sampling::warp::WARP_WGSL` before it.
pub const SCATTER_WGSL: &str = include_str!("scatter.wgsl");

/// The surface tags of `bsdf.wgsl` (`SURFACE_*`), in `Surface`'s order.
pub const SURFACE_TAGS: [(&str, u32); 6] = [
    ("SURFACE_BLACK", 0),
    ("SURFACE_DIFFUSE", 1),
    ("SURFACE_BLINN_PHONG", 2),
    ("SURFACE_CONDUCTOR", 3),
    ("SURFACE_DIELECTRIC", 4),
    ("SURFACE_PBR", 5),
];
/// The shading-frequency tags of `bsdf.wgsl` (`SHADING_*`): flat, Gouraud, Phong.
pub const SHADING_TAGS: [(&str, u32); 3] = [("SHADING_FLAT", 0), ("SHADING_GOURAUD", 1), ("SHADING_PHONG", 2)];

/// Bytes per material record.
pub const GPU_MATERIAL_SIZE: usize = 96 + TextureSlot::ALL.len() * GPU_TEXTURE_REF_SIZE;

impl Material {
    /// Appends this material's `Material` record (see `bsdf.wgsl` for the fields by surface);
    /// `textures` places its textures in the pool (empty for an untextured material).
    pub fn write_gpu(&self, out: &mut GpuBytes, textures: &TextureLayout) {
        let (surface, a, b) = match self.surface {
            Surface::Black => (0, [0.0; 4], [0.0; 4]),
            Surface::Diffuse(d) => (1, rgb(d.albedo, 0.0), [0.0; 4]),
            Surface::BlinnPhong(p) => (2, rgb(p.diffuse, p.shininess), rgb(p.specular, 0.0)),
            Surface::Conductor(c) => (3, rgb(c.eta, c.ggx.alpha_x), rgb(c.k, c.ggx.alpha_y)),
            Surface::Dielectric(d) => (4, [d.ior, d.ggx.alpha_x, d.ggx.alpha_y, 0.0], [0.0; 4]),
            Surface::Pbr(p) => (5, rgb(p.base_color, p.metallic), [p.roughness, 0.0, 0.0, 0.0]),
        };
        let kind = SURFACE_TAGS[surface].1;
        let shading = SHADING_TAGS[match self.shading {
            ShadingFrequency::Flat => 0,
            ShadingFrequency::Gouraud => 1,
            ShadingFrequency::Phong => 2,
        }]
        .1;
        // A material has a normal map or a bump map, not both: one word holds the scale of either.
        let map_scale = if self.textures.get(TextureSlot::Height).is_some() {
            self.textures.bump_scale
        } else {
            self.textures.normal_scale
        };
        out.u32s(&[kind, shading, self.two_sided as u32, map_scale.to_bits()]);
        // emission.w: the occlusion, or with an occlusion map the strength `material_at` turns
        // into it (a textured material is always resolved before the raster reads it).
        let occlusion = if self.textures.get(TextureSlot::Occlusion).is_some() {
            self.textures.occlusion_strength
        } else {
            self.occlusion
        };
        out.f32s(&rgb(self.emission, occlusion));
        out.f32s(&a);
        out.f32s(&b);
        // A conductor's tint on its reflection, a dielectric's on its transmission (white for the
        // others: `tinted` and `material_at` leave it so).
        let tint = match self.surface {
            Surface::Conductor(c) => c.tint,
            Surface::Dielectric(d) => d.tint,
            _ => Vec3::ONE,
        };
        out.f32s(&rgb(tint, 0.0));
        // The cut-out: cutoff (−1: none), alpha factor, and 1 for a blended surface.
        let cutout = self.cutout.map_or([-1.0, 1.0, 0.0], |c| [c.cutoff, c.alpha, c.blend as u32 as f32]);
        out.f32s(&[cutout[0], cutout[1], cutout[2], 0.0]);
        for slot in self.textures.slots() {
            write_texture_ref(out, slot.as_ref(), textures);
        }
    }
}

/// The material table on one device, shared by the raster and trace passes: uploaded when a
/// material changes (`Assets<Material>`'s change tick) or the textures move in the pool.
#[derive(bevy_ecs::resource::Resource, Debug, Default)]
pub struct GpuMaterials {
    current: Option<UploadedTable>,
}

#[derive(Debug)]
struct UploadedTable {
    gpu: std::sync::Arc<crate::backend::GpuContext>,
    /// `Assets::change_tick` and length, and the texture layout, when uploaded.
    version: (u64, usize, TextureLayout),
    buffer: wgpu::Buffer,
}

impl GpuMaterials {
    /// Makes the table current on `gpu`; returns how many materials it uploaded (0 when it
    /// already was).
    pub fn sync(
        &mut self,
        gpu: &std::sync::Arc<crate::backend::GpuContext>,
        materials: &crate::assets::Assets<Material>,
        textures: &TextureLayout,
    ) -> u64 {
        let tick = (materials.change_tick(), materials.len());
        let current = |u: &UploadedTable| {
            std::sync::Arc::ptr_eq(&u.gpu, gpu) && (u.version.0, u.version.1) == tick && u.version.2 == *textures
        };
        // Compared in place: the layout is cloned only for a table uploaded anew.
        if self.current.as_ref().is_some_and(current) {
            return 0;
        }
        let version = (tick.0, tick.1, textures.clone());
        let mut bytes = GpuBytes::with_capacity(materials.len() * GPU_MATERIAL_SIZE);
        for (_, m) in materials.iter() {
            m.write_gpu(&mut bytes, textures);
        }
        let buffer = gpu.storage_with("materials", &bytes.0, GPU_MATERIAL_SIZE);
        self.current = Some(UploadedTable { gpu: gpu.clone(), version, buffer });
        materials.len() as u64
    }

    /// The table (after `sync`).
    pub fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.current.as_ref().map(|u| &u.buffer)
    }
}

fn rgb(c: Vec3, w: f32) -> [f32; 4] {
    [c.x, c.y, c.z, w]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tags `write_gpu` writes are the constants `bsdf.wgsl` compares with (read by naga).
    #[test]
    fn the_tags_are_the_wgsl_ones() {
        let wgsl = crate::wgsl::constants(&crate::wgsl::BSDF, "");
        for (name, tag) in SURFACE_TAGS.iter().chain(&SHADING_TAGS) {
            assert_eq!(wgsl.get(*name).copied(), Some(*tag as f64), "{name}");
        }
        assert_eq!(wgsl["SMOOTH_ALPHA"], super::super::microfacet::SMOOTH_ALPHA as f64);
    }
}
