//! `scatter.wgsl` and `sampler.wgsl`, the tracer's sampling twins, against Rust on every
//! adapter: the sample streams bit for bit on 131072 keys of every sampler kind; BSDF
//! sample/eval/pdf on 16k random materials and directions (both sides, grazing included); and
//! the χ² goodness-of-fit of #3 run on GPU-generated samples of the rough conductor and the
//! rough dielectric against the Rust densities.

use std::collections::HashMap;

use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::material::microfacet::Ggx;
use candela_engine::material::{Conductor, Dielectric, Material, ShadingFrequency, Surface};
use candela_engine::sampling::chi2::{Chi2Config, sidak, sphere_test};
use candela_engine::sampling::{PixelSampler, SamplerKind, hash_key, unit_float};
use candela_engine::wgsl::{SAMPLER, SCATTER, assemble};
use candela_tests::gpu::{f32s, on_every_adapter, run_compute};
use glam::{Vec2, Vec3};

use super::bsdf::random_material;
use super::random::Random;

const SAMPLER_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> keys: array<vec4<u32>>;
@group(0) @binding(1) var<storage, read> spps: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = id.x + id.y * groups.x * 64u;
    if i >= arrayLength(&out) {
        return;
    }
    let k = keys[i];
    let s = spps[i];
    var sampler = pixel_sampler(s.y, vec2<u32>(k.x, k.y), k.z, k.w, s.x);
    let a = next_1d(&sampler);
    let b = next_2d(&sampler);
    let c = next_1d(&sampler);
    out[i] = vec4<f32>(a, b, c);
}
"#;

#[test]
fn the_wgsl_sample_streams_give_the_same_bits_as_the_rust_ones() {
    const N: usize = 131_072;
    let mut r = Random::new(29);
    let (mut keys, mut spps, mut expected) = (GpuBytes::new(), GpuBytes::new(), Vec::with_capacity(N * 4));
    for i in 0..N {
        let kind = [SamplerKind::Independent, SamplerKind::Stratified, SamplerKind::Sobol][i % 3];
        let seed = r.next_u64();
        let pixel = r.next_u64() as u32 >> 8;
        let spp = [1u32, 2, 7, 16, 64, 1000][i % 6];
        let sample = (r.next_u64() % (4 * spp as u64)) as u32;
        keys.u32s(&[seed as u32, (seed >> 32) as u32, pixel, sample]);
        spps.u32s(&[spp, i as u32 % 3, 0, 0]);
        let mut s = PixelSampler::new(kind, seed, pixel as u64, sample as u64, spp as u64);
        let (a, b, c) = (s.next_1d(), s.next_2d(), s.next_1d());
        expected.extend([a, b.x, b.y, c].map(f32::to_bits));
    }
    let source = assemble(&[&SAMPLER], &[SAMPLER_KERNEL]);
    on_every_adapter("sampler", |gpu| {
        let out = run_compute(gpu, &source, &[&keys.0, &spps.0], N as u32, (N * 16) as u64);
        let words: Vec<u32> = f32s(&out).into_iter().map(f32::to_bits).collect();
        let differ = words.chunks(4).zip(expected.chunks(4)).filter(|(g, c)| g != c).count();
        println!("sampler on {}: {differ} of {N} keys differ", gpu.summary);
        assert_eq!(differ, 0, "the WGSL sample streams must give the CPU's bits");
    });
}

const SCATTER_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> materials: array<Material>;
@group(0) @binding(1) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = id.x + id.y * groups.x * 64u;
    if 4u * i + 3u >= arrayLength(&out) {
        return;
    }
    let m = materials[i % arrayLength(&materials)];
    let wo = queries[3u * i].xyz;
    let wi = queries[3u * i + 1u].xyz;
    let u = queries[3u * i + 2u];
    let s = surface_sample_local(m, wo, u.x, u.yz);
    out[4u * i] = vec4<f32>(s.wi, select(0.0, 1.0, s.ok));
    out[4u * i + 1u] = vec4<f32>(s.weight, s.pdf);
    out[4u * i + 2u] = vec4<f32>(surface_eval_local(m, wo, wi), surface_pdf_local(m, wo, wi));
    out[4u * i + 3u] = vec4<f32>(select(0.0, 1.0, s.delta), s.eta, select(0.0, 1.0, surface_is_delta(m)), 0.0);
}
"#;

fn scatter_source() -> String {
    assemble(&[&SCATTER], &[SCATTER_KERNEL])
}

/// |gpu − cpu| ≤ relative·|cpu| + absolute.
fn close(cpu: f32, gpu: f32, relative: f32, absolute: f32) -> bool {
    (cpu - gpu).abs() <= relative * cpu.abs() + absolute
}

#[test]
fn the_wgsl_bsdf_sampling_matches_the_rust_one() {
    const N: usize = 16_384;
    let mut r = Random::new(31);
    let (mut materials, mut queries) = (GpuBytes::new(), GpuBytes::new());
    let mut cases = Vec::with_capacity(N);
    for i in 0..N {
        let m = random_material(&mut r);
        // Both sides (transmission), a quarter within 0.1° of the horizon.
        let grazing = |r: &mut Random| {
            let d = r.unit_vector();
            if i % 4 == 0 { Vec3::new(d.x, d.y, d.z.signum() * r.range(1e-5, 2e-3)).normalize() } else { d }
        };
        let (wo, wi) = (grazing(&mut r), grazing(&mut r));
        let (u1, u) = (r.unit(), Vec2::new(r.unit(), r.unit()));
        m.write_gpu(&mut materials, &Default::default());
        queries.f32s(&[wo.x, wo.y, wo.z, 0.0]).f32s(&[wi.x, wi.y, wi.z, 0.0]).f32s(&[u1, u.x, u.y, 0.0]);
        cases.push((m, wo, wi, u1, u));
    }
    on_every_adapter("scatter", |gpu| {
        let out = f32s(&run_compute(gpu, &scatter_source(), &[&materials.0, &queries.0], N as u32, (N * 64) as u64));
        let (mut mismatched, mut sampled) = (Vec::new(), 0);
        for (i, (m, wo, wi, u1, u)) in cases.iter().enumerate() {
            let o = &out[16 * i..16 * i + 16];
            let s = &m.surface;
            // Evaluation and density: relative 2e-3 plus 1e-4 (as the BRDF twins' bound).
            let (f, pdf) = (s.eval_local(*wo, *wi), s.pdf_local(*wo, *wi));
            let eval_ok = (0..3).all(|c| close(f[c], o[8 + c], 2e-3, 1e-4)) && close(pdf, o[11], 2e-3, 1e-4);
            let delta_ok = (o[14] != 0.0) == s.is_delta();
            // Samples: the same direction (1e-3) and weight and pdf (relative 2e-3 plus 1e-4).
            let cpu = s.sample_local(*wo, *u1, *u);
            let sample_ok = match cpu {
                None => o[3] == 0.0,
                Some(c) => {
                    sampled += 1;
                    o[3] != 0.0
                        && (Vec3::new(o[0], o[1], o[2]) - c.wi).abs().max_element() <= 1e-3
                        && (0..3).all(|k| close(c.weight[k], o[4 + k], 2e-3, 1e-4))
                        && close(c.pdf, o[7], 2e-3, 1e-4)
                        && (o[12] != 0.0) == c.delta
                        && close(c.eta, o[13], 1e-6, 0.0)
                }
            };
            if !(eval_ok && delta_ok && sample_ok) {
                mismatched.push(i);
            }
        }
        println!("scatter on {}: {} of {N} cases differ ({sampled} sampled)", gpu.summary, mismatched.len());
        // A draw right at a lobe's threshold (u1 against F or the lobe probability, a micro-normal
        // at a horizon) may go either way under a few ULP of difference: at most 1 in 2000.
        if let Some(&i) = mismatched.first() {
            let (m, wo, wi, u1, u) = cases[i];
            println!("  first: {:?} wo {wo} wi {wi} u1 {u1} u {u}: gpu {:?}", m.surface, &out[16 * i..16 * i + 16]);
        }
        assert!(mismatched.len() * 2000 <= N, "{} of {N} cases differ", mismatched.len());
        assert!(sampled > N / 2);
    });
}

/// The GPU's samples against the Rust densities, at the CPU suite's configuration (2·10⁶
/// samples: `material::tests::bsdf_chi2`), α = 0.01 over the cases (Šidák). The negative
/// control, as the CPU suite's: the same samples against the density of the lobe with α 1%
/// larger must be rejected at the same per-test α (only the shape differs).
#[test]
fn gpu_samples_of_the_rough_conductor_and_dielectric_pass_chi2() {
    let ggx = |a: f32| Ggx { alpha_x: a, alpha_y: a };
    let conductor = |a| {
        Surface::Conductor(Conductor {
            eta: Vec3::new(0.2, 0.9, 1.1),
            k: Vec3::new(3.9, 2.4, 2.2),
            ggx: ggx(a),
            tint: Vec3::ONE,
        })
    };
    let dielectric = |a| Surface::Dielectric(Dielectric { ior: 1.5, ggx: ggx(a), tint: Vec3::ONE });
    let up = Vec3::new(0.6f32.sin(), 0.0, 0.6f32.cos());
    let cases = [
        (conductor(0.3), conductor(0.303), up),
        (dielectric(0.3), dielectric(0.303), up),
        (dielectric(0.3), dielectric(0.303), -up),
    ];
    let config = Chi2Config { samples: 2_000_000, ..Chi2Config::default() };
    let alpha = sidak(0.01, cases.len());
    // The uniforms `sphere_test` draws, in its order, so the GPU's samples can stand in for it.
    let uniforms: Vec<(f32, Vec2)> = (0..config.samples as u64)
        .map(|i| {
            let key = |d| unit_float(hash_key(config.seed, i, 0, d));
            (key(0), Vec2::new(key(1), key(2)))
        })
        .collect();
    on_every_adapter("scatter chi2", |gpu| {
        for (k, (surface, wider, wo)) in cases.iter().enumerate() {
            let material = Material::reflective(*surface, false, ShadingFrequency::Phong);
            let mut materials = GpuBytes::new();
            material.write_gpu(&mut materials, &Default::default());
            let mut samples: HashMap<[u32; 3], Option<Vec3>> = HashMap::with_capacity(uniforms.len());
            // In dispatches of 2¹⁸ samples: each buffer stays far under any adapter's binding limit.
            for chunk in uniforms.chunks(1 << 18) {
                let mut queries = GpuBytes::new();
                for (u1, u) in chunk {
                    queries.f32s(&[wo.x, wo.y, wo.z, 0.0]).f32s(&[0.0, 0.0, 1.0, 0.0]).f32s(&[*u1, u.x, u.y, 0.0]);
                }
                let n = chunk.len();
                let out =
                    f32s(&run_compute(gpu, &scatter_source(), &[&materials.0, &queries.0], n as u32, (n * 64) as u64));
                samples.extend(chunk.iter().enumerate().map(|(i, (u1, u))| {
                    let o = &out[16 * i..16 * i + 4];
                    ([u1.to_bits(), u.x.to_bits(), u.y.to_bits()], (o[3] != 0.0).then(|| Vec3::new(o[0], o[1], o[2])))
                }));
            }
            let sampled = |u1: f32, u: Vec2| samples[&[u1.to_bits(), u.x.to_bits(), u.y.to_bits()]];
            let result = sphere_test(&config, sampled, |wi| surface.pdf_local(*wo, wi));
            let control = sphere_test(&config, sampled, |wi| wider.pdf_local(*wo, wi));
            println!("  case {k}: p = {:.3}; against α × 1.01: p = {:.1e}", result.p_value, control.p_value);
            assert!(result.passes(alpha), "case {k} on {}: {result:?}", gpu.summary);
            assert!(!control.passes(alpha), "case {k} on {}: a 1% wider lobe passed: {control:?}", gpu.summary);
        }
    });
}
