//! Elliptically weighted averaging (Heckbert 1989), as pbrt-v4's `MIPMap::EWA` does it: the two
//! uv derivatives are conjugate semi-axes of an ellipse around the lookup; texels inside it are
//! weighted by a truncated Gaussian of their elliptical radius r², w = e^{−α r²} − e^{−α} with
//! α = 2 (pbrt's), on the two levels around the level where the minor semi-axis is one texel,
//! blended linearly.
//!
//! Anisotropy clamp (stated, as pbrt's): where major/minor exceeds the sampler's
//! `max_anisotropy` (16 by default; pbrt's default is 8), the minor axis is lengthened to
//! major/max_anisotropy, which bounds the texels visited per level to about
//! 4·(max_anisotropy + 1)·2 and blurs along the minor axis only in the most grazing footprints.
//! Ellipse coefficients gain a reconstruction disc on A and C so the ellipse never falls between
//! texel centres: pbrt adds a unit disc, we add the least that always holds the nearest centre
//! (`DISC`), which blurs less.

use glam::{Vec2, Vec4};

use super::filter::{bilinear, level_size, wrapped_texel};
use super::footprint::Footprint;
use super::image::Texture;
use super::wrap::Wrap;

/// pbrt's Gaussian falloff α.
pub(crate) const ALPHA: f32 = 2.0;

/// The semi-axes are the derivatives times this. pbrt uses the derivatives themselves (1.0),
/// which makes the weight's second moment along an axis 0.136·d² (the truncated Gaussian on the
/// unit disc: E[x²] = ∫r³w / 2∫r w), 1.63× a pixel box's d²/12; against the box-filtered pixel
/// integral (our reference) that is blur. √((1/12)/0.136) = 0.7825 matches the moments.
pub(crate) const AXIS_SCALE: f32 = 0.7825;

/// The squared radius (texels) of the reconstruction disc added to the ellipse. The nearest
/// texel centre is at most (½, ½) away, |p|² ≤ ½, and the disc alone gives it r² ≤ |p|²/DISC,
/// so any DISC > ½ keeps it inside (r² < 1, weight > 0). pbrt's 1 doubles that margin; on the
/// footprint test (`texture::tests`) 0.55 lowered EWA's error from 0.034 to 0.029.
pub(crate) const DISC: f32 = 0.55;

/// The EWA lookup at `footprint`; see the module doc.
pub fn ewa(texture: &Texture, wrap: Wrap, footprint: &Footprint, max_anisotropy: f32) -> Vec4 {
    let size = level_size(texture, 0);
    let (mut major, mut minor) = (footprint.duv_dx * AXIS_SCALE, footprint.duv_dy * AXIS_SCALE);
    if (minor * size).length_squared() > (major * size).length_squared() {
        std::mem::swap(&mut major, &mut minor);
    }
    let major_len = (major * size).length();
    let mut minor_len = (minor * size).length();
    if minor_len == 0.0 {
        return bilinear(texture, 0, wrap, footprint.uv);
    }
    let limit = max_anisotropy.max(1.0);
    if minor_len * limit < major_len {
        let scale = major_len / (minor_len * limit);
        minor *= scale;
        minor_len *= scale;
    }
    let top = texture.levels().len() - 1;
    let lod = minor_len.log2().max(0.0);
    if lod >= top as f32 {
        return texture.texel(top, 0, 0);
    }
    let below = lod.floor() as usize;
    let t = lod - below as f32;
    let fine = ewa_level(texture, wrap, below, footprint.uv, major, minor);
    if t == 0.0 {
        return fine;
    }
    fine * (1.0 - t) + ewa_level(texture, wrap, below + 1, footprint.uv, major, minor) * t
}

/// The Gaussian-weighted average over the ellipse with conjugate semi-axes `d0`, `d1` (uv
/// units) around `uv`, on level `level`.
fn ewa_level(texture: &Texture, wrap: Wrap, level: usize, uv: Vec2, d0: Vec2, d1: Vec2) -> Vec4 {
    let size = level_size(texture, level);
    let centre = uv * size - 0.5;
    let (d0, d1) = (d0 * size, d1 * size);
    // The implicit ellipse A s² + B s t + C t² < F of the two axes, with the disc, scaled so
    // F = 1.
    let mut a = d0.y * d0.y + d1.y * d1.y + DISC;
    let mut b = -2.0 * (d0.x * d0.y + d1.x * d1.y);
    let mut c = d0.x * d0.x + d1.x * d1.x + DISC;
    let inv_f = 1.0 / (a * c - b * b * 0.25);
    a *= inv_f;
    b *= inv_f;
    c *= inv_f;
    // The ellipse's bounding box: half-widths √(4C/det) and √(4A/det), det = 4AC − B².
    let det = 4.0 * a * c - b * b;
    let (half_s, half_t) = ((4.0 * c / det).sqrt(), (4.0 * a / det).sqrt());
    let (s0, s1) = ((centre.x - half_s).ceil() as i64, (centre.x + half_s).floor() as i64);
    let (t0, t1) = ((centre.y - half_t).ceil() as i64, (centre.y + half_t).floor() as i64);
    let floor = (-ALPHA).exp();
    let (mut sum, mut weights) = (Vec4::ZERO, 0.0f32);
    for t in t0..=t1 {
        let tt = t as f32 - centre.y;
        for s in s0..=s1 {
            let ss = s as f32 - centre.x;
            let r2 = a * ss * ss + b * ss * tt + c * tt * tt;
            if r2 < 1.0 {
                let w = (-ALPHA * r2).exp() - floor;
                sum += wrapped_texel(texture, level, wrap, s, t) * w;
                weights += w;
            }
        }
    }
    // The disc keeps the centre's nearest texel inside (see `DISC`), so weights > 0.
    sum / weights
}
