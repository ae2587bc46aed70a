//! Pearson's χ² goodness-of-fit test of a direction sampler against its pdf — the oracle for
//! every sampling routine (BSDFs, lights, warps), after Mitsuba's `ChiSquareTest`.
//!
//! The sphere is cut into `theta_bins × phi_bins` cells of equal solid angle (uniform in cos θ
//! and φ). The expected count of a cell is n × ∫ pdf dω over it, integrated adaptively (a 4×4
//! midpoint rule on at least 8×8 sub-cells, refined while quadrants disagree by more than 10⁻⁵
//! relative, so lobes far narrower than a cell are integrated accurately); samples that fail (`None`) are compared with
//! the pdf's missing mass in one more cell. Cells expected to get fewer than 5 samples are
//! pooled. The p-value comes from the χ² distribution with (cells − 1) degrees of freedom.

use glam::{Vec2, Vec3};
use statrs::distribution::{ChiSquared, ContinuousCDF};

use super::rng::{hash_key, unit_float};

#[derive(Clone, Debug)]
pub struct Chi2Config {
    pub samples: usize,
    pub theta_bins: usize,
    pub phi_bins: usize,
    pub seed: u64,
}

impl Default for Chi2Config {
    /// 10⁶ samples over 20 × 40 cells.
    fn default() -> Self {
        Chi2Config { samples: 1_000_000, theta_bins: 20, phi_bins: 40, seed: 1 }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Chi2Result {
    pub statistic: f64,
    pub degrees_of_freedom: usize,
    pub p_value: f64,
    /// Samples the sampler produced (the rest returned `None`).
    pub valid_samples: usize,
    /// n × ∫ pdf over the sphere.
    pub expected_valid: f64,
}

impl Chi2Result {
    /// Accepts the null hypothesis at significance `alpha`.
    pub fn passes(&self, alpha: f64) -> bool {
        self.p_value.is_finite() && self.p_value >= alpha
    }
}

/// Šidák correction: the per-test significance that keeps the family-wise rate at `alpha` over
/// `tests` independent tests.
pub fn sidak(alpha: f64, tests: usize) -> f64 {
    1.0 - (1.0 - alpha).powf(1.0 / tests as f64)
}

/// ∫ pdf d(cos θ) dφ over a cell by the 4×4 midpoint rule.
fn midpoint(pdf: &impl Fn(Vec3) -> f32, z: (f64, f64), phi: (f64, f64)) -> f64 {
    const N: usize = 4;
    let mut sum = 0.0;
    for a in 0..N {
        let zz = z.0 + (z.1 - z.0) * (a as f64 + 0.5) / N as f64;
        let r = (1.0 - zz * zz).max(0.0).sqrt();
        for b in 0..N {
            let ph = phi.0 + (phi.1 - phi.0) * (b as f64 + 0.5) / N as f64;
            sum += pdf(Vec3::new((r * ph.cos()) as f32, (r * ph.sin()) as f32, zz as f32)) as f64;
        }
    }
    sum / (N * N) as f64 * (z.0 - z.1).abs() * (phi.1 - phi.0)
}

/// Adaptive refinement of `midpoint` by quadrants.
fn integrate(pdf: &impl Fn(Vec3) -> f32, z: (f64, f64), phi: (f64, f64), depth: u32) -> f64 {
    let zm = 0.5 * (z.0 + z.1);
    let pm = 0.5 * (phi.0 + phi.1);
    let quads =
        [((z.0, zm), (phi.0, pm)), ((z.0, zm), (pm, phi.1)), ((zm, z.1), (phi.0, pm)), ((zm, z.1), (pm, phi.1))];
    // Always refine to depth 3 (a 64×64 grid per cell) so a density that only clips a cell's
    // corner is not estimated as zero by two agreeing coarse grids; depth 7 resolves features
    // 1/128 of a cell wide.
    if depth >= 3 {
        let coarse = midpoint(pdf, z, phi);
        let fine: f64 = quads.iter().map(|&(qz, qp)| midpoint(pdf, qz, qp)).sum();
        if depth >= 7 || (fine - coarse).abs() <= 1e-5 * fine.abs() + 1e-12 {
            return fine;
        }
    }
    quads.iter().map(|&(qz, qp)| integrate(pdf, qz, qp, depth + 1)).sum()
}

/// `sample(u1, u2)` maps random numbers to a unit direction (or `None`); `pdf(w)` is its
/// density in solid angle.
pub fn sphere_test(
    config: &Chi2Config,
    sample: impl Fn(f32, Vec2) -> Option<Vec3> + Sync,
    pdf: impl Fn(Vec3) -> f32 + Sync,
) -> Chi2Result {
    let (nt, np) = (config.theta_bins, config.phi_bins);
    let cell = |w: Vec3| -> usize {
        let t = (((1.0 - w.z.clamp(-1.0, 1.0)) * 0.5) * nt as f32) as usize;
        let phi = w.y.atan2(w.x).rem_euclid(std::f32::consts::TAU);
        let p = (phi / std::f32::consts::TAU * np as f32) as usize;
        t.min(nt - 1) * np + p.min(np - 1)
    };
    let mut observed = vec![0f64; nt * np + 1];
    for i in 0..config.samples {
        let key = |d| unit_float(hash_key(config.seed, i as u64, 0, d));
        match sample(key(0), Vec2::new(key(1), key(2))) {
            Some(w) if w.is_finite() => observed[cell(w.normalize())] += 1.0,
            Some(_) => {
                return Chi2Result {
                    statistic: f64::INFINITY,
                    degrees_of_freedom: 0,
                    p_value: 0.0,
                    valid_samples: 0,
                    expected_valid: 0.0,
                };
            }
            None => observed[nt * np] += 1.0,
        }
    }
    let valid_samples = config.samples - observed[nt * np] as usize;

    let mut expected = vec![0f64; nt * np + 1];
    for t in 0..nt {
        for p in 0..np {
            let z = (1.0 - 2.0 * t as f64 / nt as f64, 1.0 - 2.0 * (t + 1) as f64 / nt as f64);
            let phi =
                (std::f64::consts::TAU * p as f64 / np as f64, std::f64::consts::TAU * (p + 1) as f64 / np as f64);
            expected[t * np + p] = integrate(&pdf, z, phi, 0) * config.samples as f64;
        }
    }
    let expected_valid: f64 = expected[..nt * np].iter().sum();
    expected[nt * np] = (config.samples as f64 - expected_valid).max(0.0);

    // Pool low-expectation cells (in order of expectation) until each pool reaches 5; a last
    // pool that stays below 5 joins the previous group.
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let mut groups: Vec<(f64, f64)> = Vec::new();
    let mut pooled_groups = 0;
    let (mut pool_e, mut pool_o) = (0.0, 0.0);
    for &i in &order {
        if expected[i] < 5.0 {
            pool_e += expected[i];
            pool_o += observed[i];
            if pool_e >= 5.0 {
                groups.push((pool_e, pool_o));
                pooled_groups += 1;
                (pool_e, pool_o) = (0.0, 0.0);
            }
        } else {
            groups.push((expected[i], observed[i]));
        }
    }
    if pool_e > 0.0 || pool_o > 0.0 {
        match groups.get_mut(pooled_groups.max(1) - 1) {
            Some(g) => {
                g.0 += pool_e;
                g.1 += pool_o;
            }
            // Nothing to join: all mass is below the pooling threshold.
            None => groups.push((pool_e.max(1e-3), pool_o)),
        }
    }
    let statistic: f64 = groups.iter().map(|&(e, o)| (o - e) * (o - e) / e).sum();
    let cells = groups.len();
    let dof = cells.saturating_sub(1).max(1);
    let p_value = ChiSquared::new(dof as f64).map(|d| d.sf(statistic)).unwrap_or(0.0);
    Chi2Result { statistic, degrees_of_freedom: dof, p_value, valid_samples, expected_valid }
}
