//! WGSL modules and their assembly: each twin of Rust math is a `WgslModule` that names the
//! modules it needs, and `assemble` writes a shader's source from the modules it uses — each
//! once, every module after the ones it needs, the prelude first — in this one place, instead of
//! each pass concatenating files in an order it must know. (WGSL has no includes; module-scope
//! declarations may come in any order, so the order is for readers of the assembled source.)
//!
//! Enum tags and constants that Rust and WGSL share are checked through naga where the Rust
//! twin is (`material::gpu`, `texture::gpu` tests), not copied on trust.

/// One WGSL source file and the modules whose declarations it uses.
#[derive(Debug)]
pub struct WgslModule {
    pub name: &'static str,
    pub source: &'static str,
    pub needs: &'static [&'static WgslModule],
}

/// Constants and helpers every shader starts with (`prelude.wgsl`).
pub static PRELUDE: WgslModule = WgslModule { name: "prelude", source: include_str!("prelude.wgsl"), needs: &[] };
/// The BRDFs and the material records (`material/bsdf.wgsl`).
pub static BSDF: WgslModule = WgslModule { name: "bsdf", source: crate::material::gpu::BSDF_WGSL, needs: &[&PRELUDE] };
/// Warps from the unit square (`sampling/warp.wgsl`).
pub static WARP: WgslModule = WgslModule { name: "warp", source: crate::sampling::warp::WARP_WGSL, needs: &[&PRELUDE] };
/// BSDF sampling for the tracer (`material/scatter.wgsl`).
pub static SCATTER: WgslModule =
    WgslModule { name: "scatter", source: crate::material::gpu::SCATTER_WGSL, needs: &[&BSDF, &WARP] };
/// The counter-based generator (`sampling/rng.wgsl`).
pub static RNG: WgslModule = WgslModule { name: "rng", source: crate::sampling::RNG_WGSL, needs: &[] };
/// Per-pixel sample streams (`sampling/sampler.wgsl`).
pub static SAMPLER: WgslModule = WgslModule { name: "sampler", source: crate::sampling::SAMPLER_WGSL, needs: &[&RNG] };
/// Light arriving at a point (`light/lights.wgsl`).
pub static LIGHTS: WgslModule =
    WgslModule { name: "lights", source: crate::light::gpu::LIGHTS_WGSL, needs: &[&PRELUDE] };
/// Shadow-map lookups (`shadow/filter.wgsl`; the shader declares the shadow tables).
pub static SHADOW_FILTER: WgslModule =
    WgslModule { name: "shadow filter", source: crate::shadow::gpu::SHADOW_FILTER_WGSL, needs: &[&PRELUDE] };
/// Texture filters and `material_at` (`texture/texture.wgsl`; the shader declares the pool).
pub static TEXTURE: WgslModule =
    WgslModule { name: "texture", source: crate::texture::gpu::TEXTURE_WGSL, needs: &[&BSDF] };
/// A piecewise-constant 2D distribution (`sampling/distribution2d.wgsl`; the shader defines
/// `distribution_value`).
pub static DISTRIBUTION2D: WgslModule =
    WgslModule { name: "distribution2d", source: crate::sampling::DISTRIBUTION2D_WGSL, needs: &[] };
/// An equirectangular map's frame (`light/environment_frame.wgsl`).
pub static ENVIRONMENT_FRAME: WgslModule =
    WgslModule { name: "environment frame", source: crate::light::ENVIRONMENT_FRAME_WGSL, needs: &[&PRELUDE] };
/// An environment map (`light/environment.wgsl`; the shader declares `environment_word` and
/// the texture pool).
pub static ENVIRONMENT: WgslModule = WgslModule {
    name: "environment",
    source: crate::light::ENVIRONMENT_WGSL,
    needs: &[&PRELUDE, &TEXTURE, &DISTRIBUTION2D, &ENVIRONMENT_FRAME],
};
/// Display mapping (`image/tonemap.wgsl`).
pub static TONEMAP: WgslModule = WgslModule { name: "tonemap", source: crate::image::TONEMAP_WGSL, needs: &[&PRELUDE] };

/// The source of a shader made of `modules` (with everything they need) followed by the
/// shader's own `tail` sources.
pub fn assemble(modules: &[&'static WgslModule], tail: &[&str]) -> String {
    fn visit(m: &'static WgslModule, seen: &mut Vec<&'static str>, out: &mut Vec<&'static str>) {
        if seen.contains(&m.name) {
            return;
        }
        seen.push(m.name);
        for need in m.needs {
            visit(need, seen, out);
        }
        out.push(m.source);
    }
    let (mut seen, mut parts) = (Vec::new(), Vec::new());
    visit(&PRELUDE, &mut seen, &mut parts);
    for &m in modules {
        visit(m, &mut seen, &mut parts);
    }
    parts.into_iter().chain(tail.iter().copied()).collect::<Vec<_>>().join("\n")
}

/// The scalar constants `module` (assembled with its needs, and `globals`: the declarations a
/// module leaves to its shader) declares, by name, as f64, for tests that hold Rust's tags and
/// tolerances to WGSL's.
#[cfg(test)]
pub(crate) fn constants(module: &'static WgslModule, globals: &str) -> std::collections::HashMap<String, f64> {
    let source = assemble(&[module], &[globals]);
    let parsed = naga::front::wgsl::parse_str(&source).unwrap_or_else(|e| panic!("{}", e.emit_to_string(&source)));
    parsed
        .constants
        .iter()
        .filter_map(|(_, c)| {
            let value = match parsed.global_expressions[c.init] {
                naga::Expression::Literal(naga::Literal::U32(v)) => v as f64,
                naga::Expression::Literal(naga::Literal::I32(v)) => v as f64,
                naga::Expression::Literal(naga::Literal::F32(v)) => v as f64,
                _ => return None,
            };
            Some((c.name.clone()?, value))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modules_come_once_and_after_what_they_need() {
        let source = assemble(&[&SCATTER, &TEXTURE, &BSDF], &["// tail"]);
        let at = |m: &WgslModule| source.find(m.source).unwrap_or_else(|| panic!("{} missing", m.name));
        assert_eq!(source.matches(PRELUDE.source).count(), 1);
        assert_eq!(source.matches(BSDF.source).count(), 1);
        assert!(at(&PRELUDE) < at(&BSDF) && at(&BSDF) < at(&SCATTER) && at(&WARP) < at(&SCATTER));
        assert!(at(&BSDF) < at(&TEXTURE));
        assert!(source.ends_with("// tail"));
    }
}
