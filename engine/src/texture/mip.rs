//! The mip pyramid: each level half the one before (rounded down, at least 1) until 1×1, made by
//! a box filter that is exact for any size. Output texel i of a level n → m texels wide covers
//! source texels [i·n/m, (i+1)·n/m), each weighted by how much of it lies inside: for even
//! sizes the usual 2×2 average, for odd ones a 3-tap box with fractional end weights, so a
//! non-power-of-two texture keeps its mean at every level (the test below holds it).
//!
//! Levels are reduced from the linear values of the level before, never from re-quantised
//! texels, so 8-bit rounding does not compound down the chain.

use glam::Vec4;

/// The size of the level after one of `n` texels.
pub fn next_size(n: u32) -> u32 {
    (n / 2).max(1)
}

/// How many levels a `width` × `height` pyramid has (down to 1×1).
pub fn level_count(width: u32, height: u32) -> usize {
    (32 - width.max(height).leading_zeros()) as usize
}

/// The (source index, weight) taps of each output texel when `n` texels become `m`.
fn box_taps(n: u32, m: u32) -> Vec<Vec<(u32, f32)>> {
    let scale = n as f64 / m as f64;
    (0..m)
        .map(|i| {
            let (start, end) = (i as f64 * scale, (i + 1) as f64 * scale);
            let first = start.floor() as u32;
            let last = (end.ceil() as u32).min(n);
            (first..last)
                .map(|j| {
                    let overlap = end.min(j as f64 + 1.0) - start.max(j as f64);
                    (j, (overlap / scale) as f32)
                })
                .filter(|&(_, w)| w > 0.0)
                .collect()
        })
        .collect()
}

/// One level down from `texels` (`width` × `height`, row-major, linear values): rows first,
/// then columns, each the box filter above.
pub fn reduce(width: u32, height: u32, texels: &[Vec4]) -> (u32, u32, Vec<Vec4>) {
    debug_assert_eq!(texels.len(), (width * height) as usize);
    let (w2, h2) = (next_size(width), next_size(height));
    let (across, down) = (box_taps(width, w2), box_taps(height, h2));
    let mut rows = Vec::with_capacity((w2 * height) as usize);
    for y in 0..height {
        let row = &texels[(y * width) as usize..][..width as usize];
        rows.extend(across.iter().map(|taps| taps.iter().map(|&(x, w)| row[x as usize] * w).sum::<Vec4>()));
    }
    let mut out = Vec::with_capacity((w2 * h2) as usize);
    for taps in &down {
        for x in 0..w2 {
            out.push(taps.iter().map(|&(y, w)| rows[(y * w2 + x) as usize] * w).sum::<Vec4>());
        }
    }
    (w2, h2, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mean(t: &[Vec4]) -> Vec4 {
        t.iter().sum::<Vec4>() / t.len() as f32
    }

    #[test]
    fn level_counts_reach_one_texel() {
        assert_eq!(level_count(1, 1), 1);
        assert_eq!(level_count(256, 256), 9);
        assert_eq!(level_count(257, 3), 9);
        assert_eq!(level_count(5, 300), 9);
        let (mut w, mut h) = (257u32, 3u32);
        for _ in 1..level_count(257, 3) {
            (w, h) = (next_size(w), next_size(h));
        }
        assert_eq!((w, h), (1, 1));
    }

    #[test]
    fn even_sizes_average_two_by_two() {
        let t: Vec<Vec4> = (0..16).map(|i| Vec4::splat(i as f32)).collect();
        let (w, h, out) = reduce(4, 4, &t);
        assert_eq!((w, h), (2, 2));
        // Texel (0,0) averages source 0, 1, 4, 5.
        assert_eq!(out[0], Vec4::splat(2.5));
        assert_eq!(out[3], Vec4::splat((10 + 11 + 14 + 15) as f32 / 4.0));
    }

    #[test]
    fn odd_sizes_keep_the_mean() {
        // Random-ish values on awkward sizes; every level's mean equals the source's, to f32
        // rounding of sums of a few hundred terms (1e-5 relative).
        for (w, h) in [(7u32, 5u32), (3, 1), (1, 9), (257, 3), (33, 65)] {
            let t: Vec<Vec4> = (0..w * h).map(|i| Vec4::splat(((i * 7919) % 101) as f32)).collect();
            let target = mean(&t);
            let (mut w2, mut h2, mut level) = (w, h, t);
            while w2 > 1 || h2 > 1 {
                (w2, h2, level) = reduce(w2, h2, &level);
                let m = mean(&level);
                assert!((m - target).abs().max_element() < 1e-5 * target.x, "{w}x{h} at {w2}x{h2}: {m} vs {target}");
            }
        }
    }
}
