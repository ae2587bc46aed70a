//! A piecewise-constant 2D distribution over [0, 1)² (pbrt's `PiecewiseConstant2D`): a grid
//! of non-negative cell weights, sampled by inverting a marginal CDF over the rows and then the
//! chosen row's conditional CDF over its columns, each by binary search, linearly within the
//! cell. Its pdf on [0, 1)² is constant per cell: weight / mean weight. The environment map's
//! importance sampling draws from it (`light::environment`).
//!
//! The CDFs are summed in f64 and stored in f32, end values exact (0 and 1), so they are
//! monotone and every cell a search lands in has positive width: a zero-weight cell is never
//! drawn, and the pdf there is 0.

use glam::Vec2;

/// The WGSL twin (`distribution2d.wgsl`); the shader defines `distribution_value`.
pub const DISTRIBUTION2D_WGSL: &str = include_str!("distribution2d.wgsl");

#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    /// The rows' CDF: `height + 1` values from 0 to 1.
    marginal: Vec<f32>,
    /// Per row, its columns' CDF: `height × (width + 1)` values, each row from 0 to 1 (a row of
    /// zero weight keeps a uniform CDF: it is never drawn).
    conditional: Vec<f32>,
    /// Per cell, the pdf on [0, 1)²: weight / mean weight.
    pdf: Vec<f32>,
}

impl Distribution2D {
    /// `weights` row by row (`width × height`, row 0 at v = 0); `None` when no weight is
    /// positive and finite (non-finite and negative weights count as 0).
    pub fn new(weights: &[f32], width: usize, height: usize) -> Option<Distribution2D> {
        assert_eq!(weights.len(), width * height, "a weight per cell");
        let clean = |w: f32| if w.is_finite() && w > 0.0 { w as f64 } else { 0.0 };
        let row_sums: Vec<f64> = weights.chunks(width.max(1)).map(|row| row.iter().map(|&w| clean(w)).sum()).collect();
        let total: f64 = row_sums.iter().sum();
        if width == 0 || height == 0 || total <= 0.0 {
            return None;
        }
        let marginal = cdf(&row_sums);
        let mut conditional = Vec::with_capacity(height * (width + 1));
        for row in weights.chunks(width) {
            let row: Vec<f64> = row.iter().map(|&w| clean(w)).collect();
            if row.iter().sum::<f64>() > 0.0 {
                conditional.extend(cdf(&row));
            } else {
                conditional.extend((0..=width).map(|i| (i as f64 / width as f64) as f32));
            }
        }
        let mean = total / (width * height) as f64;
        let pdf = weights.iter().map(|&w| (clean(w) / mean) as f32).collect();
        Some(Distribution2D { width, height, marginal, conditional, pdf })
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// A point of [0, 1)² drawn with density `pdf`, from `u` ∈ [0, 1)²; with its pdf.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (row, v) = invert(&self.marginal, u.y);
        let columns = &self.conditional[row * (self.width + 1)..(row + 1) * (self.width + 1)];
        let (column, s) = invert(columns, u.x);
        let point = Vec2::new(
            ((column as f32 + s) / self.width as f32).min(ONE_BELOW),
            ((row as f32 + v) / self.height as f32).min(ONE_BELOW),
        );
        (point, self.pdf[row * self.width + column])
    }

    /// The density on [0, 1)² at `p` (points outside count as the nearest cell's edge).
    pub fn pdf(&self, p: Vec2) -> f32 {
        let column = ((p.x * self.width as f32) as usize).min(self.width - 1);
        let row = ((p.y * self.height as f32) as usize).min(self.height - 1);
        self.pdf[row * self.width + column]
    }

    /// The rows' CDF, the rows' conditional CDFs and the cells' pdfs, as the GPU reads them.
    pub fn tables(&self) -> (&[f32], &[f32], &[f32]) {
        (&self.marginal, &self.conditional, &self.pdf)
    }
}

/// The largest f32 below 1: points stay inside [0, 1).
const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

/// The CDF of `weights` (positive sum): `len + 1` values, 0 first and exactly 1 last.
fn cdf(weights: &[f64]) -> Vec<f32> {
    let total: f64 = weights.iter().sum();
    let mut running = 0.0;
    let mut out = Vec::with_capacity(weights.len() + 1);
    out.push(0.0);
    for w in &weights[..weights.len() - 1] {
        running += w;
        out.push((running / total) as f32);
    }
    out.push(1.0);
    out
}

/// The bin of a CDF that `u` ∈ [0, 1) falls in — the last bin whose start is ≤ u, which has
/// positive width since its end, the next start, is > u — and where in it, in [0, 1).
fn invert(cdf: &[f32], u: f32) -> (usize, f32) {
    let bins = cdf.len() - 1;
    // partition_point: the first index whose start exceeds u; the bin before it.
    let bin = (cdf[..bins].partition_point(|&c| c <= u)).saturating_sub(1);
    let (lo, hi) = (cdf[bin], cdf[bin + 1]);
    let t = if hi > lo { ((u - lo) / (hi - lo)).clamp(0.0, ONE_BELOW) } else { 0.0 };
    (bin, t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::{hash_key, unit_float};

    /// A 5×3 grid with zero cells, a zero row, and one heavy cell.
    fn grid() -> (Vec<f32>, usize, usize) {
        #[rustfmt::skip]
        let w = vec![
            1.0, 0.0, 2.0, 0.0, 0.5,
            0.0, 0.0, 0.0, 0.0, 0.0,
            3.0, 9.0, 0.0, 1.0, 0.25,
        ];
        (w, 5, 3)
    }

    /// Pearson's χ² of 10⁶ draws from the distribution of `drawn` over the grid's cells,
    /// against the counts `expected`'s weights give; each draw checked to lie in a cell of
    /// positive weight with the pdf of that cell (weight over mean).
    fn chi2(drawn: &[f32], expected: &[f32], width: usize, height: usize) -> f64 {
        let d = Distribution2D::new(drawn, width, height).unwrap();
        let mean = drawn.iter().sum::<f32>() / drawn.len() as f32;
        let n = 1_000_000;
        let mut counts = vec![0u32; drawn.len()];
        for i in 0..n {
            let u = Vec2::new(unit_float(hash_key(7, i, 0, 0)), unit_float(hash_key(7, i, 0, 1)));
            let (p, pdf) = d.sample(u);
            assert!(p.x >= 0.0 && p.x < 1.0 && p.y >= 0.0 && p.y < 1.0, "{p}");
            let cell = (p.y * height as f32) as usize * width + (p.x * width as f32) as usize;
            assert!(drawn[cell] > 0.0, "drew the zero cell {cell}");
            assert_eq!(pdf, d.pdf(p));
            // f32 rounding of the weights' mean: 1e-6 relative.
            assert!((pdf - drawn[cell] / mean).abs() <= 1e-6 * pdf);
            counts[cell] += 1;
        }
        let total: f32 = expected.iter().sum();
        expected
            .iter()
            .zip(&counts)
            .filter(|(w, _)| **w > 0.0)
            .map(|(&w, &c)| {
                let e = n as f64 * w as f64 / total as f64;
                (c as f64 - e).powi(2) / e
            })
            .sum()
    }

    /// χ² with 7 − 1 degrees of freedom (the grid's positive cells) at 1% significance.
    const CHI2_6_AT_1_PERCENT: f64 = 16.81;

    /// The draws' cell counts fit the weights.
    #[test]
    fn draws_follow_the_weights() {
        let (w, width, height) = grid();
        let statistic = chi2(&w, &w, width, height);
        assert!(statistic < CHI2_6_AT_1_PERCENT, "χ² = {statistic}");
    }

    /// The negative control: the same test rejects draws from a grid whose heavy cell weighs
    /// a ninth more (10 for 9): it can see such a bias.
    #[test]
    fn a_ninth_too_much_in_one_cell_is_rejected() {
        let (w, width, height) = grid();
        let mut biased = w.clone();
        biased[11] = 10.0;
        let statistic = chi2(&biased, &w, width, height);
        assert!(statistic > CHI2_6_AT_1_PERCENT, "χ² = {statistic}");
    }

    /// Within a cell, draws are uniform: u mapped through one cell's CDF interval comes out
    /// linearly (the inversion is affine per cell), and the corners of the unit square map to
    /// the grid's first and last drawable cells.
    #[test]
    fn draws_are_linear_within_a_cell_and_reach_the_edges() {
        let d = Distribution2D::new(&[1.0, 3.0], 2, 1).unwrap();
        // Column 0 holds u ∈ [0, 0.25); u = 0.125 is its middle.
        assert!((d.sample(Vec2::new(0.125, 0.5)).0.x - 0.25).abs() < 1e-6);
        assert!((d.sample(Vec2::new(0.625, 0.5)).0.x - 0.75).abs() < 1e-6);
        assert_eq!(d.sample(Vec2::ZERO).0, Vec2::ZERO);
        let last = d.sample(Vec2::splat(ONE_BELOW)).0;
        assert!(last.x < 1.0 && last.x > 0.999_99 && last.y < 1.0, "{last}");
    }

    /// Nothing to draw: no grid.
    #[test]
    fn all_zero_weights_give_none() {
        assert!(Distribution2D::new(&[0.0, -1.0, f32::NAN], 3, 1).is_none());
    }
}
