//! Procedural solid textures (the notes' 3D textures): a function of the object-space point,
//! not of uv, so a solid's pattern runs through it as if carved from the material — no seams, no
//! stretching, no parameterization needed. Two kinds: a checker of unit cells and gradient noise
//! (Perlin's improved noise: a pseudo-random gradient at each integer lattice point, blended by
//! 6t⁵ − 15t⁴ + 10t³) summed over octaves as fractional Brownian motion (each octave twice the
//! frequency, half the amplitude). The value t ∈ [0, 1] (a checker's cell parity; noise mapped
//! from [−1, 1]) is shown as `low + (high − low)·t` in every channel: a parameter's factor gives
//! it its colour or range. WGSL twin `solid_value` in texture.wgsl, tested against this.
//!
//! The lattice gradients come from a hash of the lattice point (integer arithmetic, the same
//! bits in Rust and WGSL) choosing one of Perlin's twelve cube-edge directions, instead of his
//! permutation table (a table would be one more buffer on the GPU).
//!
//! Solids are point-sampled: a footprint does not filter them (fBm's octaves are not cut off by
//! it either), so a pattern finer than a pixel aliases as an unfiltered image texture would.

use glam::{IVec3, Vec3};

/// Which function of the point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum SolidKind {
    /// Unit cells alternating 0 and 1 (the sum of the cell's integer coordinates, mod 2).
    Checker,
    /// Gradient noise, fBm over `octaves`.
    Noise,
}

/// A solid texture: its kind, how many cells (or noise lattice steps) per object-space unit,
/// the fBm octaves (noise only, 1…8), and the value range shown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolidTexture {
    pub kind: SolidKind,
    pub frequency: f32,
    pub octaves: u32,
    pub low: f32,
    pub high: f32,
}

/// The most fBm octaves: past 8 an octave's amplitude is under 1/256 of the first's.
pub const MAX_OCTAVES: u32 = 8;

impl SolidTexture {
    /// The texel this solid shows at object-space point `p`: its value in RGB, alpha 1.
    pub fn value(&self, p: Vec3) -> f32 {
        let q = p * self.frequency;
        let t = match self.kind {
            SolidKind::Checker => {
                let cell = q.floor();
                ((cell.x + cell.y + cell.z).rem_euclid(2.0) == 1.0) as u32 as f32
            }
            SolidKind::Noise => (0.5 + 0.5 * fbm(q, self.octaves)).clamp(0.0, 1.0),
        };
        self.low + (self.high - self.low) * t
    }
}

/// Fractional Brownian motion: Σₒ 2⁻ᵒ·noise(2ᵒ·p) over `octaves`, divided by Σₒ 2⁻ᵒ so it stays
/// in noise's range.
pub fn fbm(p: Vec3, octaves: u32) -> f32 {
    let (mut sum, mut weight, mut amplitude, mut q) = (0.0, 0.0, 1.0, p);
    for _ in 0..octaves.clamp(1, MAX_OCTAVES) {
        sum += amplitude * gradient_noise(q);
        weight += amplitude;
        amplitude *= 0.5;
        q *= 2.0;
    }
    sum / weight
}

/// Perlin's improved noise at `p`, in about [−1, 1]; 0 at every lattice point.
pub fn gradient_noise(p: Vec3) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    let base = cell.as_ivec3();
    let fade = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    let corner = |dx: i32, dy: i32, dz: i32| {
        let offset = Vec3::new(dx as f32, dy as f32, dz as f32);
        lattice_gradient(base + IVec3::new(dx, dy, dz)).dot(f - offset)
    };
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let x00 = lerp(corner(0, 0, 0), corner(1, 0, 0), fade.x);
    let x10 = lerp(corner(0, 1, 0), corner(1, 1, 0), fade.x);
    let x01 = lerp(corner(0, 0, 1), corner(1, 0, 1), fade.x);
    let x11 = lerp(corner(0, 1, 1), corner(1, 1, 1), fade.x);
    lerp(lerp(x00, x10, fade.y), lerp(x01, x11, fade.y), fade.z)
}

/// One of the twelve directions from a cube's centre to its edges' midpoints, by a hash of the
/// lattice point.
fn lattice_gradient(cell: IVec3) -> Vec3 {
    const EDGES: [Vec3; 12] = [
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::new(0.0, -1.0, 1.0),
        Vec3::new(0.0, 1.0, -1.0),
        Vec3::new(0.0, -1.0, -1.0),
    ];
    EDGES[(lattice_hash(cell) % 12) as usize]
}

/// A hash of a lattice point: each coordinate's bits folded in by a multiply and xor-shift
/// (the lowbias32 finaliser), u32 wrapping arithmetic as in WGSL.
pub fn lattice_hash(cell: IVec3) -> u32 {
    let mut h = 0x9e37_79b9u32;
    for c in [cell.x, cell.y, cell.z] {
        h = mix(h ^ c as u32);
    }
    h
}

fn mix(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The checker alternates across every face of a cell, in object space's three axes.
    #[test]
    fn the_checker_alternates_between_neighbouring_cells() {
        let s = SolidTexture { kind: SolidKind::Checker, frequency: 2.0, octaves: 1, low: 0.25, high: 0.75 };
        let p = Vec3::new(0.1, 0.1, 0.1); // Cell (0, 0, 0): even.
        assert_eq!(s.value(p), 0.25);
        for step in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::NEG_X] {
            assert_eq!(s.value(p + step * 0.5), 0.75, "one cell along {step}");
            assert_eq!(s.value(p + step), 0.25, "two cells along {step}");
        }
    }

    /// Noise is 0 at lattice points, continuous (a small step moves it a little: its gradient is
    /// a few units per lattice step at most, so a step of 1.7e-4 moves it under 1e-3), stays
    /// within [−1, 1], and is not constant: over a thousand points its standard deviation is
    /// over 0.1 (a good part of its range).
    #[test]
    fn noise_is_zero_on_the_lattice_continuous_bounded_and_varied() {
        assert_eq!(gradient_noise(Vec3::new(3.0, -2.0, 7.0)), 0.0);
        let (mut sum, mut sum2, n) = (0.0f64, 0.0f64, 1000);
        for i in 0..n {
            let p = Vec3::new(i as f32 * 0.137, (i * 7 % 13) as f32 * 0.291, (i * 3 % 17) as f32 * 0.173);
            let v = gradient_noise(p);
            assert!(v.abs() <= 1.0, "{v} at {p}");
            assert!((gradient_noise(p + Vec3::splat(1e-4)) - v).abs() < 1e-3, "a jump at {p}");
            let f = fbm(p, 5);
            assert!(f.abs() <= 1.0, "fbm {f} at {p}");
            sum += v as f64;
            sum2 += (v * v) as f64;
        }
        let sd = (sum2 / n as f64 - (sum / n as f64).powi(2)).sqrt();
        println!("one octave of noise over {n} points: standard deviation {sd:.3}");
        // Measured 0.27 (see the print): 0.1 is about a third of it; a hash that ignored a coordinate or
        // a constant gradient would leave a fraction of that.
        assert!(sd > 0.1, "noise barely varies: standard deviation {sd}");
    }

    /// Different lattice points get different gradients often: a hash that ignored a coordinate
    /// would give every point along it the same one.
    #[test]
    fn the_hash_reads_every_coordinate() {
        for axis in [IVec3::X, IVec3::Y, IVec3::Z] {
            let distinct: std::collections::HashSet<u32> = (0..64).map(|i| lattice_hash(axis * i) % 12).collect();
            assert!(distinct.len() >= 10, "along {axis}: {} of 12 gradients", distinct.len());
        }
    }
}
