//! `warp.wgsl` against `sampling::warp` on 16k random points of the unit square (its edges and
//! centre included), on every adapter.

use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::sampling::warp::*;
use candela_engine::wgsl::{WARP, assemble};
use candela_tests::gpu::{f32s, on_every_adapter, run_compute};
use glam::Vec2;

use super::random::Random;

const KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if 4u * i + 3u >= arrayLength(&out) {
        return;
    }
    let u = queries[i].xy;
    let cos_max = queries[i].z;
    let h = square_to_cosine_hemisphere(u);
    out[4u * i] = vec4<f32>(h, cosine_hemisphere_pdf(h));
    out[4u * i + 1u] = vec4<f32>(square_to_uniform_sphere(u), 0.0);
    out[4u * i + 2u] = vec4<f32>(square_to_uniform_cone(u, cos_max), uniform_cone_pdf(cos_max));
    out[4u * i + 3u] = vec4<f32>(square_to_disk(u), square_to_triangle(u));
}
"#;

#[test]
fn the_wgsl_warps_match_the_rust_ones() {
    const N: usize = 16_384;
    let mut r = Random::new(29);
    let (mut queries, mut cpu) = (GpuBytes::new(), Vec::new());
    let edges = [0.0, 0.5, 1.0 - f32::EPSILON / 2.0];
    for i in 0..N {
        let u = if i < 9 { Vec2::new(edges[i % 3], edges[i / 3]) } else { Vec2::new(r.unit(), r.unit()) };
        let cos_max = r.range(-1.0, 0.9999);
        queries.f32s(&[u.x, u.y, cos_max, 0.0]);
        let h = square_to_cosine_hemisphere(u);
        let (s, c, d, t) =
            (square_to_uniform_sphere(u), square_to_uniform_cone(u, cos_max), square_to_disk(u), square_to_triangle(u));
        cpu.extend([h.x, h.y, h.z, cosine_hemisphere_pdf(h), s.x, s.y, s.z, 0.0]);
        cpu.extend([c.x, c.y, c.z, uniform_cone_pdf(cos_max), d.x, d.y, t.x, t.y]);
    }
    let source = assemble(&[&WARP], &[KERNEL]);
    on_every_adapter("warps", |gpu| {
        let mut out = f32s(&run_compute(gpu, &source, &[&queries.0], N as u32, (N * 64) as u64));
        // The hemisphere's z = √(1 − r²) turns an ULP of r² at the disk's rim into 2·10⁻⁴ of z
        // (measured at the square's corners): it and its pdf z/π are compared squared, the
        // quantities both sides compute to within ULPs.
        let mut cpu = cpu.clone();
        for i in 0..N {
            for k in [16 * i + 2, 16 * i + 3] {
                cpu[k] *= cpu[k];
                out[k] *= out[k];
            }
        }
        // Unit vectors and [0, 1] coordinates: absolute 2e-6 (a few ULP of WGSL's sin, cos and
        // sqrt) plus relative 1e-5 for the cone's pdf, which grows as the cone narrows.
        let (worst, at) = cpu.iter().zip(&out).enumerate().fold((0f32, 0), |(w, a), (i, (c, g))| {
            let e = (c - g).abs() / (2e-6 + 1e-5 * c.abs());
            if e > w { (e, i) } else { (w, a) }
        });
        println!("warps on {}: {:.0}% of the bound (cpu {}, gpu {})", gpu.summary, worst * 100.0, cpu[at], out[at]);
        assert!(worst <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}
