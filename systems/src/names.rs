//! The lowercase names the command line and the sweep's knobs give to the engine's choices: one
//! table each, so `--integrator whitted` and `--knob integrator=whitted` cannot disagree.

use candela_engine::components::{AntiAliasing, Integrator, ShadowFilter};
use candela_engine::frame::BvhBuild;
use candela_engine::sampling::SamplerKind;
use candela_engine::texture::TextureFilter;

pub const INTEGRATORS: [(&str, Integrator); 3] =
    [("path", Integrator::Path), ("whitted", Integrator::Whitted), ("direct", Integrator::Direct)];

pub const SAMPLERS: [(&str, SamplerKind); 3] =
    [("independent", SamplerKind::Independent), ("stratified", SamplerKind::Stratified), ("sobol", SamplerKind::Sobol)];

/// TAA with the default blend; a scene file can choose another.
pub const ANTI_ALIASING: [(&str, AntiAliasing); 3] = [
    ("none", AntiAliasing::None),
    ("fxaa", AntiAliasing::Fxaa),
    ("taa", AntiAliasing::Taa { blend: AntiAliasing::DEFAULT_TAA_BLEND }),
];

/// `none` is brute force: every ray tests every primitive (for timing).
pub const BVH_BUILDS: [(&str, BvhBuild); 3] =
    [("sah", BvhBuild::Sah), ("median", BvhBuild::Median), ("none", BvhBuild::BruteForce)];

/// `pcss` takes the light's size from the scene, or `shadow::overrides`' fallbacks.
pub const SHADOW_FILTERS: [(&str, ShadowFilter); 3] =
    [("hard", ShadowFilter::Hard), ("pcf", ShadowFilter::DEFAULT_PCF), ("pcss", ShadowFilter::DEFAULT_PCSS)];

/// The notes' progression, in order.
pub const TEXTURE_FILTERS: [(&str, TextureFilter); 5] = {
    const fn entry(f: TextureFilter) -> (&'static str, TextureFilter) {
        (f.name(), f)
    }
    use TextureFilter::*;
    [entry(Nearest), entry(Bilinear), entry(Trilinear), entry(Anisotropic), entry(Ewa)]
};

/// The value `name` stands for in `table`.
pub fn named<T: Copy>(table: &[(&str, T)], name: &str) -> Option<T> {
    table.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
}

/// The names of `table`, in order.
pub fn names<T>(table: &[(&'static str, T)]) -> Vec<&'static str> {
    table.iter().map(|&(n, _)| n).collect()
}
