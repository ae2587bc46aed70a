//! The Hammersley point set: point i of n is ((i + ½)/n, radical inverse of i in base 2), a
//! deterministic low-discrepancy set for integrals computed once (tables, prefiltered maps),
//! where the same bits every run matter more than independence between runs.

use glam::Vec2;

pub fn hammersley(i: u32, n: u32) -> Vec2 {
    Vec2::new((i as f32 + 0.5) / n as f32, i.reverse_bits() as f32 * (1.0 / 4_294_967_296.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_points_stratify_both_axes() {
        // 64 points: one in each of the 64 columns and, base 2 being exact, one in each row.
        let points: Vec<Vec2> = (0..64).map(|i| hammersley(i, 64)).collect();
        for axis in [0, 1] {
            let mut cells: Vec<usize> = points.iter().map(|p| (p[axis] * 64.0) as usize).collect();
            cells.sort_unstable();
            assert_eq!(cells, (0..64).collect::<Vec<_>>(), "axis {axis}");
        }
    }
}
