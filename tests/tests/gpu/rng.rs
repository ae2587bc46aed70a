//! `rng.wgsl` against `sampling::hash_key` and `unit_float`: the same bits on 131072 keys
//! (random 64-bit seeds, 32-bit pixels, samples and dimensions), on every adapter — the ground
//! the GPU tracer's sample streams stand on (#18).

use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::sampling::{RNG_WGSL, hash_key, unit_float};
use candela_tests::gpu::{on_every_adapter, run_compute};

use super::random::Random;

const KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> keys: array<vec4<u32>>;
@group(0) @binding(1) var<storage, read> seeds_high: array<u32>;
@group(0) @binding(2) var<storage, read_write> out: array<vec4<u32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = id.x + id.y * groups.x * 64u;
    if i >= arrayLength(&out) {
        return;
    }
    let k = keys[i];
    let h = hash_key(vec2<u32>(k.x, seeds_high[i]), k.y, k.z, k.w);
    out[i] = vec4<u32>(h, bitcast<u32>(unit_float(h)), 0u);
}
"#;

#[test]
fn the_wgsl_generator_gives_the_same_bits_as_the_rust_one() {
    const N: usize = 131_072;
    let mut r = Random::new(23);
    let (mut keys, mut highs, mut expected) = (GpuBytes::new(), GpuBytes::new(), Vec::with_capacity(N));
    for i in 0..N {
        let seed = r.next_u64();
        let (pixel, sample) = (r.next_u64() as u32, r.next_u64() as u32);
        // Small dimensions as the tracer uses them, and some large ones.
        let dimension = if i % 2 == 0 { (i % 64) as u32 } else { r.next_u64() as u32 };
        keys.u32s(&[seed as u32, pixel, sample, dimension]);
        highs.u32s(&[(seed >> 32) as u32]);
        let h = hash_key(seed, pixel as u64, sample as u64, dimension as u64);
        expected.push([h as u32, (h >> 32) as u32, unit_float(h).to_bits()]);
    }
    let source = [RNG_WGSL, KERNEL].join("\n");
    on_every_adapter("rng", |gpu| {
        // 2048 workgroups of 64: one row.
        let bytes = run_compute(gpu, &source, &[&keys.0, &highs.0], N as u32, (N * 16) as u64);
        let words: Vec<u32> = bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        let mismatches = expected.iter().enumerate().filter(|(i, e)| words[4 * i..4 * i + 3] != e[..]).count();
        println!("rng on {}: {mismatches} of {N} keys differ", gpu.summary);
        assert_eq!(mismatches, 0, "the WGSL generator must give the CPU's bits");
    });
}

const BLEND_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> rays: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&out) {
        return;
    }
    let o = rays[2u * i];
    let d = rays[2u * i + 1u];
    out[i] = blend_threshold(o.xyz, d.xyz, bitcast<u32>(o.w));
}
"#;

/// `blend_threshold` (the tracers' threshold for blended alpha) in WGSL against Rust: the same
/// bits for 16384 random rays and primitives.
#[test]
fn the_wgsl_blend_threshold_gives_the_same_bits_as_the_rust_one() {
    use candela_engine::material::blend_threshold;
    const N: usize = 16_384;
    let mut r = Random::new(41);
    let (mut rays, mut expected) = (GpuBytes::new(), Vec::with_capacity(N));
    for _ in 0..N {
        let o = glam::Vec3::new(r.range(-5.0, 5.0), r.range(-5.0, 5.0), r.range(-5.0, 5.0));
        let d = r.unit_vector();
        let prim = r.next_u64() as u32 % 100_000;
        rays.f32s(&[o.x, o.y, o.z, f32::from_bits(prim)]).f32s(&[d.x, d.y, d.z, 0.0]);
        expected.push(blend_threshold(o, d, prim).to_bits());
    }
    let source = [RNG_WGSL, BLEND_KERNEL].join("\n");
    on_every_adapter("blend threshold", |gpu| {
        let bytes = run_compute(gpu, &source, &[&rays.0], N as u32, (N * 4) as u64);
        let words: Vec<u32> = bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        let mismatches = expected.iter().zip(&words).filter(|(e, w)| e != w).count();
        assert_eq!(mismatches, 0, "the WGSL threshold must give the CPU's bits");
    });
}
