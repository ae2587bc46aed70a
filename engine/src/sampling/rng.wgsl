// The counter-based generator of `sampling/rng.rs` (`hash_key`, `unit_float`) in WGSL, bit for
// bit. WGSL has no 64-bit integers: a u64 is a vec2<u32> (x the low word, y the high word), and
// the mixer's 64-bit wrapping products are built from 16-bit partial products.

// The full 64-bit product of two u32, as (low, high).
fn mul_wide(a: u32, b: u32) -> vec2<u32> {
    let a0 = a & 0xffffu;
    let a1 = a >> 16u;
    let b0 = b & 0xffffu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
    // At most 3·(2¹⁶ − 1): no overflow.
    let mid = (p00 >> 16u) + (p01 & 0xffffu) + (p10 & 0xffffu);
    let low = (p00 & 0xffffu) | (mid << 16u);
    let high = p11 + (p01 >> 16u) + (p10 >> 16u) + (mid >> 16u);
    return vec2<u32>(low, high);
}

// a·b mod 2⁶⁴ (Rust's `wrapping_mul`).
fn mul64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let low = mul_wide(a.x, b.x);
    // The cross terms only reach the high word; their own high halves fall off the top.
    return vec2<u32>(low.x, low.y + a.x * b.y + a.y * b.x);
}

// x >> k for 0 < k < 64.
fn shr64(x: vec2<u32>, k: u32) -> vec2<u32> {
    if k >= 32u {
        return vec2<u32>(x.y >> (k - 32u), 0u);
    }
    return vec2<u32>((x.x >> k) | (x.y << (32u - k)), x.y >> k);
}

// `rng::mix` (Pelle Evensen's moremur).
fn mix64(v: vec2<u32>) -> vec2<u32> {
    var x = v;
    x = x ^ shr64(x, 27u);
    x = mul64(x, vec2<u32>(0x2BA7B653u, 0x3C79AC49u));
    x = x ^ shr64(x, 33u);
    x = mul64(x, vec2<u32>(0x4AC4AE35u, 0x1C69B3F7u));
    return x ^ shr64(x, 27u);
}

// `rng::hash_key` for a 64-bit seed and sample and 32-bit pixel and dimension (the samplers'
// salts use the whole 64 bits of the sample slot).
fn hash_key_wide(seed: vec2<u32>, pixel: u32, sample: vec2<u32>, dimension: u32) -> vec2<u32> {
    var h = mix64(seed ^ vec2<u32>(0x7F4A7C15u, 0x9E3779B9u));
    h = mix64(h ^ vec2<u32>(pixel, 0u));
    h = mix64(h ^ mul64(sample, vec2<u32>(0xD192ED03u, 0xD1B54A32u)));
    return mix64(h ^ mul64(vec2<u32>(dimension, 0u), vec2<u32>(0xFB8FAC03u, 0xABC98388u)));
}

// `rng::hash_key` for a 64-bit seed and 32-bit pixel, sample and dimension.
fn hash_key(seed: vec2<u32>, pixel: u32, sample: u32, dimension: u32) -> vec2<u32> {
    return hash_key_wide(seed, pixel, vec2<u32>(sample, 0u), dimension);
}

// `rng::unit_float`: the top 24 bits as a float in [0, 1).
fn unit_float(bits: vec2<u32>) -> f32 {
    return f32(bits.y >> 8u) * (1.0 / 16777216.0);
}

// `material::blend_threshold`: a ray's uniform threshold for a blended surface's alpha, hashed
// from the ray's bits in the instance's frame and the primitive (here because it needs only the
// hash).
fn blend_threshold(origin: vec3<f32>, dir: vec3<f32>, prim: u32) -> f32 {
    let seed = vec2<u32>(bitcast<u32>(origin.x), bitcast<u32>(origin.y));
    let sample = vec2<u32>(bitcast<u32>(dir.x), bitcast<u32>(dir.y));
    let dimension = bitcast<u32>(dir.z) ^ (prim * 0x9E3779B1u);
    return unit_float(hash_key_wide(seed, bitcast<u32>(origin.z), sample, dimension));
}
