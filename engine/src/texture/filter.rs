//! Texture filters, the notes' progression from aliasing to the elliptical average:
//!
//! | filter        | levels read            | footprint use                                  |
//! |---------------|------------------------|------------------------------------------------|
//! | `Nearest`     | 0                      | none: the texel under the uv (the aliasing baseline) |
//! | `Bilinear`    | 0                      | none: 2×2 texels weighted by distance          |
//! | `Trilinear`   | ⌊λ⌋, ⌊λ⌋+1            | isotropic λ = log₂ of the longer axis           |
//! | `Anisotropic` | ⌊λ⌋, ⌊λ⌋+1 per probe  | N trilinear probes along the major axis, λ = log₂(major/N), N ≤ max anisotropy |
//! | `Ewa`         | ⌊λ⌋, ⌊λ⌋+1            | Gaussian over the ellipse the derivatives span (pbrt-v4), λ from its minor axis |
//!
//! In RON a texture reference selects one with `filter: Trilinear` (the default, and what the
//! sweep knob `texture_filter=nearest,bilinear,trilinear,anisotropic,ewa` overrides).
//!
//! Texel centres sit at half-integers: uv (0, 0) is the top-left corner of texel (0, 0), uv (1, 1)
//! the bottom-right of the last, so texel (i, j) covers uv [i/w, (i+1)/w) × [j/h, (j+1)/h).

use std::fmt;

use glam::{Vec2, Vec4};
use serde::{Deserialize, Serialize};

use super::ewa;
use super::footprint::Footprint;
use super::image::Texture;
use super::wrap::Wrap;

/// The longest footprint axis `Anisotropic` and `Ewa` resolve over the shorter one by default:
/// 16, the most any GPU's anisotropic sampler offers. Past it the shorter axis is lengthened
/// (blurring along it) rather than the probe count or ellipse growing without bound.
pub const DEFAULT_MAX_ANISOTROPY: f32 = 16.0;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TextureFilter {
    Nearest,
    Bilinear,
    #[default]
    Trilinear,
    Anisotropic,
    Ewa,
}

impl TextureFilter {
    pub const ALL: [TextureFilter; 5] = [
        TextureFilter::Nearest,
        TextureFilter::Bilinear,
        TextureFilter::Trilinear,
        TextureFilter::Anisotropic,
        TextureFilter::Ewa,
    ];

    /// The name the sweep knob and the CLI use (`names::TEXTURE_FILTERS` is built from it).
    pub const fn name(self) -> &'static str {
        match self {
            TextureFilter::Nearest => "nearest",
            TextureFilter::Bilinear => "bilinear",
            TextureFilter::Trilinear => "trilinear",
            TextureFilter::Anisotropic => "anisotropic",
            TextureFilter::Ewa => "ewa",
        }
    }
}

impl fmt::Display for TextureFilter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How a texture reference reads its texture.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Sampler {
    pub filter: TextureFilter,
    pub wrap: Wrap,
    /// The most `Anisotropic` probes, and the longest major/minor ratio `Ewa` keeps. ≥ 1.
    pub max_anisotropy: f32,
}

impl Default for Sampler {
    fn default() -> Self {
        Sampler { filter: TextureFilter::default(), wrap: Wrap::default(), max_anisotropy: DEFAULT_MAX_ANISOTROPY }
    }
}

/// The size of level `level` in texels, as floats.
pub fn level_size(texture: &Texture, level: usize) -> Vec2 {
    let l = &texture.levels()[level];
    Vec2::new(l.width as f32, l.height as f32)
}

/// The texel at integer coordinates (x, y) of `level`, wrapped.
pub fn wrapped_texel(texture: &Texture, level: usize, wrap: Wrap, x: i64, y: i64) -> Vec4 {
    let l = &texture.levels()[level];
    texture.texel(level, wrap.u.resolve(x, l.width), wrap.v.resolve(y, l.height))
}

/// Texel coordinates are clamped to ±2^30 before conversion, so a uv of any size (a repeat far
/// from the origin, an infinity) gives a defined texel, the same one the GPU twin's i32
/// arithmetic finds (2^30 leaves room for the ±1 of a bilinear footprint); every such
/// coordinate is far past f32's integer precision anyway.
fn texel_index(x: f32) -> i64 {
    if x.is_nan() { 0 } else { x.clamp(-TEXEL_INDEX_LIMIT, TEXEL_INDEX_LIMIT) as i64 }
}

/// `texel_index`'s clamp, 2^30.
pub(crate) const TEXEL_INDEX_LIMIT: f32 = (1u64 << 30) as f32;

/// The texel of `level` that contains `uv`.
pub fn nearest(texture: &Texture, level: usize, wrap: Wrap, uv: Vec2) -> Vec4 {
    let p = uv * level_size(texture, level);
    wrapped_texel(texture, level, wrap, texel_index(p.x.floor()), texel_index(p.y.floor()))
}

/// The four texels of `level` around `uv`, weighted by distance from their centres.
pub fn bilinear(texture: &Texture, level: usize, wrap: Wrap, uv: Vec2) -> Vec4 {
    let p = uv * level_size(texture, level) - 0.5;
    let base = p.floor();
    let f = p - base;
    let (x, y) = (texel_index(base.x), texel_index(base.y));
    let t = |dx: i64, dy: i64| wrapped_texel(texture, level, wrap, x + dx, y + dy);
    let top = t(0, 0) * (1.0 - f.x) + t(1, 0) * f.x;
    let bottom = t(0, 1) * (1.0 - f.x) + t(1, 1) * f.x;
    top * (1.0 - f.y) + bottom * f.y
}

/// Bilinear lookups on the two levels around the continuous level `lambda` (clamped to the
/// pyramid), blended linearly.
pub fn trilinear(texture: &Texture, wrap: Wrap, uv: Vec2, lambda: f32) -> Vec4 {
    let top = (texture.levels().len() - 1) as f32;
    let lambda = lambda.clamp(0.0, top);
    let below = lambda.floor();
    let t = lambda - below;
    let fine = bilinear(texture, below as usize, wrap, uv);
    if t == 0.0 {
        return fine;
    }
    fine * (1.0 - t) + bilinear(texture, below as usize + 1, wrap, uv) * t
}

/// The anisotropic filter: N = ⌈major/minor⌉ (at most `max_anisotropy`) trilinear probes spread
/// evenly along the major axis of the footprint, each on the level of major/N texels, averaged.
/// The footprint of a pixel spans ±½ of each derivative, so the probes sit at
/// uv + major·((i + ½)/N − ½).
pub fn anisotropic(texture: &Texture, wrap: Wrap, footprint: &Footprint, max_anisotropy: f32) -> Vec4 {
    let size = level_size(texture, 0);
    let (dx, dy) = footprint.in_texels(size);
    let (lx, ly) = (dx.length(), dy.length());
    let (major_uv, major, minor) = if lx >= ly { (footprint.duv_dx, lx, ly) } else { (footprint.duv_dy, ly, lx) };
    let limit = max_anisotropy.max(1.0);
    let probes = if minor > 0.0 { (major / minor).ceil().min(limit) } else { limit };
    let probes = if major > 0.0 { probes.max(1.0) as u32 } else { 1 };
    let lambda = (major / probes as f32).max(f32::MIN_POSITIVE).log2();
    let mut sum = Vec4::ZERO;
    for i in 0..probes {
        let offset = (i as f32 + 0.5) / probes as f32 - 0.5;
        sum += trilinear(texture, wrap, footprint.uv + major_uv * offset, lambda);
    }
    sum / probes as f32
}

/// `texture` read at `footprint` through `sampler`, as linear RGBA.
pub fn sample(texture: &Texture, sampler: &Sampler, footprint: &Footprint) -> Vec4 {
    let wrap = sampler.wrap;
    match sampler.filter {
        TextureFilter::Nearest => nearest(texture, 0, wrap, footprint.uv),
        TextureFilter::Bilinear => bilinear(texture, 0, wrap, footprint.uv),
        TextureFilter::Trilinear => {
            trilinear(texture, wrap, footprint.uv, footprint.isotropic_level(level_size(texture, 0)))
        }
        TextureFilter::Anisotropic => anisotropic(texture, wrap, footprint, sampler.max_anisotropy),
        TextureFilter::Ewa => ewa::ewa(texture, wrap, footprint, sampler.max_anisotropy),
    }
}
