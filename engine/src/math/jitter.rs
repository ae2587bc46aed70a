//! The sub-pixel jitter of temporal anti-aliasing: frame n's projection is shifted by a
//! Halton(2, 3) offset, so over a period the samples of each pixel cover its area evenly. The
//! raster pass applies it; TAA's resolve relies on it.

use glam::{Mat4, Vec2};

/// Jitter offsets repeat after this many frames.
pub const JITTER_PERIOD: u32 = 16;

/// The radical inverse of `index` in `base`: the Halton sequence.
pub fn halton(mut index: u32, base: u32) -> f32 {
    let (mut result, mut f) = (0.0, 1.0);
    while index > 0 {
        f /= base as f32;
        result += f * (index % base) as f32;
        index /= base;
    }
    result
}

/// Frame `n`'s sub-pixel offset in pixels, in [−½, ½)² (Halton(2, 3) from index 1: index 0
/// would be the same corner every period).
pub fn jitter(n: u32) -> Vec2 {
    let i = n % JITTER_PERIOD + 1;
    Vec2::new(halton(i, 2), halton(i, 3)) - 0.5
}

/// `clip_from_world` shifted by `offset` pixels (x right, y down) on a width × height image.
pub fn jittered(clip_from_world: Mat4, offset: Vec2, width: u32, height: u32) -> Mat4 {
    let ndc = Vec2::new(2.0 * offset.x / width as f32, -2.0 * offset.y / height as f32);
    // x_clip += Δx·w moves x_ndc by Δx after the divide.
    Mat4::from_translation(ndc.extend(0.0)) * clip_from_world
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halton_jitter_is_the_known_sequence_and_covers_the_pixel() {
        assert_eq!(halton(1, 2), 0.5);
        assert_eq!(halton(2, 2), 0.25);
        assert_eq!(halton(3, 2), 0.75);
        assert!((halton(1, 3) - 1.0 / 3.0).abs() < 1e-7 && (halton(2, 3) - 2.0 / 3.0).abs() < 1e-7);
        let offsets: Vec<Vec2> = (0..JITTER_PERIOD).map(jitter).collect();
        let mean: Vec2 = offsets.iter().copied().sum::<Vec2>() / JITTER_PERIOD as f32;
        assert!(mean.length() < 0.05, "{mean}");
        assert!(offsets.iter().all(|o| o.abs().max_element() <= 0.5));
        // Every quadrant of the pixel is visited.
        for (sx, sy) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            assert!(offsets.iter().any(|o| o.x * sx > 0.0 && o.y * sy > 0.0));
        }
    }

    #[test]
    fn a_jittered_projection_moves_points_by_the_offset() {
        let clip = crate::math::perspective_reversed_z(1.0, 2.0, 0.1, 10.0);
        let p = glam::Vec4::new(0.3, -0.2, -3.0, 1.0);
        let to_px = |m: Mat4| {
            let c = m * p;
            Vec2::new((c.x / c.w + 1.0) * 0.5 * 200.0, (1.0 - c.y / c.w) * 0.5 * 100.0)
        };
        let moved = to_px(jittered(clip, Vec2::new(0.25, -0.4), 200, 100)) - to_px(clip);
        assert!((moved - Vec2::new(0.25, -0.4)).length() < 1e-3, "{moved}");
    }
}
