//! The split-sum's second factor (Karis 2013, "Real Shading in Unreal Engine 4"): the
//! directional albedo of the GGX reflection lobe as a table over the view's cosine μ = n·wo and
//! the perceptual roughness ρ (α = ρ²), split by Schlick's Fresnel F = F0 + (1 − F0)(1 − wo·h)⁵
//! into the part scaled by F0 and the part that is not: E(μ, ρ; F0) = F0·A + B, with
//! A + B the albedo at F0 = 1 and B = ∫ f₁ (1 − wo·h)⁵ cos θi dωi.
//!
//! Computed here, by our own BSDF: the engine's GGX with separable Smith masking (the one the
//! tracer's conductor and the glTF model evaluate), sampled by visible normals with Hammersley
//! points, where each sample's F = 1 weight f·cos/pdf is G1(wi) (`Conductor::sample`'s). So the
//! raster's split sum answers to the tracer's lobe, single-scattering like it; tests check the
//! table against #16's quadrature of the published formulas. The table is a float texture (A in
//! red, B in green; μ across, ρ down), its texel i at the node i/(N − 1) so both ends (ρ = 0, a
//! mirror; ρ = 1; μ = 1) are exact rows, read by the same bilinear filter on the CPU and,
//! through the texture pool, in WGSL: (μ, ρ) ↦ uv = ((μ, ρ)·(N − 1) + ½)/N.

use std::sync::OnceLock;

use glam::{Vec2, Vec3, Vec4};

use crate::material::microfacet::{Ggx, reflect};
use crate::sampling::hammersley;
use crate::texture::{Texture, Wrap, WrapMode, bilinear};

/// Table side: 32 × 32 (Filament and UE4 use 32–128; the albedo varies slowly except at grazing
/// μ, where the test measures the interpolation error).
pub const DFG_SIZE: u32 = 32;

/// Directions per table cell.
const DFG_SAMPLES: u32 = 1024;

const CLAMP: Wrap = Wrap { u: WrapMode::Clamp, v: WrapMode::Clamp };

/// ρ = 0 (a mirror) is tabulated at the smooth threshold's α, where G1 = 1 to within 1e-8.
fn alpha_of(rho: f32) -> f32 {
    (rho * rho).max(crate::material::microfacet::SMOOTH_ALPHA)
}

/// (A, B) at view cosine `mu` and perceptual roughness `rho` by `samples` Hammersley points.
pub fn dfg_integral(mu: f32, rho: f32, samples: u32) -> Vec2 {
    let a = alpha_of(rho);
    let ggx = Ggx { alpha_x: a, alpha_y: a };
    let mu = mu.clamp(1e-4, 1.0);
    let wo = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
    let (mut scaled, mut bias) = (0.0f64, 0.0f64);
    for i in 0..samples {
        let Some(h) = ggx.sample_visible(wo, hammersley(i, samples)) else { continue };
        let wi = reflect(wo, h);
        if wi.z <= 0.0 {
            continue;
        }
        let g = ggx.g1(wi, h) as f64;
        let schlick = (1.0 - wo.dot(h).clamp(0.0, 1.0)).powi(5) as f64;
        scaled += g * (1.0 - schlick);
        bias += g * schlick;
    }
    Vec2::new((scaled / samples as f64) as f32, (bias / samples as f64) as f32)
}

/// The table, computed once per process (about 10⁶ directions).
pub fn dfg_table() -> &'static Texture {
    static TABLE: OnceLock<Texture> = OnceLock::new();
    TABLE.get_or_init(|| {
        use rayon::prelude::*;
        let n = DFG_SIZE;
        let texels: Vec<Vec4> = (0..n * n)
            .into_par_iter()
            .map(|i| {
                let (mu, rho) = ((i % n) as f32 / (n - 1) as f32, (i / n) as f32 / (n - 1) as f32);
                dfg_integral(mu, rho, DFG_SAMPLES).extend(0.0).extend(1.0)
            })
            .collect();
        Texture::from_rgba_f32(n, n, texels).expect("the table's size and values are valid")
    })
}

/// (A, B) at `mu`, `rho` ∈ [0, 1], bilinearly interpolated between the nodes.
pub fn dfg(mu: f32, rho: f32) -> Vec2 {
    let n = DFG_SIZE as f32;
    let uv = (Vec2::new(mu, rho).clamp(Vec2::ZERO, Vec2::ONE) * (n - 1.0) + 0.5) / n;
    bilinear(dfg_table(), 0, CLAMP, uv).truncate().truncate()
}
