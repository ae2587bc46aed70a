//! Per-pixel sample streams: `independent`, `stratified` (jittered strata, shuffled per
//! dimension) and `sobol` (Owen-scrambled Sobol points, shuffled per dimension pair — Burley 2020,
//! "Practical Hash-based Owen Scrambling"). Each value is a pure function of (seed, pixel,
//! sample, dimension).

use glam::Vec2;

use super::rng::{hash_key, unit_float};

/// The WGSL twin of `PixelSampler` (`sampler.wgsl`), bit for bit; it needs `RNG_WGSL` before it.
pub const SAMPLER_WGSL: &str = include_str!("sampler.wgsl");

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SamplerKind {
    #[default]
    Independent,
    Stratified,
    Sobol,
}

/// The sample stream of one pixel sample. `spp` is the number of samples a pass takes per pixel
/// (strata are laid over each batch of `spp` consecutive sample indices).
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler {
    kind: SamplerKind,
    seed: u64,
    pixel: u64,
    sample: u64,
    spp: u64,
    dimension: u64,
}

impl PixelSampler {
    pub fn new(kind: SamplerKind, seed: u64, pixel: u64, sample: u64, spp: u64) -> PixelSampler {
        PixelSampler { kind, seed, pixel, sample, spp: spp.max(1), dimension: 0 }
    }

    fn hash(&self, salt: u64) -> u64 {
        hash_key(self.seed, self.pixel, salt, self.dimension)
    }

    pub fn next_1d(&mut self) -> f32 {
        let u = match self.kind {
            SamplerKind::Independent => unit_float(hash_key(self.seed, self.pixel, self.sample, self.dimension)),
            SamplerKind::Stratified => {
                let (batch, index) = (self.sample / self.spp, self.sample % self.spp);
                let key = self.hash(batch);
                let stratum = permute(index as u32, self.spp as u32, key as u32);
                let jitter = unit_float(hash_key(self.seed, self.pixel, self.sample, self.dimension ^ 0x5EED));
                ((stratum as f32 + jitter) / self.spp as f32).min(ONE_MINUS_EPSILON)
            }
            SamplerKind::Sobol => {
                let index = nested_uniform_scramble(self.sample as u32, self.hash(u64::MAX) as u32);
                let x = nested_uniform_scramble(index.reverse_bits(), self.hash(u64::MAX - 1) as u32);
                x as f32 * (1.0 / 4_294_967_296.0)
            }
        };
        self.dimension += 1;
        u.min(ONE_MINUS_EPSILON)
    }

    pub fn next_2d(&mut self) -> Vec2 {
        let v = match self.kind {
            SamplerKind::Independent => {
                let x = unit_float(hash_key(self.seed, self.pixel, self.sample, self.dimension));
                let y = unit_float(hash_key(self.seed, self.pixel, self.sample, self.dimension + 1));
                Vec2::new(x, y)
            }
            SamplerKind::Stratified => {
                let nx = (self.spp as f64).sqrt().ceil() as u64;
                let ny = self.spp.div_ceil(nx);
                let (batch, index) = (self.sample / self.spp, self.sample % self.spp);
                let stratum = permute(index as u32, (nx * ny) as u32, self.hash(batch) as u32) as u64;
                let jx = unit_float(hash_key(self.seed, self.pixel, self.sample, self.dimension ^ 0x5EED));
                let jy = unit_float(hash_key(self.seed, self.pixel, self.sample, (self.dimension + 1) ^ 0x5EED));
                Vec2::new(((stratum % nx) as f32 + jx) / nx as f32, ((stratum / nx) as f32 + jy) / ny as f32)
            }
            SamplerKind::Sobol => {
                let index = nested_uniform_scramble(self.sample as u32, self.hash(u64::MAX) as u32);
                let (x, y) = sobol_2d(index);
                let x = nested_uniform_scramble(x, self.hash(u64::MAX - 1) as u32);
                let y = nested_uniform_scramble(y, self.hash(u64::MAX - 2) as u32);
                Vec2::new(x as f32, y as f32) * (1.0 / 4_294_967_296.0)
            }
        };
        self.dimension += 2;
        v.min(Vec2::splat(ONE_MINUS_EPSILON))
    }
}

/// The largest f32 below 1.
const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// The first two Sobol dimensions as 32-bit fixed-point: van der Corput, and the generator
/// matrix of the polynomial x + 1 (direction numbers v₁ = 2³¹, vₖ = vₖ₋₁ ⊕ (vₖ₋₁ ≫ 1)).
fn sobol_2d(index: u32) -> (u32, u32) {
    let x = index.reverse_bits();
    let (mut y, mut v, mut i) = (0u32, 1u32 << 31, index);
    while i != 0 {
        if i & 1 != 0 {
            y ^= v;
        }
        i >>= 1;
        v ^= v >> 1;
    }
    (x, y)
}

/// Owen scrambling by hashing (Laine & Karras 2011, Burley 2020's constants): a random
/// permutation of the binary tree of digit prefixes, applied from the top digit down.
fn nested_uniform_scramble(x: u32, seed: u32) -> u32 {
    let mut v = x.reverse_bits();
    v = v.wrapping_add(seed);
    v ^= v.wrapping_mul(0x6c50_b47c);
    v ^= v.wrapping_mul(0xb82f_1e52);
    v ^= v.wrapping_mul(0xc7af_e638);
    v ^= v.wrapping_mul(0x8d22_f6e6);
    v.reverse_bits()
}

/// A pseudorandom permutation of 0..len (Kensler 2013, "Correlated Multi-Jittered Sampling"):
/// a hash-based bijection on the next power of two, cycle-walked back into range.
fn permute(mut i: u32, len: u32, p: u32) -> u32 {
    if len <= 1 {
        return 0;
    }
    let mut w = len - 1;
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170_893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929_eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935_fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dc_b303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e50_1cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860_a3df);
        i &= w;
        i ^= i >> 5;
        if i < len {
            return (i.wrapping_add(p)) % len;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_is_a_bijection() {
        for len in [1u32, 2, 7, 16, 100] {
            let mut seen: Vec<u32> = (0..len).map(|i| permute(i, len, 0xdead_beef)).collect();
            seen.sort();
            assert_eq!(seen, (0..len).collect::<Vec<_>>());
        }
    }

    #[test]
    fn stratified_and_sobol_put_one_sample_in_each_stratum() {
        // 16 samples: stratified fills every cell of a 4×4 grid; scrambled Sobol points are a
        // (0, 4, 2)-net: one per cell of every 2^a × 2^b elementary box with a + b = 4.
        for kind in [SamplerKind::Stratified, SamplerKind::Sobol] {
            let points: Vec<Vec2> = (0..16).map(|s| PixelSampler::new(kind, 3, 42, s, 16).next_2d()).collect();
            let mut cells = [0; 16];
            for p in &points {
                cells[(p.y * 4.0) as usize * 4 + (p.x * 4.0) as usize] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "{kind:?}: {cells:?}");
            if kind == SamplerKind::Sobol {
                let mut strips = [0; 16];
                for p in &points {
                    strips[(p.x * 16.0) as usize] += 1;
                }
                assert!(strips.iter().all(|&c| c == 1), "1×16 boxes: {strips:?}");
            }
        }
    }

    #[test]
    fn streams_are_reproducible_and_differ_per_pixel() {
        let a: Vec<f32> = (0..8).map(|s| PixelSampler::new(SamplerKind::Sobol, 1, 5, s, 8).next_1d()).collect();
        let b: Vec<f32> = (0..8).map(|s| PixelSampler::new(SamplerKind::Sobol, 1, 5, s, 8).next_1d()).collect();
        let c: Vec<f32> = (0..8).map(|s| PixelSampler::new(SamplerKind::Sobol, 1, 6, s, 8).next_1d()).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().all(|&u| (0.0..1.0).contains(&u)));
    }
}
