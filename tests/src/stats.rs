//! The statistics behind the traced-frame tests: is film B the same estimator as film A (the
//! CPU tracer against the GPU's, independent seeds), and is a film's mean a reference value?
//!
//! Both films carry the variance of each pixel's mean (`TraceFilm::variance`), so every
//! comparison is a z-test with a known standard error. One run compares many scenes, each in
//! many 8×8 blocks and three channels, so the family-wise error is controlled over the whole
//! run, and three statistics look at it (each at a third of the family's α, Bonferroni), after
//! the blocks without noise (a constant region: σ ≤ 1e-6 of the value) are compared exactly:
//!
//! | statistic | sees | correction |
//! |---|---|---|
//! | smallest p over every block × channel × scene | a local difference (one wrong material, an edge) | Šidák over all of them |
//! | smallest p over every scene's image mean × channel | a scene-wide bias | Šidák over scenes × channels |
//! | Stouffer's Z per channel over the scenes' image-mean z | a bias shared by all scenes, too small for any one (a uniform 2%) | Šidák over the 3 channels |
//!
//! Pixels are independent (each has its own samples), so a block's or an image's mean has the
//! variance Σ var / n²; the z of a difference adds both films' variances. A scene's three
//! channels come from the same paths and are correlated, so Stouffer's sum runs over scenes
//! (independent renders) one channel at a time; Šidák over correlated tests is conservative.
//! Constant blocks (a black background, the environment seen directly) are no statistical
//! question: they must agree to 1e-6 relative, and are counted apart.

use candela_engine::image::TraceFilm;
pub use candela_engine::sampling::chi2::sidak;
use glam::DVec3;
use statrs::distribution::{ContinuousCDF, Normal};

/// The family-wise significance of one run's comparison.
pub const FAMILY_ALPHA: f64 = 0.01;

/// The two-sided p-value of a standard normal z.
pub fn p_value(z: f64) -> f64 {
    2.0 * Normal::standard().sf(z.abs())
}

/// What the comparisons read of a film, computed once: its 8×8 block means and image mean per
/// channel, each with its variance. A film with a known bias (the negative controls) is these
/// figures scaled (`scaled`), without rendering or resolving the film again.
#[derive(Clone, Debug)]
pub struct FilmStats {
    /// (mean, variance of the mean) of every block, row by row.
    pub blocks: Vec<(DVec3, DVec3)>,
    pub mean: DVec3,
    pub variance: DVec3,
}

/// The side of a block, in pixels.
const BLOCK: u32 = 8;

impl FilmStats {
    pub fn of(film: &TraceFilm) -> FilmStats {
        let (mean, variance) = (film.mean(), film.variance());
        // Σ of the pixel means and of their variances over [x0, x1) × [y0, y1), and the count.
        let sums = |x0: u32, x1: u32, y0: u32, y1: u32| {
            let (mut m, mut v) = (DVec3::ZERO, DVec3::ZERO);
            for y in y0..y1 {
                for x in x0..x1 {
                    m += mean.get(x, y).as_dvec3();
                    v += variance.get(x, y).as_dvec3();
                }
            }
            (m, v, ((x1 - x0) * (y1 - y0)) as f64)
        };
        let mut blocks = Vec::new();
        for by in 0..film.height.div_ceil(BLOCK) {
            for bx in 0..film.width.div_ceil(BLOCK) {
                let (m, v, n) = sums(
                    bx * BLOCK,
                    ((bx + 1) * BLOCK).min(film.width),
                    by * BLOCK,
                    ((by + 1) * BLOCK).min(film.height),
                );
                blocks.push((m / n, v / (n * n)));
            }
        }
        let (m, v, n) = sums(0, film.width, 0, film.height);
        FilmStats { blocks, mean: m / n, variance: v / (n * n) }
    }

    /// The figures of the same film with its mean scaled by `k` (its variances by k²).
    pub fn scaled(&self, k: f64) -> FilmStats {
        FilmStats {
            blocks: self.blocks.iter().map(|&(m, v)| (m * k, v * k * k)).collect(),
            mean: self.mean * k,
            variance: self.variance * k * k,
        }
    }
}

/// The film's image mean and its variance.
pub fn image_mean(film: &TraceFilm) -> (DVec3, DVec3) {
    let stats = FilmStats::of(film);
    (stats.mean, stats.variance)
}

/// One scene's comparison: the z of every block × channel, and of the image mean per channel.
#[derive(Clone, Debug)]
pub struct SceneComparison {
    pub name: String,
    pub block_z: Vec<f64>,
    pub mean_z: [f64; 3],
    /// Blocks with no variance in either film that differ by more than 1e-6 (none may).
    pub exact_mismatches: usize,
    /// The block of the largest |z|, for the failure message.
    pub worst: String,
    /// The first constant block that differs, for the failure message.
    pub mismatch: String,
}

impl SceneComparison {
    pub fn new(name: &str, a: &FilmStats, b: &FilmStats) -> SceneComparison {
        let (mut block_z, mut exact_mismatches, mut worst, mut worst_z) = (Vec::new(), 0, String::new(), 0.0f64);
        let mut mismatch = String::new();
        for (i, (&(ma, va), &(mb, vb))) in a.blocks.iter().zip(&b.blocks).enumerate() {
            for c in 0..3 {
                let (d, var) = (ma[c] - mb[c], va[c] + vb[c]);
                // Constant regions (the environment seen directly, glass of index 1 in a
                // furnace) carry only f32 rounding, ~1e-7 relative: there a z would divide by
                // rounding, so they are compared exactly instead (to 1e-6 relative).
                let scale = ma[c].abs().max(mb[c].abs());
                if var.sqrt() > 1e-6 * scale + 1e-12 {
                    let z = d / var.sqrt();
                    if z.abs() > worst_z.abs() {
                        (worst_z, worst) =
                            (z, format!("block {i} channel {c}: {} vs {} (σ {:.2e})", ma[c], mb[c], var.sqrt()));
                    }
                    block_z.push(z);
                } else if d.abs() > 1e-6 * scale + 1e-9 {
                    if exact_mismatches == 0 {
                        mismatch = format!("block {i} channel {c}: {} vs {} with no noise", ma[c], mb[c]);
                    }
                    exact_mismatches += 1;
                }
            }
        }
        let mean_z = [0, 1, 2].map(|c| {
            let var = a.variance[c] + b.variance[c];
            if var > 0.0 { (a.mean[c] - b.mean[c]) / var.sqrt() } else { 0.0 }
        });
        SceneComparison { name: name.into(), block_z, mean_z, exact_mismatches, worst, mismatch }
    }
}

/// The verdict on a whole run of scene comparisons.
#[derive(Clone, Debug)]
pub struct Verdict {
    pub blocks: usize,
    pub smallest_block_p: f64,
    pub smallest_mean_p: f64,
    /// Per channel, over the scenes.
    pub stouffer_z: [f64; 3],
    pub exact_mismatches: usize,
    /// Why the films differ, if they do: blocks without variance that differ, or one of the
    /// three statistics.
    pub rejected: Option<String>,
    /// The statistics' verdict alone (blocks without variance left out): what the power of the
    /// test is measured on, since a bias that spares constant regions (the environment seen
    /// directly) passes them.
    pub rejected_statistically: Option<String>,
}

impl Verdict {
    /// The three statistics of the module's table at `FAMILY_ALPHA`.
    pub fn of(scenes: &[SceneComparison]) -> Verdict {
        let alpha = FAMILY_ALPHA / 3.0;
        let blocks: usize = scenes.iter().map(|s| s.block_z.len()).sum();
        let (smallest_block_p, block_scene) =
            smallest_p(scenes.iter().flat_map(|s| s.block_z.iter().map(move |&z| (z, s))));
        let (smallest_mean_p, mean_scene) =
            smallest_p(scenes.iter().flat_map(|s| s.mean_z.iter().map(move |&z| (z, s))));
        let means = 3 * scenes.len();
        let stouffer_z =
            [0, 1, 2].map(|c| scenes.iter().map(|s| s.mean_z[c]).sum::<f64>() / (scenes.len() as f64).sqrt());
        let stouffer_p = stouffer_z.iter().map(|&z| p_value(z)).fold(1.0, f64::min);
        let exact_mismatches = scenes.iter().map(|s| s.exact_mismatches).sum();
        let rejected_statistically = if smallest_block_p < sidak(alpha, blocks) {
            let s = block_scene.expect("a block");
            Some(format!("{}: block p {smallest_block_p:.2e} < {:.2e} ({})", s.name, sidak(alpha, blocks), s.worst))
        } else if smallest_mean_p < sidak(alpha, means) {
            let s = mean_scene.expect("a mean");
            Some(format!(
                "{}: image mean p {smallest_mean_p:.2e} < {:.2e} (z {:?})",
                s.name,
                sidak(alpha, means),
                s.mean_z
            ))
        } else if stouffer_p < sidak(alpha, 3) {
            let n = scenes.len();
            Some(format!("Stouffer's Z per channel over {n} scenes {stouffer_z:.2?} (p {stouffer_p:.2e})"))
        } else {
            None
        };
        let rejected = match scenes.iter().find(|s| s.exact_mismatches > 0) {
            Some(s) => Some(format!("{}: {} blocks without noise differ ({})", s.name, s.exact_mismatches, s.mismatch)),
            None => rejected_statistically.clone(),
        };
        Verdict {
            blocks,
            smallest_block_p,
            smallest_mean_p,
            stouffer_z,
            exact_mismatches,
            rejected,
            rejected_statistically,
        }
    }
}

/// The smallest p-value of the z's, and whose it is.
fn smallest_p<'a>(zs: impl Iterator<Item = (f64, &'a SceneComparison)>) -> (f64, Option<&'a SceneComparison>) {
    zs.map(|(z, s)| (p_value(z), s)).fold((1.0, None), |acc, (p, s)| if p < acc.0 { (p, Some(s)) } else { acc })
}

/// The smallest relative bias of film B's mean (scaling it by 1 − b and by 1 + b) that the
/// comparison's statistics reject, to 1e-4, searched up to 20%: how much power the test has.
pub fn smallest_detected_bias(pairs: &[(String, FilmStats, FilmStats)]) -> f64 {
    let rejects = |k: f64| {
        let scenes: Vec<SceneComparison> =
            pairs.iter().map(|(name, a, b)| SceneComparison::new(name, a, &b.scaled(k))).collect();
        Verdict::of(&scenes).rejected_statistically.is_some()
    };
    let (mut lo, mut hi) = (0.0, 0.2);
    if !(rejects(1.0 - hi) && rejects(1.0 + hi)) {
        return f64::INFINITY;
    }
    while hi - lo > 1e-4 {
        let b = 0.5 * (lo + hi);
        if rejects(1.0 - b) && rejects(1.0 + b) { hi = b } else { lo = b }
    }
    hi
}

/// A reference image mean (another renderer's converged render) and its standard error.
#[derive(Clone, Copy, Debug)]
pub struct Reference {
    pub mean: DVec3,
    pub standard_error: DVec3,
}

/// Whether a film's image mean is the `reference`'s: per channel a z-test with both standard
/// errors, Šidák over the three channels of each of the `family` references a run checks, at
/// `FAMILY_ALPHA`. Returns the relative offsets and z's, or why not.
pub fn mean_matches(
    film_mean: DVec3,
    film_variance: DVec3,
    reference: Reference,
    family: usize,
) -> Result<(DVec3, DVec3), String> {
    let Reference { mean: reference, standard_error } = reference;
    let sigma = (film_variance + standard_error * standard_error).map(f64::sqrt);
    let z = (film_mean - reference) / sigma;
    let relative = (film_mean - reference) / reference;
    let alpha = sidak(FAMILY_ALPHA, 3 * family);
    let worst = p_value(z.abs().max_element());
    if worst < alpha {
        Err(format!(
            "mean {film_mean} vs reference {reference}: relative {relative}, z {z} (p {worst:.2e} < {alpha:.2e})"
        ))
    } else {
        Ok((relative, z))
    }
}

/// The smallest relative bias of a film's mean that `mean_matches` rejects (the worse of the
/// two directions): z_crit·σ/mean plus the offset already there.
pub fn smallest_detected_mean_bias(film_mean: DVec3, film_variance: DVec3, reference: Reference, family: usize) -> f64 {
    let Reference { mean: reference, standard_error } = reference;
    let z_crit = Normal::standard().inverse_cdf(1.0 - 0.5 * sidak(FAMILY_ALPHA, 3 * family));
    let sigma = (film_variance + standard_error * standard_error).map(f64::sqrt) / reference;
    let offset = ((film_mean - reference) / reference).abs();
    (z_crit * sigma + offset).min_element()
}

/// Mitsuba 3.9's image means (`scalar_rgb`, path, unbounded depth, box filter, 256²): the
/// Cornell box at 16384 spp (1.07·10⁹ paths; its standard error estimated from our own
/// variance at 10⁶ paths, 0.21–0.31%, scaled by √1070), and `cornell_spheres` at 2048 spp in 16
/// independent batches, its error from their spread (`docs/mitsuba/cornell_spheres_mean.py`
/// on the hand-written `cornell_spheres.xml`).
pub const MITSUBA_CORNELL_BOX: Reference =
    Reference { mean: DVec3::new(0.244420, 0.141436, 0.060006), standard_error: DVec3::new(1.6e-5, 1.2e-5, 5.7e-6) };
pub const MITSUBA_CORNELL_SPHERES: Reference =
    Reference { mean: DVec3::new(0.265786, 0.152097, 0.063765), standard_error: DVec3::new(4.7e-5, 2.1e-5, 9.4e-6) };

/// The Mitsuba scenes a run checks, with their references.
pub const MITSUBA_SCENES: [(&str, Reference); 2] =
    [("cornell_box.ron", MITSUBA_CORNELL_BOX), ("cornell_spheres.ron", MITSUBA_CORNELL_SPHERES)];

/// `film`'s image mean is `reference`'s (`mean_matches` over a family of `family` scenes) and
/// the negative control fails: the same mean biased by 1%. Panics naming `what` otherwise;
/// returns the line a test prints (offsets, z's, the smallest bias detected).
pub fn assert_mean_matches_with_control(what: &str, film: &TraceFilm, reference: Reference, family: usize) -> String {
    let (mean, variance) = image_mean(film);
    let (relative, z) = mean_matches(mean, variance, reference, family).unwrap_or_else(|e| panic!("{what}: {e}"));
    let biased = mean_matches(mean * 1.01, variance * 1.01 * 1.01, reference, family);
    assert!(biased.is_err(), "{what}: the mean biased by 1% passed");
    let detected = smallest_detected_mean_bias(mean, variance, reference, family);
    format!("{what}: relative {relative:.5}, z {z:.2}; smallest bias detected {:.2}%", 100.0 * detected)
}
