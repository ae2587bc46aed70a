//! The raster shader as one WGSL module: the engine's shared BRDF, light and shadow-filter
//! sources, then `raster.wgsl` (WGSL has no includes; the parts are concatenated in this order,
//! each declaring what the later ones use).

use candela_engine::light::gpu::LIGHTS_WGSL;
use candela_engine::material::gpu::BSDF_WGSL;
use candela_engine::shadow::gpu::SHADOW_FILTER_WGSL;

pub const RASTER_WGSL: &str = include_str!("raster.wgsl");

/// The whole raster module's source.
pub fn raster_source() -> String {
    [BSDF_WGSL, LIGHTS_WGSL, SHADOW_FILTER_WGSL, RASTER_WGSL].join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every WGSL module parses and validates with naga, with no adapter: shader errors show up
    /// wherever the tests run, GPU or not.
    #[test]
    fn the_raster_shader_validates() {
        let source = raster_source();
        let module = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
    }
}
