//! Shader checks that need no GPU: every WGSL module the passes build is parsed and validated by
//! naga in a unit test, so shader errors surface wherever the tests run.

/// Parses and validates `source` as one WGSL module, panicking with naga's report (file, line
/// and the offending span) if it is not valid. Returns the module for layout checks.
#[cfg(test)]
pub fn validate(source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    // What the Vulkan backend will do with it: naga's SPIR-V writer has failed (panicked) on
    // valid modules, which only a Vulkan adapter would otherwise show.
    let constants = naga::back::PipelineConstants::default();
    let (overridden, info) = naga::back::pipeline_constants::process_overrides(&module, &info, None, &constants)
        .unwrap_or_else(|e| panic!("overrides: {e}"));
    naga::back::spv::write_vec(&overridden, &info, &naga::back::spv::Options::default(), None)
        .unwrap_or_else(|e| panic!("SPIR-V: {e}"));
    module
}

#[cfg(test)]
mod tests {
    /// Every engine WGSL module validates with what it names as its needs alone (the shadow and
    /// texture filters read globals the shader declares, and are validated in the passes'
    /// shaders), so a module that uses something it does not name fails here.
    #[test]
    fn the_engine_modules_validate() {
        use candela_engine::wgsl::*;
        for module in [&PRELUDE, &BSDF, &WARP, &SCATTER, &RNG, &SAMPLER, &LIGHTS, &TONEMAP] {
            super::validate(&assemble(&[module], &[]));
        }
    }
}
