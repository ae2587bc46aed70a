//! `bsdf.wgsl`, `lights.wgsl` and `tonemap.wgsl` against their Rust twins on random inputs,
//! grazing angles included: `Surface::eval`, `Surface::glossy_eval`, `ambient_albedo`, the
//! Fresnel terms, `PunctualLight::incident`, `polygon_projected_solid_angle`, `display_rgb` and
//! `srgb_encode`, 16k inputs each, on every adapter.
//!
//! Bounds are relative plus absolute, per function. WGSL lets `pow`, `atan2`, `sqrt` and
//! division differ from IEEE by a few ULP and lets the compiler contract a·b + c into an FMA;
//! the bounds are set a little above the error measured on lavapipe and llvmpipe (printed).

use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::light::gpu::{write_emissive_triangle, write_punctual};
use candela_engine::light::polygon_projected_solid_angle;
use candela_engine::material::fresnel::{fresnel_conductor, fresnel_dielectric, fresnel_schlick};
use candela_engine::material::microfacet::Ggx;
use candela_engine::material::{BlinnPhong, Conductor, Dielectric, Diffuse, Material, Pbr, ShadingFrequency, Surface};
use candela_engine::wgsl::{BSDF, LIGHTS, TONEMAP, assemble};
use candela_tests::gpu::{f32s, on_every_adapter, run_compute};
use glam::Vec3;

use super::random::{Random, point, random_punctual, random_triangle};

const N: usize = 16_384;

/// The bound |gpu − cpu| ≤ relative·|cpu| + absolute: the largest share of it used over the
/// outputs (at most 1 passes), and where.
pub fn worst_error(cpu: &[f32], gpu: &[f32], relative: f32, absolute: f32) -> (f32, usize) {
    cpu.iter().zip(gpu).enumerate().fold((0.0, 0), |(worst, at), (i, (c, g))| {
        let e = (c - g).abs() / (relative * c.abs() + absolute);
        if e > worst { (e, i) } else { (worst, at) }
    })
}

pub fn random_material(r: &mut Random) -> Material {
    let rgb = |r: &mut Random| Vec3::new(r.unit(), r.unit(), r.unit());
    // Roughness spans smooth (α < 1e-4, a delta lobe) to fully rough.
    let alpha = |r: &mut Random| 10f32.powf(r.range(-4.5, 0.0));
    let surface = match r.next_u64() % 5 {
        0 => Surface::Diffuse(Diffuse { albedo: rgb(r) }),
        1 => Surface::BlinnPhong(BlinnPhong { diffuse: rgb(r), specular: rgb(r), shininess: r.range(1.0, 512.0) }),
        2 => Surface::Conductor(Conductor {
            eta: rgb(r) * 3.0 + Vec3::splat(0.05),
            k: rgb(r) * 5.0,
            ggx: Ggx { alpha_x: alpha(r), alpha_y: alpha(r) },
            tint: rgb(r),
        }),
        3 => {
            let a = alpha(r);
            Surface::Dielectric(Dielectric {
                ior: r.range(1.01, 2.5),
                ggx: Ggx { alpha_x: a, alpha_y: a },
                tint: rgb(r),
            })
        }
        _ => Surface::Pbr(Pbr { base_color: rgb(r), metallic: r.unit(), roughness: r.unit() }),
    };
    Material::reflective(surface, false, ShadingFrequency::Phong)
}

/// A direction above n, a quarter of them within 0.1° of its horizon.
pub fn above(r: &mut Random, n: Vec3) -> Vec3 {
    let d = r.unit_vector();
    let d = if d.dot(n) < 0.0 { -d } else { d };
    if r.unit() < 0.25 {
        let tangent = (d - n * d.dot(n)).normalize_or(n.any_orthonormal_vector());
        (tangent + n * r.range(1e-5, 2e-3)).normalize()
    } else {
        d
    }
}

const BSDF_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> materials: array<Material>;
@group(0) @binding(1) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&materials) {
        return;
    }
    let m = materials[i];
    let n = queries[3u * i].xyz;
    let wo = queries[3u * i + 1u].xyz;
    let wi = queries[3u * i + 2u].xyz;
    out[3u * i] = vec4<f32>(surface_eval(m, n, wo, wi), 0.0);
    out[3u * i + 1u] = vec4<f32>(glossy_eval(m, n, wo, wi), 0.0);
    out[3u * i + 2u] = vec4<f32>(ambient_albedo(m), 0.0);
}
"#;

#[test]
fn the_wgsl_brdfs_match_the_rust_ones() {
    let mut r = Random::new(3);
    let (mut materials, mut queries, mut cpu) = (GpuBytes::new(), GpuBytes::new(), Vec::new());
    for _ in 0..N {
        let m = random_material(&mut r);
        let n = r.unit_vector();
        let (wo, wi) = (above(&mut r, n), above(&mut r, n));
        m.write_gpu(&mut materials, &Default::default());
        for v in [n, wo, wi] {
            queries.f32s(&[v.x, v.y, v.z, 0.0]);
        }
        for v in [m.surface.eval(n, wo, wi), m.surface.glossy_eval(n, wo, wi), m.surface.ambient_albedo()] {
            cpu.extend([v.x, v.y, v.z, 0.0]);
        }
    }
    let source = assemble(&[&BSDF], &[BSDF_KERNEL]);
    on_every_adapter("brdfs", |gpu| {
        let out = f32s(&run_compute(gpu, &source, &[&materials.0, &queries.0], N as u32, (N * 48) as u64));
        // Relative 2e-3 plus 1e-4 sr⁻¹: GGX peaks reach 10⁷ sr⁻¹ at α = 10⁻⁴·⁵,
        // where D's (1 + tan²θ/α²)⁻² amplifies the ULP error of a few divisions and of `pow`.
        let (e, at) = worst_error(&cpu, &out, 2e-3, 1e-4);
        println!("brdfs on {}: {:.0}% of the bound (cpu {}, gpu {})", gpu.summary, e * 100.0, cpu[at], out[at]);
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}

const FRESNEL_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if 3u * i + 2u >= arrayLength(&out) {
        return;
    }
    let q = queries[3u * i];
    let eta = queries[3u * i + 1u].xyz;
    let k = queries[3u * i + 2u].xyz;
    out[3u * i] = vec4<f32>(fresnel_dielectric(q.x, q.y), fresnel_schlick(q.x, vec3<f32>(q.z)).x, 0.0, 0.0);
    out[3u * i + 1u] = vec4<f32>(fresnel_conductor(q.x, eta, k), 0.0);
    out[3u * i + 2u] = vec4<f32>(0.0);
}
"#;

#[test]
fn the_wgsl_fresnel_terms_match_the_rust_ones() {
    let mut r = Random::new(5);
    let (mut queries, mut cpu) = (GpuBytes::new(), Vec::new());
    for i in 0..N {
        // Both sides of a dielectric, normal to grazing incidence (a quarter within 1e-3).
        let cos = if i % 4 == 0 { r.range(-1e-3, 1e-3) } else { r.range(-1.0, 1.0) };
        let (ior, f0) = (r.range(1.01, 2.5), r.unit());
        let eta = Vec3::new(r.range(0.05, 3.0), r.range(0.05, 3.0), r.range(0.05, 3.0));
        let k = Vec3::new(r.range(0.0, 5.0), r.range(0.0, 5.0), r.range(0.0, 5.0));
        queries.f32s(&[cos, ior, f0, 0.0, eta.x, eta.y, eta.z, 0.0, k.x, k.y, k.z, 0.0]);
        let conductor = fresnel_conductor(cos, eta, k);
        cpu.extend([fresnel_dielectric(cos, ior).0, fresnel_schlick(cos, Vec3::splat(f0)).x, 0.0, 0.0]);
        cpu.extend([conductor.x, conductor.y, conductor.z, 0.0]);
        cpu.extend([0.0; 4]);
    }
    let source = assemble(&[&BSDF], &[FRESNEL_KERNEL]);
    on_every_adapter("fresnel", |gpu| {
        let out = f32s(&run_compute(gpu, &source, &[&queries.0], N as u32, (N * 48) as u64));
        // Relative 1e-4 plus 1e-6: the conductor term is f64 in Rust and f32 here; its
        // cancellations (1 − sin²/η̃², |modulus ± z|) cost a few ULP of f32.
        let (e, at) = worst_error(&cpu, &out, 1e-4, 1e-6);
        println!("fresnel on {}: {:.0}% of the bound (cpu {}, gpu {})", gpu.summary, e * 100.0, cpu[at], out[at]);
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}

const LIGHTS_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> lights: array<Punctual>;
@group(0) @binding(1) var<storage, read> triangles: array<EmissiveTriangle>;
@group(0) @binding(2) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&lights) {
        return;
    }
    let p = queries[2u * i].xyz;
    let n = queries[2u * i + 1u].xyz;
    let incident = punctual_incident(lights[i], p);
    out[3u * i] = vec4<f32>(incident.irradiance, select(0.0, 1.0, incident.ok));
    out[3u * i + 1u] = vec4<f32>(incident.wi, 0.0);
    let projected = polygon_projected_solid_angle(p, n, triangles[i]);
    let faces = select(0.0, 1.0, emitter_faces(triangles[i], p));
    out[3u * i + 2u] = vec4<f32>(projected.value, faces, select(0.0, 1.0, projected.ok), 0.0);
}
"#;

#[test]
fn the_wgsl_lights_match_the_rust_ones() {
    let mut r = Random::new(11);
    let (mut lights, mut triangles, mut queries, mut cpu) = (GpuBytes::new(), GpuBytes::new(), GpuBytes::new(), vec![]);
    for i in 0..N {
        let light = random_punctual(&mut r, i);
        let (p, n) = (point(&mut r), r.unit_vector());
        let emitter = random_triangle(&mut r, i % 2 == 0);
        write_punctual(&mut lights, &light, u32::MAX, false);
        write_emissive_triangle(&mut triangles, &emitter);
        queries.f32s(&[p.x, p.y, p.z, 0.0, n.x, n.y, n.z, 0.0]);
        let incident = light.incident(p);
        let e = incident.map_or(Vec3::ZERO, |i| i.irradiance);
        let wi = incident.map_or(Vec3::ZERO, |i| i.wi);
        cpu.extend([e.x, e.y, e.z, incident.is_some() as u32 as f32, wi.x, wi.y, wi.z, 0.0]);
        let projected = polygon_projected_solid_angle(p, n, &emitter.vertices);
        cpu.extend([
            projected.map_or(0.0, |(v, _)| v),
            emitter.faces(p) as u32 as f32,
            projected.is_some() as u32 as f32,
            0.0,
        ]);
    }
    let source = assemble(&[&BSDF, &LIGHTS], &[LIGHTS_KERNEL]);
    on_every_adapter("lights", |gpu| {
        let out = f32s(&run_compute(gpu, &source, &[&lights.0, &triangles.0, &queries.0], N as u32, (N * 48) as u64));
        // Relative 1e-4 plus 1e-5 (W·m⁻² or sr): Lambert's formula sums atan2 terms of
        // opposite signs, and WGSL allows atan2 4096 ULP of error, so a small solid angle
        // carries an absolute error (measured: 2·10⁻⁶ sr on llvmpipe's GL); irradiance I/r² is
        // one division.
        let (e, at) = worst_error(&cpu, &out, 1e-4, 1e-5);
        println!("lights on {}: {:.0}% of the bound (cpu {}, gpu {})", gpu.summary, e * 100.0, cpu[at], out[at]);
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}

const TONEMAP_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&out) {
        return;
    }
    let q = queries[i];
    let tonemap = select(TONEMAP_NONE, TONEMAP_ACES, (i & 1u) == 0u);
    let display = display_rgb(q.rgb, q.w, tonemap);
    out[i] = vec4<f32>(display, srgb_encode(luminance(display)));
}
"#;

#[test]
fn the_wgsl_display_mapping_matches_the_rust_one() {
    use candela_engine::components::Tonemap;
    use candela_engine::image::{display_rgb, luminance, srgb_encode};
    let mut r = Random::new(13);
    let (mut queries, mut cpu) = (GpuBytes::new(), Vec::new());
    for i in 0..N {
        // Radiance over nine decades (and zero), exposures of ±6 stops, both curves.
        let c = Vec3::new(r.unit(), r.unit(), r.unit()) * 10f32.powf(r.range(-6.0, 3.0));
        let c = if i % 97 == 0 { Vec3::ZERO } else { c };
        let exposure = r.range(-6.0, 6.0);
        let tonemap = if i % 2 == 0 { Tonemap::Aces } else { Tonemap::None };
        queries.f32s(&[c.x, c.y, c.z, exposure]);
        let d = display_rgb(c, exposure, tonemap);
        cpu.extend([d.x, d.y, d.z, srgb_encode(luminance(d))]);
    }
    let source = assemble(&[&TONEMAP], &[TONEMAP_KERNEL]);
    on_every_adapter("display mapping", |gpu| {
        let out = f32s(&run_compute(gpu, &source, &[&queries.0], N as u32, (N * 16) as u64));
        // Relative 1e-4 plus 1e-6 (display values are in [0, 1]): exp2 and pow are a few ULP
        // off in WGSL, and sRGB's pow(x, 1/2.4) amplifies a relative error by at most 1/2.4.
        let (e, at) = worst_error(&cpu, &out, 1e-4, 1e-6);
        println!("display on {}: {:.0}% of the bound (cpu {}, gpu {})", gpu.summary, e * 100.0, cpu[at], out[at]);
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}
