// Per-pixel sample streams: the WGSL twin of `sampling/sampler.rs` (`PixelSampler`), bit for
// bit: independent, stratified and Owen-scrambled Sobol values keyed by (seed, pixel, sample,
// dimension). Needs `rng.wgsl` before it. Samples and pixels are 32-bit here (the tracer's
// dispatches never reach 2³² of either).

const SAMPLER_INDEPENDENT: u32 = 0u;
const SAMPLER_STRATIFIED: u32 = 1u;
const SAMPLER_SOBOL: u32 = 2u;
// The largest f32 below 1.
const ONE_MINUS_EPSILON: f32 = 0.99999994;
// `dimension ^ 0x5EED`: the jitter's key within a stratum.
const JITTER_SALT: u32 = 0x5EEDu;

struct PixelSampler {
    kind: u32,
    seed: vec2<u32>,
    pixel: u32,
    sample: u32,
    spp: u32,
    dimension: u32,
}

fn pixel_sampler(kind: u32, seed: vec2<u32>, pixel: u32, sample: u32, spp: u32) -> PixelSampler {
    return PixelSampler(kind, seed, pixel, sample, max(spp, 1u), 0u);
}

// `PixelSampler::hash`: the key with a 64-bit salt in the sample slot.
fn sampler_hash(s: PixelSampler, salt: vec2<u32>) -> vec2<u32> {
    return hash_key_wide(s.seed, s.pixel, salt, s.dimension);
}

fn sampler_unit(s: PixelSampler, dimension: u32) -> f32 {
    return unit_float(hash_key(s.seed, s.pixel, s.sample, dimension));
}

// u64::MAX − k as a salt.
fn salt_from_top(k: u32) -> vec2<u32> {
    return vec2<u32>(0xffffffffu - k, 0xffffffffu);
}

fn next_1d(s: ptr<function, PixelSampler>) -> f32 {
    let p = *s;
    var u = 0.0;
    switch p.kind {
        case SAMPLER_STRATIFIED: {
            let batch = p.sample / p.spp;
            let index = p.sample % p.spp;
            let key = sampler_hash(p, vec2<u32>(batch, 0u));
            let stratum = permute(index, p.spp, key.x);
            let jitter = sampler_unit(p, p.dimension ^ JITTER_SALT);
            u = min((f32(stratum) + jitter) / f32(p.spp), ONE_MINUS_EPSILON);
        }
        case SAMPLER_SOBOL: {
            let index = nested_uniform_scramble(p.sample, sampler_hash(p, salt_from_top(0u)).x);
            let x = nested_uniform_scramble(reverseBits(index), sampler_hash(p, salt_from_top(1u)).x);
            u = f32(x) * (1.0 / 4294967296.0);
        }
        default: {
            u = sampler_unit(p, p.dimension);
        }
    }
    (*s).dimension = p.dimension + 1u;
    return min(u, ONE_MINUS_EPSILON);
}

fn next_2d(s: ptr<function, PixelSampler>) -> vec2<f32> {
    let p = *s;
    var v = vec2<f32>(0.0);
    switch p.kind {
        case SAMPLER_STRATIFIED: {
            // The CPU's ⌈√spp⌉ (in f64): the least n with n² ≥ spp, the f32 root corrected to it.
            var nx = u32(ceil(sqrt(f32(p.spp))));
            if nx * nx < p.spp {
                nx += 1u;
            }
            if nx > 1u && (nx - 1u) * (nx - 1u) >= p.spp {
                nx -= 1u;
            }
            let ny = (p.spp + nx - 1u) / nx;
            let batch = p.sample / p.spp;
            let index = p.sample % p.spp;
            let stratum = permute(index, nx * ny, sampler_hash(p, vec2<u32>(batch, 0u)).x);
            let jx = sampler_unit(p, p.dimension ^ JITTER_SALT);
            let jy = sampler_unit(p, (p.dimension + 1u) ^ JITTER_SALT);
            v = vec2<f32>((f32(stratum % nx) + jx) / f32(nx), (f32(stratum / nx) + jy) / f32(ny));
        }
        case SAMPLER_SOBOL: {
            let index = nested_uniform_scramble(p.sample, sampler_hash(p, salt_from_top(0u)).x);
            let xy = sobol_2d(index);
            let x = nested_uniform_scramble(xy.x, sampler_hash(p, salt_from_top(1u)).x);
            let y = nested_uniform_scramble(xy.y, sampler_hash(p, salt_from_top(2u)).x);
            v = vec2<f32>(f32(x), f32(y)) * (1.0 / 4294967296.0);
        }
        default: {
            v = vec2<f32>(sampler_unit(p, p.dimension), sampler_unit(p, p.dimension + 1u));
        }
    }
    (*s).dimension = p.dimension + 2u;
    return min(v, vec2<f32>(ONE_MINUS_EPSILON));
}

// `sobol_2d`: van der Corput and the x + 1 generator matrix, as 32-bit fixed point.
fn sobol_2d(index: u32) -> vec2<u32> {
    let x = reverseBits(index);
    var y = 0u;
    var v = 1u << 31u;
    var i = index;
    while i != 0u {
        if (i & 1u) != 0u {
            y ^= v;
        }
        i >>= 1u;
        v ^= v >> 1u;
    }
    return vec2<u32>(x, y);
}

// `nested_uniform_scramble` (Laine–Karras, Burley's constants).
fn nested_uniform_scramble(x: u32, seed: u32) -> u32 {
    var v = reverseBits(x);
    v += seed;
    v ^= v * 0x6c50b47cu;
    v ^= v * 0xb82f1e52u;
    v ^= v * 0xc7afe638u;
    v ^= v * 0x8d22f6e6u;
    return reverseBits(v);
}

// `permute` (Kensler 2013): a hash bijection on the next power of two, cycle-walked into range.
fn permute(index: u32, len: u32, p: u32) -> u32 {
    if len <= 1u {
        return 0u;
    }
    var w = len - 1u;
    w |= w >> 1u;
    w |= w >> 2u;
    w |= w >> 4u;
    w |= w >> 8u;
    w |= w >> 16u;
    var i = index;
    loop {
        i ^= p;
        i *= 0xe170893du;
        i ^= p >> 16u;
        i ^= (i & w) >> 4u;
        i ^= p >> 8u;
        i *= 0x0929eb3fu;
        i ^= p >> 23u;
        i ^= (i & w) >> 1u;
        i *= 1u | (p >> 27u);
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11u;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2u;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2u;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5u;
        if i < len {
            return (i + p) % len;
        }
    }
    return 0u;
}
