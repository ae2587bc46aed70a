//! Shader checks that need no GPU: every WGSL module the passes build is parsed and validated by
//! naga in a unit test, so shader errors surface wherever the tests run.

/// Parses and validates `source` as one WGSL module, panicking with naga's report (file, line
/// and the offending span) if it is not valid. Returns the module for layout checks.
#[cfg(test)]
pub fn validate(source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    module
}

#[cfg(test)]
mod tests {
    /// The engine's WGSL twins that no pass shader includes yet parse and validate on their own.
    #[test]
    fn the_engine_modules_validate() {
        super::validate(candela_engine::sampling::RNG_WGSL);
        let warp = [candela_engine::material::gpu::BSDF_WGSL, candela_engine::sampling::warp::WARP_WGSL];
        super::validate(&warp.join("\n"));
    }
}
