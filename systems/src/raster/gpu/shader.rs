//! The raster shader as one WGSL module: the engine's shared BRDF, light, shadow-filter,
//! texture-filter and map-frame modules, the pass's per-light kernels (`raster/lighting.wgsl`)
//! and image-based lighting (`raster/image_based.wgsl`), then `raster.wgsl`.

use candela_engine::texture::gpu::pool_declarations;
use candela_engine::wgsl::{BSDF, ENVIRONMENT_FRAME, LIGHTS, SHADOW_FILTER, TEXTURE, assemble};

use crate::raster::image_based::IMAGE_BASED_WGSL;
use crate::raster::lighting::LIGHTING_WGSL;

pub const RASTER_WGSL: &str = include_str!("raster.wgsl");

/// The whole raster module's source.
pub fn raster_source() -> String {
    let pool = pool_declarations(0, [9, 10, 11, 12]);
    assemble(
        &[&BSDF, &LIGHTS, &SHADOW_FILTER, &TEXTURE, &ENVIRONMENT_FRAME],
        &[&pool, LIGHTING_WGSL, IMAGE_BASED_WGSL, RASTER_WGSL],
    )
}

/// Image-based lighting with what it needs (the texture pool at bindings 0–3 of group 0), then
/// `kernel`: for tests that run `ibl_reflected` against `ImageBasedSource::reflected`.
pub fn image_based_source(kernel: &str) -> String {
    let pool = pool_declarations(0, [0, 1, 2, 3]);
    assemble(&[&BSDF, &TEXTURE, &ENVIRONMENT_FRAME], &[&pool, IMAGE_BASED_WGSL, kernel])
}

/// The per-light kernels with what they need, then `kernel`: for tests that run them against
/// `punctual_reflected` and `area_reflected`.
pub fn lighting_source(kernel: &str) -> String {
    assemble(&[&BSDF, &LIGHTS], &[LIGHTING_WGSL, kernel])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn module() -> naga::Module {
        crate::wgsl::validate(&raster_source())
    }

    /// The records the host writes byte by byte have the sizes naga lays their WGSL structs out
    /// with (the layout test of hand-written GPU records).
    #[test]
    fn host_records_match_the_wgsl_layouts() {
        use candela_engine::light::gpu::*;
        use candela_engine::material::gpu::GPU_MATERIAL_SIZE;
        use candela_engine::shadow::gpu::{GPU_SHADOW_LIGHT_SIZE, GPU_SHADOW_MAP_SIZE};
        let module = module();
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layouts");
        let size_of = |name: &str| {
            let (handle, _) = module.types.iter().find(|(_, t)| t.name.as_deref() == Some(name)).expect(name);
            layouter[handle].size as usize
        };
        for (name, host) in [
            ("Material", GPU_MATERIAL_SIZE),
            ("TextureRef", candela_engine::texture::gpu::GPU_TEXTURE_REF_SIZE),
            ("Punctual", GPU_PUNCTUAL_SIZE),
            ("EmissiveTriangle", GPU_EMISSIVE_TRIANGLE_SIZE),
            ("Emitter", GPU_EMITTER_SIZE),
            ("ShadowLight", GPU_SHADOW_LIGHT_SIZE),
            ("ShadowMap", GPU_SHADOW_MAP_SIZE),
            ("Draw", super::super::DRAW_UNIFORM_SIZE as usize),
            ("View", super::super::VIEW_UNIFORM_SIZE),
            ("ImageBased", super::super::IMAGE_BASED_SIZE),
        ] {
            assert_eq!(size_of(name), host, "{name}");
        }
    }

    /// The per-light kernels validate alone: they read no binding.
    #[test]
    fn the_light_kernels_need_no_binding() {
        crate::wgsl::validate(&lighting_source(""));
    }

    /// Image-based lighting validates with the texture pool alone.
    #[test]
    fn image_based_lighting_needs_only_the_pool() {
        crate::wgsl::validate(&image_based_source(""));
    }

    /// The raster module parses and validates with naga, with no adapter.
    #[test]
    fn the_raster_shader_validates() {
        module();
    }
}
