//! The filters against what they must be: exact on constants and at texel centres, the mip level
//! of a known footprint, a minified sRGB checker's linear mean, periodic under repeat, and closer
//! to the footprint's true average the further down the progression.

use glam::{Vec2, Vec4};

use super::*;
use crate::sampling::{hash_key, unit_float};

/// Test draws from the engine's counter-based generator, one counter after another.
struct Rng {
    seed: u64,
    counter: u64,
}

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng { seed, counter: 0 }
    }

    fn next_f32(&mut self) -> f32 {
        self.counter += 1;
        unit_float(hash_key(self.seed, 0, self.counter, 0))
    }
}

fn checker(size: u32, cell: u32) -> Texture {
    let texels = (0..size * size)
        .map(|i| {
            let (x, y) = (i % size / cell, i / size / cell);
            if (x + y) % 2 == 0 { [0, 0, 0, 255] } else { [255, 255, 255, 255] }
        })
        .collect();
    Texture::from_rgba8(size, size, texels, ColorSpace::Srgb).unwrap()
}

fn sampler(filter: TextureFilter) -> Sampler {
    Sampler { filter, ..Sampler::default() }
}

fn random_footprint(rng: &mut Rng, scale: f32) -> Footprint {
    let mut r = || rng.next_f32() * 2.0 - 1.0;
    Footprint {
        uv: Vec2::new(r() * 3.0, r() * 3.0),
        duv_dx: Vec2::new(r(), r()) * scale,
        duv_dy: Vec2::new(r(), r()) * scale * 0.1,
    }
}

#[test]
fn every_filter_returns_a_constant_texture() {
    let c = [40u8, 90, 200, 128];
    let t = Texture::from_rgba8(37, 19, vec![c; 37 * 19], ColorSpace::Srgb).unwrap();
    let expected = t.texel(0, 0, 0);
    let mut rng = Rng::new(7);
    for filter in TextureFilter::ALL {
        for mode in [WrapMode::Repeat, WrapMode::Clamp, WrapMode::MirroredRepeat] {
            let s = Sampler { filter, wrap: Wrap::both(mode), ..Sampler::default() };
            for scale in [0.0, 1e-3, 0.05, 2.0] {
                let f = random_footprint(&mut rng, scale);
                // Weights sum to one in f32: 1e-5 of a value near 1.
                let got = sample(&t, &s, &f);
                assert!(got.abs_diff_eq(expected, 1e-5), "{filter} {mode:?} {f:?}: {got} vs {expected}");
            }
        }
    }
}

#[test]
fn point_filters_read_texels_at_their_centres() {
    let t = checker(4, 1);
    for (x, y) in [(0u32, 0u32), (1, 0), (3, 2)] {
        let uv = (Vec2::new(x as f32, y as f32) + 0.5) / 4.0;
        let texel = t.texel(0, x, y);
        assert_eq!(sample(&t, &sampler(TextureFilter::Nearest), &Footprint::point(uv)), texel);
        assert_eq!(sample(&t, &sampler(TextureFilter::Bilinear), &Footprint::point(uv)), texel);
    }
    // Half way between a black and a white texel centre, bilinear reads their linear mean.
    let mid = sample(&t, &sampler(TextureFilter::Bilinear), &Footprint::point(Vec2::new(1.0 / 4.0, 0.5 / 4.0)));
    assert!((mid.x - 0.5).abs() < 1e-6, "{mid}");
}

#[test]
fn trilinear_reads_the_level_of_its_footprint() {
    let mut values = vec![[0u8; 4]; 64 * 64];
    for (i, v) in values.iter_mut().enumerate() {
        *v = [(i * 37 % 251) as u8, (i * 11 % 253) as u8, 7, 255];
    }
    let t = Texture::from_rgba8(64, 64, values, ColorSpace::Linear).unwrap();
    let uv = Vec2::new(0.3, 0.6);
    for level in 0..t.levels().len() {
        let texels = (1u32 << level) as f32 / 64.0;
        let f = Footprint { uv, duv_dx: Vec2::new(texels, 0.0), duv_dy: Vec2::new(0.0, texels * 0.5) };
        assert_eq!(f.isotropic_level(Vec2::splat(64.0)), level as f32);
        let got = sample(&t, &sampler(TextureFilter::Trilinear), &f);
        assert_eq!(got, bilinear(&t, level, Wrap::default(), uv), "level {level}");
    }
}

/// The notes' gamma trap: a black/white checker seen from far away is linear 0.5 (sRGB 188),
/// because texels are decoded before they are averaged. The bound is half an 8-bit sRGB step
/// at 0.5 (see `image.rs`).
#[test]
fn a_minified_srgb_checker_reads_half_in_linear() {
    let t = checker(64, 1);
    let whole = Footprint { uv: Vec2::splat(0.5), duv_dx: Vec2::new(1.0, 0.0), duv_dy: Vec2::new(0.0, 1.0) };
    for filter in [TextureFilter::Trilinear, TextureFilter::Anisotropic, TextureFilter::Ewa] {
        let got = sample(&t, &sampler(filter), &whole);
        // Derived: the 1×1 level reads the stored sRGB code nearest 0.5, at most half a code
        // step (0.006 / 2 at linear 0.5) away.
        assert!((got.x - 0.5).abs() < 0.003, "{filter}: {got}");
    }
    // Nearest reads one texel: black or white, never grey.
    let n = sample(&t, &sampler(TextureFilter::Nearest), &whole).x;
    assert!(n == 0.0 || n == 1.0);
}

#[test]
fn repeat_is_periodic_and_mirror_reflects() {
    let t = checker(8, 2);
    let mut rng = Rng::new(3);
    for filter in TextureFilter::ALL {
        let s = sampler(filter);
        for _ in 0..50 {
            let f = random_footprint(&mut rng, 0.1);
            let shifted = Footprint { uv: f.uv + Vec2::new(2.0, -3.0), ..f };
            // Whole periods move uv by integers, exact in f32 for |uv| < 8: 1e-5 allows for the
            // texel coordinate's rounding.
            assert!(sample(&t, &s, &f).abs_diff_eq(sample(&t, &s, &shifted), 1e-5), "{filter} {f:?}");
        }
    }
    let m =
        Sampler { filter: TextureFilter::Nearest, wrap: Wrap::both(WrapMode::MirroredRepeat), ..Sampler::default() };
    for x in 0..8 {
        let inside = Footprint::point(Vec2::new((x as f32 + 0.5) / 8.0, 0.1));
        let mirrored = Footprint::point(Vec2::new(2.0 - (x as f32 + 0.5) / 8.0, 0.1));
        assert_eq!(sample(&t, &m, &inside), sample(&t, &m, &mirrored));
    }
}

/// The footprint's true average: level-0 point lookups on a fine grid over the parallelogram
/// ±½ duv_dx ± ½ duv_dy (a pixel's box filter), the reference the sweep also uses.
fn box_average(t: &Texture, f: &Footprint) -> Vec4 {
    const N: usize = 64;
    let mut sum = Vec4::ZERO;
    for i in 0..N {
        for j in 0..N {
            let (a, b) = ((i as f32 + 0.5) / N as f32 - 0.5, (j as f32 + 0.5) / N as f32 - 0.5);
            sum += nearest(t, 0, Wrap::default(), f.uv + f.duv_dx * a + f.duv_dy * b);
        }
    }
    sum / (N * N) as f32
}

/// RMS error of each filter against the box average over random footprints (major axis 4–32
/// texels, anisotropy 1–64, past the clamp of 16) on a checker of 2-texel cells.
fn rms_errors(t: &Texture, seed: u64) -> Vec<(TextureFilter, f32)> {
    let mut rng = Rng::new(seed);
    let footprints: Vec<Footprint> = (0..300)
        .map(|_| {
            let angle = rng.next_f32() * std::f32::consts::TAU;
            let major = (4.0 + 28.0 * rng.next_f32()) / 128.0;
            let minor = major / (1.0 + 63.0 * rng.next_f32());
            let axis = Vec2::from_angle(angle);
            Footprint {
                uv: Vec2::new(rng.next_f32(), rng.next_f32()),
                duv_dx: axis * major,
                duv_dy: axis.perp() * minor,
            }
        })
        .collect();
    let references: Vec<Vec4> = footprints.iter().map(|f| box_average(t, f)).collect();
    TextureFilter::ALL
        .into_iter()
        .map(|filter| {
            let s = sampler(filter);
            let mse: f32 =
                footprints.iter().zip(&references).map(|(f, r)| (sample(t, &s, f).x - r.x).powi(2)).sum::<f32>()
                    / footprints.len() as f32;
            (filter, mse.sqrt())
        })
        .collect()
}

/// Measured (seed 11): nearest 0.493, bilinear 0.331, trilinear 0.098, anisotropic 0.036,
/// ewa 0.042. EWA's Gaussian is not the box the reference integrates, so against it EWA sits
/// just behind the anisotropic probes, whose line of box-filtered mips is that box's shape
/// (`docs/textures.md` discusses the trade: the Gaussian aliases less). The test holds the
/// progression's order and EWA within 1.5× of anisotropic (measured 1.16×).
#[test]
fn filters_approach_the_footprint_average_in_order() {
    let t = checker(128, 2);
    let errors = rms_errors(&t, 11);
    let e: Vec<f32> = errors.iter().map(|&(_, e)| e).collect();
    let [nearest, bilinear, trilinear, anisotropic, ewa] = e[..] else { unreachable!() };
    assert!(nearest > bilinear && bilinear > trilinear && trilinear > anisotropic, "{errors:?}");
    // Measured: ewa 1.16× anisotropic (0.042 / 0.036); 1.5 is ~1.3× that ratio, and
    // trilinear (0.098) is 2.3× ewa.
    assert!(ewa < trilinear && ewa <= 1.5 * anisotropic, "{errors:?}");
}
