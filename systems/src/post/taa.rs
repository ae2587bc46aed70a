//! Temporal anti-aliasing: each frame is drawn with the projection shifted by a sub-pixel
//! Halton(2, 3) offset (`candela_engine::math::jitter`); the resolve blends it into the history reprojected with per-pixel motion
//! vectors, after clamping the history to the current frame's 3×3 neighbourhood (so what moved
//! away does not linger as a ghost), with weight max(blend, 1/(n + 1)) for the new frame — a plain
//! average over the first frames, an exponential one after.

use candela_engine::image::Film;
use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::pixels::Image;

/// Blends `current` into `history` (resolved `frames` times before).
pub fn resolve(current: &Film, motion: &[Vec2], history: &Film, frames: u32, blend: f32) -> Film {
    let (w, h) = (current.width() as usize, current.height() as usize);
    let alpha = blend.max(1.0 / (frames as f32 + 1.0));
    let now = Image { data: current.pixels(), width: w, height: h };
    let before = Image { data: history.pixels(), width: w, height: h };
    let mut out = Film::new(current.width(), current.height());
    out.pixels_mut().par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for (x, px) in row.iter_mut().enumerate() {
            let c = current.pixels()[y * w + x];
            let prev = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - motion[y * w + x];
            if prev.x < 0.0 || prev.y < 0.0 || prev.x > w as f32 || prev.y > h as f32 {
                *px = c; // Newly visible: nothing to remember.
                continue;
            }
            let remembered = before.sample(prev);
            // The current 3×3 neighbourhood bounds what this pixel may plausibly be.
            let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let n = now.at(x as i64 + dx, y as i64 + dy);
                    lo = lo.min(n);
                    hi = hi.max(n);
                }
            }
            let remembered = remembered.clamp(lo, hi);
            *px = remembered + (c - remembered) * alpha;
        }
    });
    out
}
