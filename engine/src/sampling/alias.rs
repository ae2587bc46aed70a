/// Walker's alias method (Vose's construction): draws index i with probability wᵢ/Σw in O(1).
#[derive(Clone, Debug, PartialEq)]
pub struct AliasTable {
    /// Per bin: the probability of keeping the bin's own index, its alias, and its pmf.
    bins: Vec<(f32, u32, f32)>,
}

impl AliasTable {
    /// `None` when there is nothing to draw (no positive, finite weight).
    pub fn new(weights: &[f64]) -> Option<AliasTable> {
        let total: f64 = weights.iter().filter(|w| w.is_finite() && **w > 0.0).sum();
        if weights.is_empty() || total <= 0.0 {
            return None;
        }
        let n = weights.len();
        let clean = |w: f64| if w.is_finite() && w > 0.0 { w } else { 0.0 };
        let scaled: Vec<f64> = weights.iter().map(|&w| clean(w) * n as f64 / total).collect();
        let mut bins: Vec<(f32, u32, f32)> =
            (0..n).map(|i| (1.0, i as u32, (clean(weights[i]) / total) as f32)).collect();
        let mut small: Vec<usize> = (0..n).filter(|&i| scaled[i] < 1.0).collect();
        let mut large: Vec<usize> = (0..n).filter(|&i| scaled[i] >= 1.0).collect();
        let mut scaled = scaled;
        while let (Some(s), Some(&l)) = (small.pop(), large.last()) {
            bins[s].0 = scaled[s] as f32;
            bins[s].1 = l as u32;
            scaled[l] -= 1.0 - scaled[s];
            if scaled[l] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        Some(AliasTable { bins })
    }

    pub fn len(&self) -> usize {
        self.bins.len()
    }

    pub fn is_empty(&self) -> bool {
        self.bins.is_empty()
    }

    /// Bin `index` as (probability of keeping it, its alias, its pmf): the table as the GPU
    /// reads it.
    pub fn bin(&self, index: usize) -> (f32, u32, f32) {
        self.bins[index]
    }

    pub fn pmf(&self, index: usize) -> f32 {
        self.bins[index].2
    }

    /// Draws an index from u ∈ [0, 1); returns it with its probability.
    pub fn sample(&self, u: f32) -> (usize, f32) {
        let n = self.bins.len();
        let scaled = u * n as f32;
        let bin = (scaled as usize).min(n - 1);
        let rest = scaled - bin as f32;
        let (keep, alias, _) = self.bins[bin];
        let index = if rest < keep { bin } else { alias as usize };
        (index, self.bins[index].2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_match_weights() {
        let weights = [1.0, 0.0, 3.0, 6.0, 0.5];
        let table = AliasTable::new(&weights).unwrap();
        let n = 200_000;
        let mut counts = [0usize; 5];
        for i in 0..n {
            let (k, p) = table.sample((i as f32 + 0.5) / n as f32);
            assert_eq!(p, table.pmf(k));
            counts[k] += 1;
        }
        for (k, &c) in counts.iter().enumerate() {
            let expected = weights[k] / 10.5;
            // Stratified inputs: frequencies are exact to about 1/n per bin boundary.
            assert!((c as f64 / n as f64 - expected).abs() < 1e-3, "bin {k}: {c}");
        }
        assert!(AliasTable::new(&[0.0, f64::NAN]).is_none());
    }
}
