//! Fixed-point edge functions with the top-left fill rule: the coverage test every raster
//! backend shares.
//!
//! Screen coordinates are snapped to 1/256 pixel (8 subpixel bits), as D3D and Vulkan require at
//! least. Sample positions are multiples of 1/16 pixel, so they are exact in this grid too, and
//! every edge-function value is an exact integer: a sample is inside, outside, or exactly on an
//! edge, with no rounding to disagree about. With the guard band (|coordinate| < 2^24) products
//! stay below 2^49, well inside i64.
//!
//! Convention: y grows downwards; a triangle is rasterized with positive signed area
//! `cross(v1 − v0, v2 − v0) > 0` (the caller swaps two vertices otherwise). The edge function of
//! edge a→b is E(p) = cross(b − a, p − a), positive inside.
//!
//! Top-left rule: a sample exactly on an edge belongs to the triangle only if that edge is a top
//! edge (horizontal, with the triangle below it: b − a = (+, 0)) or a left edge (b − a going up:
//! Δy < 0). Two triangles sharing an edge walk it in opposite directions, so exactly one of them
//! owns the samples on it.

pub const SUBPIXEL_BITS: u32 = 8;
pub const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;

/// Snaps a screen coordinate in pixels to the fixed-point grid (round half away from zero).
/// Written as add-and-truncate: `f32::round` is a libm call on baseline x86-64, and this runs
/// three times per triangle.
pub fn to_fixed(pixels: f32) -> i32 {
    let scaled = pixels * SUBPIXEL as f32;
    (scaled + 0.5f32.copysign(scaled)) as i32
}

/// Twice the signed area in fixed-point units²; > 0 for the orientation we rasterize.
pub fn signed_area(v: [[i64; 2]; 3]) -> i64 {
    (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0])
}

/// Edge i is the edge opposite vertex i (from v[i+1] to v[i+2]), so E_i / area is the
/// barycentric weight of vertex i.
#[derive(Clone, Copy, Debug)]
pub struct Edges {
    /// ∂E/∂x per fixed-point unit.
    pub dx: [i64; 3],
    /// ∂E/∂y per fixed-point unit.
    pub dy: [i64; 3],
    /// E at the origin, minus one for edges that are not top-left, so `value ≥ 0` is the fill
    /// rule's inside test.
    pub biased_origin: [i64; 3],
    /// 0 or −1: what was added to `biased_origin`.
    pub bias: [i64; 3],
    pub area: i64,
}

impl Edges {
    /// `None` for degenerate (zero-area) triangles. Requires positive orientation.
    pub fn new(v: [[i64; 2]; 3]) -> Option<Edges> {
        let area = signed_area(v);
        if area <= 0 {
            debug_assert!(area == 0, "callers orient triangles positively");
            return None;
        }
        let mut e = Edges { dx: [0; 3], dy: [0; 3], biased_origin: [0; 3], bias: [0; 3], area };
        for i in 0..3 {
            let a = v[(i + 1) % 3];
            let b = v[(i + 2) % 3];
            let d = [b[0] - a[0], b[1] - a[1]];
            e.dx[i] = -d[1];
            e.dy[i] = d[0];
            // E(0) = cross(d, −a)
            let origin = -d[0] * a[1] + d[1] * a[0];
            let top_left = (d[1] == 0 && d[0] > 0) || d[1] < 0;
            e.bias[i] = if top_left { 0 } else { -1 };
            e.biased_origin[i] = origin + e.bias[i];
        }
        Some(e)
    }

    /// Biased edge values at a fixed-point point: inside iff all three are ≥ 0.
    pub fn biased_at(&self, x: i64, y: i64) -> [i64; 3] {
        [0, 1, 2].map(|i| self.biased_origin[i] + self.dx[i] * x + self.dy[i] * y)
    }

    pub fn covers(&self, x: i64, y: i64) -> bool {
        self.biased_at(x, y).iter().all(|&e| e >= 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Orients like the rasterizer does.
    fn positive(mut v: [[i64; 2]; 3]) -> [[i64; 2]; 3] {
        if signed_area(v) < 0 {
            v.swap(1, 2);
        }
        v
    }

    fn px(x: f32, y: f32) -> [i64; 2] {
        [to_fixed(x) as i64, to_fixed(y) as i64]
    }

    /// Every sample of a fine grid (1/16 px, covering edges and vertices exactly) is counted.
    fn coverage_counts(tris: &[[[i64; 2]; 3]], size: i64) -> Vec<u32> {
        let step = SUBPIXEL / 16;
        let n = (size * SUBPIXEL / step) as usize;
        let mut counts = vec![0; n * n];
        for tri in tris {
            let e = Edges::new(positive(*tri)).unwrap();
            for j in 0..n {
                for i in 0..n {
                    if e.covers(i as i64 * step, j as i64 * step) {
                        counts[j * n + i] += 1;
                    }
                }
            }
        }
        counts
    }

    /// The rule is top-left, not merely consistent: samples exactly on a top or a left edge are
    /// inside, samples exactly on a bottom or right edge are not. (Coverage counts cannot tell —
    /// a bottom-right rule also covers every shared-edge sample once — so this pins the choice
    /// D3D and Vulkan make, which the GPU backend will inherit.)
    #[test]
    fn samples_on_top_and_left_edges_are_inside_and_on_bottom_and_right_edges_outside() {
        // y grows downwards. A right triangle with its right angle at the top left: its top edge
        // and left edge, and the hypotenuse as its bottom-right edge.
        let top_left = Edges::new(positive([px(0.5, 0.5), px(3.5, 0.5), px(0.5, 3.5)])).unwrap();
        // The same triangle mirrored: right angle at the bottom right, so its edges are a bottom
        // edge, a right edge and a top-left hypotenuse.
        let bottom_right = Edges::new(positive([px(3.5, 3.5), px(0.5, 3.5), px(3.5, 0.5)])).unwrap();
        let at = |e: &Edges, x: f32, y: f32| {
            let [x, y] = px(x, y);
            e.covers(x, y)
        };
        for (x, y) in [(1.5, 0.5), (2.5, 0.5)] {
            assert!(at(&top_left, x, y), "on the top edge at ({x}, {y})");
            assert!(!at(&bottom_right, x, 4.0 - y), "on the bottom edge at ({x}, {})", 4.0 - y);
        }
        for (x, y) in [(0.5, 1.5), (0.5, 2.5)] {
            assert!(at(&top_left, x, y), "on the left edge at ({x}, {y})");
            assert!(!at(&bottom_right, 4.0 - x, y), "on the right edge at ({}, {y})", 4.0 - x);
        }
        for (x, y) in [(2.5, 1.5), (1.5, 2.5)] {
            assert!(!at(&top_left, x, y), "on the bottom-right hypotenuse at ({x}, {y})");
            assert!(at(&bottom_right, x, y), "on the top-left hypotenuse at ({x}, {y})");
        }
        // Strictly inside is inside either way.
        assert!(at(&top_left, 1.5, 1.5) && at(&bottom_right, 2.5, 2.5));
    }

    #[test]
    fn two_triangles_sharing_an_edge_cover_each_sample_exactly_once() {
        // A square split along its diagonal, and along a steep non-axis edge.
        for (a, b, c, d) in [
            (px(1.0, 1.0), px(7.0, 1.0), px(7.0, 7.0), px(1.0, 7.0)),
            (px(1.25, 0.5), px(6.5, 2.0), px(5.0, 7.5), px(0.5, 6.0)),
        ] {
            let counts = coverage_counts(&[[a, b, c], [a, c, d]], 8);
            assert!(counts.iter().all(|&c| c <= 1), "no sample covered twice");
            let single = coverage_counts(&[[a, b, c]], 8).iter().sum::<u32>()
                + coverage_counts(&[[a, c, d]], 8).iter().sum::<u32>();
            assert_eq!(counts.iter().sum::<u32>(), single);
            // A sample on the diagonal's interior belongs to exactly one of the two.
            let mid = [(a[0] + c[0]) / 2, (a[1] + c[1]) / 2];
            let owners = [[a, b, c], [a, c, d]]
                .iter()
                .filter(|t| Edges::new(positive(**t)).unwrap().covers(mid[0], mid[1]))
                .count();
            assert_eq!(owners, 1);
        }
    }

    #[test]
    fn fan_around_a_vertex_on_a_sample_covers_it_once() {
        // Eight triangles around a centre placed exactly on a grid sample.
        let centre = px(4.0, 4.0);
        let ring: Vec<[i64; 2]> = (0..8)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 8.0;
                px(4.0 + 3.0 * a.cos(), 4.0 + 3.0 * a.sin())
            })
            .collect();
        let tris: Vec<_> = (0..8).map(|k| [centre, ring[k], ring[(k + 1) % 8]]).collect();
        let counts = coverage_counts(&tris, 8);
        assert!(counts.iter().all(|&c| c <= 1), "no sample covered twice");
        let n = 8 * 16;
        let at_centre = counts[(4 * 16) * n + 4 * 16];
        assert_eq!(at_centre, 1, "the shared vertex's sample is covered by exactly one triangle");
        // Samples on the spokes (shared edges) inside the fan are covered once.
        let on_spoke = counts[(4 * 16) * n + 5 * 16];
        assert_eq!(on_spoke, 1);
    }

    #[test]
    fn degenerate_triangles_cover_nothing() {
        assert!(Edges::new([px(0.0, 0.0), px(1.0, 1.0), px(2.0, 2.0)]).is_none());
    }
}
