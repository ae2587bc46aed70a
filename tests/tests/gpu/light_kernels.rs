//! The binding-free light kernels against Rust on random inputs, on every adapter: the raster's
//! shading per light (`lighting.wgsl`'s `punctual_reflected` and `area_reflected` against
//! `raster::lighting`'s), and the tracer's light sampler (`light_sampling.wgsl`'s
//! `sample_light` and `light_pdf_point` against `Light::sample` and `Light::pdf_point`), 16k
//! inputs each over every material and light kind.

use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::light::gpu::{write_emissive_triangle, write_punctual};
use candela_systems::raster::gpu::shader::lighting_source;
use candela_systems::raster::{area_reflected, punctual_reflected};
use candela_systems::trace::gpu::light_sampler_source;
use candela_systems::trace::gpu::scene::write_light;
use candela_systems::trace::lights::{EmissionTexture, Light};
use candela_tests::gpu::{f32s, on_every_adapter, run_compute};
use glam::{Vec2, Vec3, Vec4};

use super::bsdf::{above, random_material, worst_error};
use super::random::{Random, point, random_punctual, random_triangle};

const N: usize = 16_384;

const SHADING_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> materials: array<Material>;
@group(0) @binding(1) var<storage, read> lights: array<Punctual>;
@group(0) @binding(2) var<storage, read> triangles: array<EmissiveTriangle>;
@group(0) @binding(3) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&materials) {
        return;
    }
    let m = materials[i];
    let p = queries[3u * i].xyz;
    let n = queries[3u * i + 1u].xyz;
    let wo = queries[3u * i + 2u].xyz;
    out[2u * i] = vec4<f32>(punctual_reflected(m, p, n, wo, lights[i]), 0.0);
    out[2u * i + 1u] = vec4<f32>(area_reflected(m, p, n, wo, triangles[i]), 0.0);
}
"#;

#[test]
fn the_wgsl_raster_light_kernels_match_the_rust_ones() {
    let mut r = Random::new(23);
    let mut inputs = [GpuBytes::new(), GpuBytes::new(), GpuBytes::new(), GpuBytes::new()];
    let (mut cpu, mut absolute) = (Vec::with_capacity(8 * N), Vec::with_capacity(8 * N));
    for i in 0..N {
        let m = random_material(&mut r);
        let light = random_punctual(&mut r, i);
        let triangle = random_triangle(&mut r, i % 2 == 0);
        let (p, n) = (point(&mut r), r.unit_vector());
        let wo = above(&mut r, n);
        m.write_gpu(&mut inputs[0], &Default::default());
        // Every fourth light an environment map's sun, which lights the Lambertian part alone.
        let diffuse_only = i % 4 == 3;
        write_punctual(&mut inputs[1], &light, u32::MAX, diffuse_only);
        write_emissive_triangle(&mut inputs[2], &triangle);
        for v in [p, n, wo] {
            inputs[3].f32s(&[v.x, v.y, v.z, 0.0]);
        }
        for v in [
            punctual_reflected(&m.surface, p, n, wo, &light, diffuse_only),
            area_reflected(&m.surface, p, n, wo, &triangle),
        ] {
            cpu.extend([v.x, v.y, v.z, 0.0]);
        }
        // The area term is f·L·Ω: the solid angle Ω carries atan2's absolute error (2e-6 sr
        // measured by the lights test; 3e-6 here), which the BRDF and the radiance scale: a
        // grazing glossy lobe of 39 sr⁻¹ turned 8e-7 sr into 2.3e-4 W·sr⁻¹·m⁻² (measured).
        let scale = candela_engine::light::polygon_projected_solid_angle(p, n, &triangle.vertices)
            .map_or(Vec3::ZERO, |(_, wi)| {
                (m.surface.diffuse_brdf() + m.surface.glossy_eval(n, wo, wi)) * triangle.radiance
            });
        absolute.extend([1e-4; 4]);
        absolute.extend([1e-4 + 3e-6 * scale.x, 1e-4 + 3e-6 * scale.y, 1e-4 + 3e-6 * scale.z, 1e-4]);
    }
    let source = lighting_source(SHADING_KERNEL);
    let bound: Vec<&[u8]> = inputs.iter().map(|b| &b.0[..]).collect();
    on_every_adapter("raster light kernels", |gpu| {
        let out = f32s(&run_compute(gpu, &source, &bound, N as u32, (N * 32) as u64));
        // The BRDFs' bound (relative 2e-3: GGX peaks of 10⁷ sr⁻¹ amplify the ULP error of
        // `pow` and divisions) times the light, plus the absolute bounds above.
        let (e, at) = (0..cpu.len())
            .map(|i| ((cpu[i] - out[i]).abs() / (2e-3 * cpu[i].abs() + absolute[i]), i))
            .fold((0.0f32, 0), |a, b| if b.0 > a.0 { b } else { a });
        println!(
            "raster light kernels on {}: {:.0}% of the bound (cpu {}, gpu {})",
            gpu.summary,
            e * 100.0,
            cpu[at],
            out[at]
        );
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}

const SAMPLER_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> sampled: array<TraceLight>;
@group(0) @binding(1) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&sampled) {
        return;
    }
    let l = sampled[i];
    let p = queries[3u * i].xyz;
    let u = vec2<f32>(queries[3u * i].w, queries[3u * i + 1u].w);
    let q = queries[3u * i + 1u].xyz;
    let n = queries[3u * i + 2u].xyz;
    let s = sample_light(l, p, u);
    out[4u * i] = vec4<f32>(s.wi, s.distance);
    out[4u * i + 1u] = vec4<f32>(s.radiance, s.pdf);
    out[4u * i + 2u] = vec4<f32>(select(0.0, 1.0, s.ok), select(0.0, 1.0, s.delta), light_pdf_point(l, p, q, n), 0.0);
    out[4u * i + 3u] = select(vec4<f32>(0.0), s.uv, l.header.y != 0xffffffffu);
}
"#;

/// A light of each kind in turn; spheres are seen from near their surface as often as from
/// afar, where the cone is widest and the inside band (`cone`'s 10⁻⁵) is close.
fn random_light(r: &mut Random, i: usize) -> (Light, Vec3) {
    let p = point(r);
    match i % 4 {
        0 => {
            let emitter = random_triangle(r, i.is_multiple_of(8));
            // Every other triangle textured: the sample carries the uv sets at its point.
            let texture = i.is_multiple_of(8).then(|| EmissionTexture {
                material: (i / 8) as u32,
                uvs: std::array::from_fn(|_| Vec4::new(r.unit(), r.unit(), r.range(-2.0, 2.0), r.range(-2.0, 2.0))),
            });
            (Light::Triangle { area: emitter.area(), emitter, texture }, p)
        }
        1 => {
            let (center, radius) = (point(r), r.range(0.05, 1.0));
            let radiance = Vec3::new(r.range(0.0, 10.0), r.range(0.0, 10.0), r.range(0.0, 10.0));
            let p = if i % 8 == 1 { center + r.unit_vector() * radius * r.range(1.001, 1.2) } else { p };
            (Light::Sphere { center, radius, radiance }, p)
        }
        2 => (Light::Punctual(random_punctual(r, i / 4)), p),
        _ => (Light::Environment { radiance: Vec3::new(r.unit(), r.unit(), r.unit()) }, p),
    }
}

#[test]
fn the_wgsl_light_sampler_matches_the_rust_one() {
    let mut r = Random::new(29);
    let (mut lights, mut queries, mut cpu) = (GpuBytes::new(), GpuBytes::new(), Vec::with_capacity(16 * N));
    for i in 0..N {
        let (light, p) = random_light(&mut r, i);
        let u = Vec2::new(r.unit(), r.unit());
        write_light(&mut lights, &light, (1.0, 0, 1.0));
        let sample = light.sample(p, u);
        // The density of the point Rust drew, asked of both at the same point.
        let (q, n) = match (sample, &light) {
            (Some(s), Light::Sphere { center, .. }) => {
                let q = p + s.wi * s.distance;
                (q, (q - *center).normalize())
            }
            (Some(s), Light::Triangle { emitter, .. }) if s.distance.is_finite() => {
                (p + s.wi * s.distance, emitter.normal)
            }
            _ => (p + Vec3::X, Vec3::X),
        };
        queries.f32s(&[p.x, p.y, p.z, u.x, q.x, q.y, q.z, u.y, n.x, n.y, n.z, 0.0]);
        let pdf_point = light.pdf_point(p, q, n);
        match sample {
            Some(s) => {
                // The GPU's "infinitely far" is `T_FAR`.
                let distance = if s.distance.is_finite() { s.distance } else { 1e30 };
                cpu.extend([s.wi.x, s.wi.y, s.wi.z, distance, s.radiance.x, s.radiance.y, s.radiance.z, s.pdf]);
                cpu.extend([1.0, s.delta as u32 as f32, pdf_point, 0.0]);
                cpu.extend(s.emission.map_or([0.0; 4], |(_, uv)| uv.to_array()));
            }
            None => cpu.extend([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, pdf_point, 0.0, 0.0, 0.0, 0.0, 0.0]),
        }
    }
    let source = light_sampler_source(SAMPLER_KERNEL);
    on_every_adapter("light sampler", |gpu| {
        let out = f32s(&run_compute(gpu, &source, &[&lights.0, &queries.0], N as u32, (N * 64) as u64));
        let differ = (0..N).filter(|i| cpu[16 * i + 8] != out[16 * i + 8]).count();
        // Both draw the same point from the same u; their acceptance differs only where the
        // light's cosine or the sphere band rounds across its threshold (0 of 16384 measured).
        assert!(differ <= N / 1000, "{differ} samples accepted by one twin only");
        let agreeing: Vec<usize> = (0..N).filter(|i| cpu[16 * i + 8] == out[16 * i + 8]).collect();
        let pick = |v: &[f32]| agreeing.iter().flat_map(|i| v[16 * i..16 * i + 16].to_vec()).collect::<Vec<f32>>();
        let (cpu_kept, gpu_kept) = (pick(&cpu), pick(&out));
        // Relative 1e-4 plus 1e-6: a triangle's pdf d²/(|cos|·A) and a cone's 1/(2π(1 − cos))
        // divide by terms that lose a few ULP; distances to a sphere come from its
        // intersection, whose square root WGSL may round by 1 ULP more.
        let (e, at) = worst_error(&cpu_kept, &gpu_kept, 1e-4, 1e-6);
        println!(
            "light sampler on {}: {differ} acceptances differ, {:.0}% of the bound (cpu {}, gpu {})",
            gpu.summary,
            e * 100.0,
            cpu_kept[at],
            gpu_kept[at]
        );
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu_kept[at], gpu_kept[at]);
    });
}
