//! A counter-based generator: a random number is a pure function of its key, not of a stream's
//! history, so any sample of any pixel can be computed alone and in any order.

/// The WGSL twin of `hash_key` and `unit_float` (`rng.wgsl`), bit for bit.
pub const RNG_WGSL: &str = include_str!("rng.wgsl");

/// A 64-bit finaliser with full avalanche (Pelle Evensen's "moremur", a stronger variant of
/// SplitMix64's): every input bit affects every output bit with probability ≈ ½.
fn mix(mut x: u64) -> u64 {
    x ^= x >> 27;
    x = x.wrapping_mul(0x3C79_AC49_2BA7_B653);
    x ^= x >> 33;
    x = x.wrapping_mul(0x1C69_B3F7_4AC4_AE35);
    x ^ (x >> 27)
}

/// Hashes a key (seed, pixel, sample, dimension) by chaining the mixer, so keys that differ in
/// any component (not only in their XOR) give independent outputs.
pub fn hash_key(seed: u64, pixel: u64, sample: u64, dimension: u64) -> u64 {
    let mut h = mix(seed ^ 0x9E37_79B9_7F4A_7C15);
    h = mix(h ^ pixel);
    h = mix(h ^ sample.wrapping_mul(0xD1B5_4A32_D192_ED03));
    mix(h ^ dimension.wrapping_mul(0xABC9_8388_FB8F_AC03))
}

/// The top 24 bits as a float in [0, 1): exactly representable, never 1.
pub fn unit_float(bits: u64) -> f32 {
    (bits >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_decorrelated_across_each_key_component() {
        // Mean ½ and variance 1/12 over 10⁵ draws varying only one component at a time.
        for vary in 0..4 {
            let n = 100_000u64;
            let (mut sum, mut sq, mut lag) = (0.0f64, 0.0f64, 0.0f64);
            let mut prev = 0.5;
            for i in 0..n {
                let k = [7, 11, 13, 17].map(|c: u64| c);
                let mut key = k;
                key[vary] = i;
                let u = unit_float(hash_key(key[0], key[1], key[2], key[3])) as f64;
                sum += u;
                sq += u * u;
                lag += (u - 0.5) * (prev - 0.5);
                prev = u;
            }
            let mean = sum / n as f64;
            let var = sq / n as f64 - mean * mean;
            // 5σ bounds: σ(mean) = √(1/12/n) ≈ 9e-4; σ(lag-1 covariance) ≈ 1/12/√n ≈ 2.6e-4.
            assert!((mean - 0.5).abs() < 5e-3, "component {vary}: mean {mean}");
            assert!((var - 1.0 / 12.0).abs() < 3e-3, "component {vary}: variance {var}");
            assert!((lag / n as f64).abs() < 1.5e-3, "component {vary}: lag-1 correlation");
        }
        assert!(unit_float(u64::MAX) < 1.0);
    }
}
