//! Textures on wgpu: `texture.wgsl` against `TextureRef::lookup` on random references and
//! footprints (every filter, wrap mode, transform, uv set and texel kind), and the textured scene on
//! both backends in each filter mode (raster FLIP; the traced films join the tracer's equality
//! family in `trace.rs`); the texture pool uploaded once for a static scene, shared by raster
//! and trace.

use candela_engine::assets::Assets;
use candela_engine::frame::{PassId, RenderMode, TraceOptions};
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::image::flip;
use candela_engine::material::{Cutout, Material, SurfaceUv, TextureSlot, set_texture_filter};
use candela_engine::texture::gpu::{TEXTURE_POOL_PARTS, pool_bytes, pool_declarations, write_texture_ref};
use candela_engine::texture::{
    Channel, ColorSpace, Sampler, SolidKind, SolidTexture, Texture, TextureFilter, TextureRef, UvSet, UvTransform,
    Wrap, WrapMode,
};
use candela_engine::wgsl::{TEXTURE, assemble};
use candela_tests::gpu::{f32s, on_every_adapter, use_gpu};
use candela_tests::{engine, frame_on, scene};
use glam::{Vec2, Vec3, Vec4};

use super::random::Random;

const N: usize = 8192;

/// Bindings 0–3 are the pool's parts (`pool_declarations`).
const KERNEL: &str = r#"
@group(0) @binding(4) var<storage, read> refs: array<TextureRef>;
@group(0) @binding(5) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&refs) {
        return;
    }
    out[i] = texture_sample(refs[i], queries[3u * i], queries[3u * i + 1u], queries[3u * i + 2u]);
}
"#;

/// Three textures of the pool's three kinds: sRGB 8-bit of odd size, linear 8-bit, float.
fn textures(r: &mut Random) -> Assets<Texture> {
    let mut out = Assets::default();
    let codes = |n: usize, r: &mut Random| -> Vec<[u8; 4]> {
        (0..n).map(|_| std::array::from_fn(|_| (r.next_u64() % 256) as u8)).collect()
    };
    out.add(Texture::from_rgba8(37, 19, codes(37 * 19, r), ColorSpace::Srgb).unwrap());
    out.add(Texture::from_rgba8(64, 64, codes(64 * 64, r), ColorSpace::Linear).unwrap());
    let floats = (0..16 * 8).map(|_| Vec4::new(r.range(0.0, 4.0), r.unit(), r.unit(), 1.0)).collect();
    out.add(Texture::from_rgba_f32(16, 8, floats).unwrap());
    out
}

/// Filters whose output jumps somewhere (nearest at texel edges, anisotropic where its probe
/// count changes): a lookup next to such a jump may land on either side on the two backends.
fn has_jumps(filter: TextureFilter) -> bool {
    matches!(filter, TextureFilter::Nearest | TextureFilter::Anisotropic)
}

/// The pool is split across all four of its bindings here (parts of 2^shift words, the least
/// shift that fits), so lookups cross parts as they do in a scene of several hundred MiB.
/// The bound is 1e-4 + 1e-4·|x| + Δ, and 0.5% of the jumpy filters' lookups may miss it. Δ is
/// how much the Rust lookup moves when its uv moves by `UV_ROUNDING`: the backends round the
/// transformed uv differently by about that much, and a lookup can be steep there (EWA on a
/// footprint under a texel weighs one to three texels near its rim: this test met one moving by
/// 1.4e-3 per 1e-6 of uv, 2.9× the bound without Δ on both adapters). Measured on lavapipe and
/// llvmpipe GL: the continuous filters within 29% of it (f32 rounding, FMA contraction, WGSL's
/// exp/log2/sqrt within a few ULP), no jumpy lookup outside it. (This test found GL's `%`
/// undefined for negative operands: `rem_euclid` in texture.wgsl.)
#[test]
fn the_wgsl_filters_match_the_rust_ones() {
    // One ULP of the largest transformed uvs here (|uv| < 16: ±3 scaled by up to 4, offset ±2).
    const UV_ROUNDING: f32 = 1.0 / (1 << 20) as f32;
    let mut r = Random::new(29);
    let pool = textures(&mut r);
    let handles: Vec<_> = pool.iter().map(|(h, _)| h).collect();
    let (words, layout) = pool_bytes(&pool);
    let modes = [WrapMode::Repeat, WrapMode::Clamp, WrapMode::MirroredRepeat];
    let (mut refs, mut queries, mut cpu, mut jumpy) = (GpuBytes::new(), GpuBytes::new(), Vec::new(), Vec::new());
    let mut described = Vec::new();
    for i in 0..N {
        let filter = TextureFilter::ALL[i % 5];
        let wrap = Wrap { u: modes[(r.next_u64() % 3) as usize], v: modes[(r.next_u64() % 3) as usize] };
        let transform = if i % 2 == 0 {
            UvTransform::IDENTITY
        } else {
            UvTransform {
                offset: Vec2::new(r.range(-2.0, 2.0), r.range(-2.0, 2.0)),
                rotation: r.range(-3.0, 3.0),
                scale: Vec2::new(r.range(0.2, 4.0), r.range(0.2, 4.0)),
            }
        };
        let sampler = Sampler { filter, wrap, max_anisotropy: [1.0, 4.0, 16.0][(r.next_u64() % 3) as usize] };
        let uv_set = [UvSet::Uv0, UvSet::Uv1][(r.next_u64() % 2) as usize];
        let texture = handles[(r.next_u64() % 3) as usize];
        let reference = TextureRef { uv_set, transform, sampler, channel: Channel::R, ..TextureRef::new(texture) };
        // Footprints from a thousandth of a texel to the whole texture, anisotropic to 1:100;
        // the two uv sets independent, so reading the wrong one shows.
        let mut footprint = || {
            let uv = Vec2::new(r.range(-3.0, 3.0), r.range(-3.0, 3.0));
            let size = 10f32.powf(r.range(-4.5, 0.0));
            let angle = r.range(0.0, std::f32::consts::TAU);
            let stretch = 10f32.powf(r.range(-2.0, 0.0));
            let dx = Vec2::from_angle(angle) * size;
            let dy = Vec2::from_angle(angle + r.range(0.5, 2.6)) * size * stretch;
            [uv, dx, dy]
        };
        let (set0, set1) = (footprint(), footprint());
        let pair = |k: usize| Vec4::new(set0[k].x, set0[k].y, set1[k].x, set1[k].y);
        let at = SurfaceUv { uv: pair(0), duv_dx: pair(1), duv_dy: pair(2), ..SurfaceUv::default() };
        write_texture_ref(&mut refs, Some(&reference), &layout);
        for v in [at.uv, at.duv_dx, at.duv_dy] {
            queries.f32s(&v.to_array());
        }
        let here = reference.lookup(&pool, &at);
        let steepness = [Vec4::new(1.0, 0.0, 1.0, 0.0), Vec4::new(0.0, 1.0, 0.0, 1.0)]
            .map(|axis| {
                let moved = |sign: f32| SurfaceUv { uv: at.uv + axis * (sign * UV_ROUNDING), ..at };
                ((reference.lookup(&pool, &moved(1.0)) - here).abs())
                    .max((reference.lookup(&pool, &moved(-1.0)) - here).abs())
            })
            .into_iter()
            .fold(Vec4::ZERO, Vec4::max);
        cpu.push((here, steepness));
        jumpy.push(has_jumps(filter));
        described.push(format!("{reference:?} at {at:?}"));
    }
    let declarations = pool_declarations(0, [0, 1, 2, 3]);
    let source = assemble(&[&TEXTURE], &[&declarations, KERNEL]);
    let part_words = (words.len() / 4).div_ceil(TEXTURE_POOL_PARTS).next_power_of_two();
    let parts: Vec<&[u8]> = words.0.chunks(4 * part_words).collect();
    assert_eq!(parts.len(), TEXTURE_POOL_PARTS, "the pool spans every part");
    let constants = [("TEXTURE_PART_SHIFT", part_words.ilog2() as f64), ("TEXTURE_POOL_SPLIT", 1.0)];
    on_every_adapter("texture filters", |gpu| {
        let out = f32s(&candela_tests::gpu::run_compute_with(
            gpu,
            (&source, &constants),
            &[parts[0], parts[1], parts[2], parts[3], &refs.0, &queries.0],
            N as u32,
            (N * 16) as u64,
        ));
        let (mut worst_continuous, mut misses, mut jumpy_count) = (0.0f32, 0usize, 0usize);
        for (i, (c, steepness)) in cpu.iter().enumerate() {
            let g = Vec4::from_slice(&out[4 * i..4 * i + 4]);
            let share = ((g - *c).abs() / (Vec4::splat(1e-4) + c.abs() * 1e-4 + *steepness)).max_element();
            if jumpy[i] {
                jumpy_count += 1;
                misses += (share > 1.0) as usize;
            } else {
                assert!(share <= 1.0, "lookup {i} ({}): cpu {c} gpu {g}", described[i]);
                worst_continuous = worst_continuous.max(share);
            }
        }
        println!(
            "texture filters on {}: continuous filters at {:.0}% of the bound; {misses} of {jumpy_count} jumpy lookups outside it",
            gpu.summary,
            100.0 * worst_continuous
        );
        assert!(misses * 200 <= jumpy_count, "{misses} of {jumpy_count} nearest/anisotropic lookups differ");
    });
}

const SOLID_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> refs: array<TextureRef>;
@group(0) @binding(1) var<storage, read> points: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> out: array<f32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&refs) {
        return;
    }
    out[i] = solid_value(refs[i], points[i].xyz);
}
"#;

/// `solid_value` in WGSL against `SolidTexture::value` on random checkers and noises (random
/// frequencies, octaves and ranges) at random points within ±20 of the origin: within 1e-5
/// (values in [0, 1] from the hash's exact integers, a fade polynomial and up to eight octaves
/// of trilinear blends: a few ULP each; measured 0 on both adapters). Checker points within
/// 1e-3 cells of a cell border are left out (the backends may round the scaled point to either
/// side). A wrong hash, gradient table or fade would move the noise by a good part of its range.
#[test]
fn the_wgsl_solid_textures_match_the_rust_ones() {
    const N: usize = 8192;
    let mut r = Random::new(43);
    let (mut refs, mut points, mut cpu, mut kept) = (GpuBytes::new(), GpuBytes::new(), Vec::new(), Vec::new());
    let layout = pool_bytes(&Assets::default()).1;
    for i in 0..N {
        let kind = if i % 2 == 0 { SolidKind::Checker } else { SolidKind::Noise };
        let solid = random_solid(&mut r, kind);
        let p = Vec3::new(r.range(-20.0, 20.0), r.range(-20.0, 20.0), r.range(-20.0, 20.0));
        write_texture_ref(&mut refs, Some(&TextureRef::solid(solid)), &layout);
        points.f32s(&p.extend(0.0).to_array());
        cpu.push(solid.value(p));
        let q = p * solid.frequency;
        let border = (q - q.round()).abs().min_element() < 1e-3;
        kept.push(kind == SolidKind::Noise || !border);
    }
    // The pool is declared (the filters name it) but unread: solids have no texels.
    let declarations = pool_declarations(0, [8, 9, 10, 11]);
    let source = assemble(&[&TEXTURE], &[&declarations, SOLID_KERNEL]);
    on_every_adapter("solid textures", |gpu| {
        let out = f32s(&candela_tests::gpu::run_compute(gpu, &source, &[&refs.0, &points.0], N as u32, (N * 4) as u64));
        let worst = (0..N).filter(|&i| kept[i]).map(|i| (out[i] - cpu[i]).abs()).fold(0.0f32, f32::max);
        println!("solid textures on {}: worst difference {worst:.1e}", gpu.summary);
        assert!(worst <= 1e-5, "solid textures differ by {worst}");
    });
}

/// A solid of `kind` with a random frequency (0.5…8 per unit), octaves (1…8) and range.
fn random_solid(r: &mut Random, kind: SolidKind) -> SolidTexture {
    let octaves = 1 + (r.next_u64() % 8) as u32;
    SolidTexture { kind, frequency: r.range(0.5, 8.0), octaves, low: r.range(0.0, 0.5), high: r.range(0.5, 1.0) }
}

/// Bindings 0–3 are the pool's parts.
const RESOLVER_KERNEL: &str = r#"
@group(0) @binding(4) var<storage, read> materials: array<Material>;
@group(0) @binding(5) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&materials) {
        return;
    }
    let q = 5u * i;
    let m = tinted(material_at(materials[i], queries[q], queries[q + 1u], queries[q + 2u], queries[q + 4u].xyz), queries[q + 3u]);
    out[7u * i] = m.emission;
    out[7u * i + 1u] = m.a;
    out[7u * i + 2u] = m.b;
    out[7u * i + 3u] = m.tint;
    out[7u * i + 4u] = mapped_direction(m);
    out[7u * i + 5u] = bump_gradient(m);
    // The cut-out reads the material as it is, before `material_at` resolves its textures.
    let alpha = alpha_at(materials[i], queries[q], queries[q + 3u]);
    out[7u * i + 6u] = vec4<f32>(alpha, select(0.0, 1.0, is_cut(materials[i], queries[q], queries[q + 3u])), 0.0, 0.0);
}
"#;

/// `material_at` then `tinted` against `Material::at` (and the normal map's direction,
/// `normal_at`, and the bump map's gradient, `height_gradient`) on random materials of every
/// surface, half of them under a vertex colour, each slot textured with probability ½ (a random
/// texture, channel, uv set and filter; a normal map or a bump map, never both, as scenes are
/// validated), half of them with a random cut-out (its alpha, `alpha_at`, and verdict, `is_cut`,
/// compared too), at random uvs and footprints of about a texel: the resolved records' parameters
/// within 1e-4·|x| + 1e-5 (the filter test's bound, a factor times a texel; measured 13% of it
/// on both adapters). The bump gradient is compared as the height differences it is made of
/// (the gradient times a texel, over the scale): two lookups of texels up to 4, so within
/// 2·(4·1e-4 + 1e-5) (measured 0.08% of that). A slot feeding the wrong parameter, channel or surface moves a parameter
/// by its whole value (reading every scalar from R instead of its channel: over 10⁵ times the
/// bound).
#[test]
fn the_wgsl_material_resolver_matches_the_rust_one() {
    const M: usize = 4096;
    let mut r = Random::new(31);
    let pool = textures(&mut r);
    let handles: Vec<_> = pool.iter().map(|(h, _)| h).collect();
    let (words, layout) = pool_bytes(&pool);
    let (mut records, mut queries, mut cpu) = (GpuBytes::new(), GpuBytes::new(), Vec::new());
    let (mut cpu_bump, mut texels, mut cuts) = (Vec::new(), Vec::new(), Vec::new());
    // A bump gradient as its height differences one texel apart.
    let differences = |g: [f32; 4], per_texel: Vec2| [g[0] * per_texel.x, g[1] * per_texel.y, g[2], g[3]];
    for _ in 0..M {
        let mut m = super::bsdf::random_material(&mut r);
        m.emission = Vec3::new(r.unit(), r.unit(), r.unit()) * 4.0;
        m.textures.normal_scale = r.range(0.0, 2.0);
        m.textures.bump_scale = r.range(0.1, 2.0) * if r.unit() < 0.5 { -1.0 } else { 1.0 };
        if r.unit() < 0.5 {
            m.cutout = Some(Cutout { cutoff: r.unit(), alpha: r.unit(), blend: false });
        }
        let mut per_texel = Vec2::ZERO;
        for slot in TextureSlot::ALL {
            if r.unit() < 0.5 && !(slot == TextureSlot::Height && m.has_normal_map()) {
                // Continuous filters only: a jump's two sides would be the filter test's question.
                let sampler = Sampler {
                    filter: [TextureFilter::Bilinear, TextureFilter::Trilinear, TextureFilter::Ewa]
                        [(r.next_u64() % 3) as usize],
                    ..Sampler::default()
                };
                let channel = [Channel::R, Channel::G, Channel::B, Channel::A][(r.next_u64() % 4) as usize];
                let uv_set = [UvSet::Uv0, UvSet::Uv1][(r.next_u64() % 2) as usize];
                let texture = handles[(r.next_u64() % 3) as usize];
                m.textures.set(slot, TextureRef { sampler, channel, uv_set, ..TextureRef::new(texture) });
                // A quarter of the parameter slots read noise instead (a solid's slots, as
                // validation allows them; the checker's cell edges are `solid_textures`' test).
                if slot.takes_solid() && r.unit() < 0.25 {
                    let solid = random_solid(&mut r, SolidKind::Noise);
                    m.textures.set(slot, TextureRef { channel, ..TextureRef::solid(solid) });
                    continue;
                }
                if slot == TextureSlot::Height {
                    let image = pool.get(texture);
                    per_texel = Vec2::new(1.0 / image.width() as f32, 1.0 / image.height() as f32)
                        / m.textures.bump_scale.abs();
                }
            }
        }
        let v = |r: &mut Random, scale: f32| Vec4::new(r.unit(), r.unit(), r.unit(), r.unit()) * scale;
        // Half the points with a vertex colour.
        let color = if r.unit() < 0.5 { v(&mut r, 1.0) } else { Vec4::ONE };
        let object = (v(&mut r, 4.0) - Vec4::splat(2.0)).truncate();
        let at = SurfaceUv { uv: v(&mut r, 2.0), duv_dx: v(&mut r, 0.01), duv_dy: v(&mut r, 0.01), color, object };
        m.write_gpu(&mut records, &layout);
        for q in [at.uv, at.duv_dx, at.duv_dy, at.color, object.extend(0.0)] {
            queries.f32s(&q.to_array());
        }
        let mut resolved = GpuBytes::new();
        m.at(&pool, &at).write_gpu(&mut resolved, &layout);
        // The record's emission, a, b and tint: bytes 16..80; then the normal map's direction.
        cpu.extend(f32s(&resolved.0[16..80]));
        cpu.extend(m.normal_at(&pool, &at).map_or([0.0; 4], |d| d.extend(1.0).to_array()));
        let bump = m.height_gradient(&pool, &at).map(|(set, g)| [g.x, g.y, set as u32 as f32, 1.0]);
        cpu_bump.extend(differences(bump.unwrap_or([0.0; 4]), per_texel));
        texels.push(per_texel);
        cuts.push((m.alpha_at(&pool, at.uv, at.color), m.is_cut(&pool, at.uv, at.color), m.cutout));
    }
    let declarations = pool_declarations(0, [0, 1, 2, 3]);
    let source = assemble(&[&TEXTURE], &[&declarations, RESOLVER_KERNEL]);
    let empty = [0u8; 4];
    on_every_adapter("material resolver", |gpu| {
        let out = f32s(&candela_tests::gpu::run_compute(
            gpu,
            &source,
            &[&words.0, &empty, &empty, &empty, &records.0, &queries.0],
            M as u32,
            (M * 112) as u64,
        ));
        let (parameters, bumps): (Vec<_>, Vec<_>) = out.chunks(28).map(|c| (&c[..20], &c[20..24])).unzip();
        // Alpha: a point lookup's alpha times two factors, within the parameters' bound; the
        // verdict the same wherever alpha is further than that bound from the cutoff.
        let mut worst_alpha = 0.0f32;
        for (i, (c, &(alpha, cut, cutout))) in out.chunks(28).zip(&cuts).enumerate() {
            let bound = 1e-4 * alpha.abs() + 1e-5;
            worst_alpha = worst_alpha.max((c[24] - alpha).abs() / bound);
            let decided = cutout.is_some_and(|k| (alpha - k.cutoff).abs() > bound);
            assert!(!decided || (c[25] == 1.0) == cut, "material {i}: alpha {alpha} (gpu {}), cut {cut}", c[24]);
        }
        assert!(worst_alpha <= 1.0, "alpha: {:.0}% of the bound", 100.0 * worst_alpha);
        let parameters: Vec<f32> = parameters.concat();
        let bumps: Vec<f32> = bumps
            .iter()
            .zip(&texels)
            .flat_map(|(g, &per_texel)| differences([g[0], g[1], g[2], g[3]], per_texel))
            .collect();
        let (e, at) = super::bsdf::worst_error(&cpu, &parameters, 1e-4, 1e-5);
        let (bump_e, bump_at) = super::bsdf::worst_error(&cpu_bump, &bumps, 0.0, 2.0 * (4.0 * 1e-4 + 1e-5));
        println!(
            "material resolver on {}: {:.2}% of the bound (cpu {}, gpu {}); bump gradients {:.2}% of theirs; alpha {:.2}%",
            gpu.summary,
            e * 100.0,
            cpu[at],
            parameters[at],
            bump_e * 100.0,
            worst_alpha * 100.0,
        );
        assert!(e <= 1.0, "parameter {at} (material {}): cpu {} gpu {}", at / 20, cpu[at], parameters[at]);
        assert!(
            bump_e <= 1.0,
            "bump gradient of material {}: cpu {} gpu {}",
            bump_at / 4,
            cpu_bump[bump_at],
            bumps[bump_at]
        );
    });
}

/// One raster frame of `textured.ron` with every texture read through `filter`.
fn textured_frame(e: &mut candela_engine::Engine, filter: TextureFilter) -> candela_engine::image::Film {
    set_texture_filter(&mut e.world_mut().resource_mut::<Assets<Material>>(), filter);
    e.world_mut().insert_resource(RenderMode::default());
    let backend = e.backend().kind();
    frame_on(e, backend, &[PassId::Shadow, PassId::Raster]);
    let camera = e.cameras()[0];
    e.frame(camera).expect("a film").clone()
}

/// (filter, mean FLIP bound, 99th-percentile bound): 3× the larger adapter's measurement (in
/// comments; llvmpipe GL each time). The unfiltered modes alias: a uv a few ULP apart on the
/// two backends can pick another checker cell, which bilinear's percentile shows.
#[rustfmt::skip]
const RASTER_BOUNDS: [(TextureFilter, f32, f32); 5] = [
    (TextureFilter::Nearest, 0.0016, 0.020),     // 0.00053, 0.0067
    (TextureFilter::Bilinear, 0.0048, 0.078),    // 0.00159, 0.0261 (Vulkan)
    (TextureFilter::Trilinear, 0.0029, 0.033),   // 0.00095, 0.0110 (Vulkan)
    (TextureFilter::Anisotropic, 0.0034, 0.041), // 0.00113, 0.0135
    (TextureFilter::Ewa, 0.0033, 0.030),         // 0.00109, 0.0099
];

#[test]
fn the_textured_scene_rasterizes_alike_in_every_filter_mode() {
    let mut cpu = engine(&scene("textured.ron"));
    let references: Vec<_> = TextureFilter::ALL.iter().map(|&f| textured_frame(&mut cpu, f)).collect();
    on_every_adapter("textured raster parity", |gpu| {
        let mut e = engine(&scene("textured.ron"));
        use_gpu(&mut e, gpu);
        for (&(filter, mean_bound, p99_bound), reference) in RASTER_BOUNDS.iter().zip(&references) {
            let ours = textured_frame(&mut e, filter);
            let error = flip(reference, &ours, 0.0, candela_engine::components::Tonemap::Aces);
            let mut v = error.per_pixel.clone();
            v.sort_by(f32::total_cmp);
            let p99 = v[((v.len() - 1) as f64 * 0.99).round() as usize];
            println!("  {filter}: mean FLIP {:.5}, 99th percentile {p99:.4}", error.mean);
            assert!(
                error.mean <= mean_bound && p99 <= p99_bound,
                "{filter} on {}: {} / {p99}",
                gpu.summary,
                error.mean
            );
        }
    });
}

/// A static textured scene uploads its texture pool and its material table once over ten frames
/// of raster and trace together (both are shared: the second pass finds them current), and each
/// mesh once into the vertex pool the raster, shadow and trace passes share (`GpuMeshes`: the
/// shadow pass, first in the frame, uploads, the others find them there); a camera move
/// (frame 5) uploads no texture and no geometry: the tracer keeps its meshes' nodes and leaves,
/// rewriting only the top level, instances, materials and lights of the scene it re-extracts
/// in the new render space.
#[test]
fn a_static_textured_scene_uploads_its_textures_and_geometry_once() {
    on_every_adapter("texture uploads", |gpu| {
        let mut e = engine(&scene("textured.ron"));
        use_gpu(&mut e, gpu);
        candela_tests::set_first_camera(&mut e, |c| (c.width, c.height) = (32, 24));
        let options = TraceOptions { spp: 1, ..TraceOptions::default() };
        e.world_mut().insert_resource(RenderMode { raster: true, trace: Some(options) });
        let count = |report: &candela_engine::FrameReport, pass: PassId, name: &str| {
            report.pass(pass).and_then(|p| p.counts.get(name).copied()).unwrap_or(0)
        };
        let uploaded =
            |report: &candela_engine::FrameReport, pass: PassId| count(report, pass, "texture_bytes_uploaded");
        let (mut totals, mut geometry, mut material_counts) = (Vec::new(), Vec::new(), Vec::new());
        for frame in 0..10 {
            if frame == 5 {
                // A camera move: the pool (and the materials) stay as they are.
                let camera = e.cameras()[0];
                let mut t = e.world_mut().get_mut::<candela_engine::components::Transform>(camera).unwrap();
                t.translation.x += 0.1;
            }
            let report = frame_on(&mut e, candela_engine::backend::BackendKind::Wgpu, &[PassId::Raster, PassId::Trace]);
            totals.push(uploaded(&report, PassId::Raster) + uploaded(&report, PassId::Trace));
            let materials = |pass| count(&report, pass, "materials_uploaded");
            material_counts.push(materials(PassId::Raster) + materials(PassId::Trace));
            geometry.push([
                count(&report, PassId::Raster, "meshes_uploaded"),
                count(&report, PassId::Shadow, "meshes_uploaded"),
                count(&report, PassId::Trace, "geometry_bytes_uploaded"),
                count(&report, PassId::Trace, "scenes_uploaded"),
            ]);
        }
        let pool = totals[0];
        assert!(pool > 256 * 256 * 4, "frame 0 uploaded {pool} texture bytes");
        assert!(totals[1..].iter().all(|&b| b == 0), "texture bytes per frame: {totals:?}");
        // The board and the globe, once for both passes.
        assert_eq!(material_counts[0], 2, "materials per frame: {material_counts:?}");
        assert!(material_counts[1..].iter().all(|&m| m == 0), "materials per frame: {material_counts:?}");
        // Frame 0: the plane and the ball, once for raster and shadow together; the tracer's
        // BVH nodes and leaves.
        assert!(geometry[0][0] + geometry[0][1] == 2 && geometry[0][2] > 0, "frame 0: {:?}", geometry[0]);
        for (frame, g) in geometry.iter().enumerate().skip(1) {
            assert_eq!(g[..3], [0, 0, 0], "frame {frame} uploaded geometry (raster, shadow meshes; traced bytes)");
            // The static frames upload no traced scene at all; the move re-extracts one.
            assert_eq!(g[3], (frame == 5) as u64, "frame {frame}: traced scenes uploaded");
        }
        // One vertex pool holds each mesh once for the three passes.
        let meshes = e.world().resource::<Assets<candela_engine::mesh::Mesh>>();
        let vertices: usize = meshes.iter().map(|(_, m)| m.positions().len()).sum();
        let (used, dead) = e.world().resource::<candela_engine::mesh::gpu::GpuMeshes>().occupancy();
        assert_eq!((used.0 as usize, dead), (vertices, (0, 0)), "the pool holds every mesh once");
    });
}

/// Uv set 1 on the wgpu raster and tracer (`uv_sets.rs` says how).
#[test]
fn uv_set_1_reads_the_meshes_second_set() {
    on_every_adapter("uv set 1", |gpu| {
        candela_tests::uv_sets::uv_set_1_reads_the_meshes_second_set(&candela_tests::On::Wgpu(gpu));
    });
}

/// Textured emission in the wgpu tracer (`emission_textures.rs` says how).
#[test]
fn a_half_black_emission_texture_shines_as_the_white_half() {
    on_every_adapter("emission texture", |gpu| {
        candela_tests::emission_textures::a_half_black_emission_texture_shines_as_the_white_half(
            &candela_tests::On::Wgpu(gpu),
        );
    });
}

/// Textured emission in the wgpu rasterizer: a grey texture as its constant
/// (`emission_textures.rs`), and the half-black panel as the CPU rasterizes it (FLIP; the
/// bound is 3× the larger adapter's measurement, 0.00097 on llvmpipe GL, 0.00025 on lavapipe:
/// the panel's black half drawn white would cost over 0.05).
#[test]
fn textured_emission_rasterizes_as_on_the_cpu() {
    use candela_tests::emission_textures::{a_grey_emission_texture_rasterizes_as_its_constant, raster, scenes};
    let [textured, ..] = scenes();
    let reference = raster(&candela_tests::On::Cpu, &textured);
    on_every_adapter("emission texture raster", |gpu| {
        let on = candela_tests::On::Wgpu(gpu);
        a_grey_emission_texture_rasterizes_as_its_constant(&on);
        let ours = raster(&on, &textured);
        let error = flip(&reference, &ours, 0.0, candela_engine::components::Tonemap::Aces);
        println!("  half-black panel: mean FLIP {:.5}", error.mean);
        assert!(error.mean <= 0.003, "{}", error.mean);
    });
}

/// Every scalar parameter and tint from a texture in the wgpu rasterizer and tracer
/// (`textured_parameters.rs` says how).
#[test]
fn every_scalar_and_tint_parameter_reads_its_texture() {
    on_every_adapter("textured parameters", |gpu| {
        candela_tests::textured_parameters::every_scalar_and_tint_parameter_reads_its_texture(
            &candela_tests::On::Wgpu(gpu),
        );
    });
}

/// Alpha cut-outs in the wgpu rasterizer, shadow maps and tracer (`cutouts.rs` says how).
#[test]
fn alpha_cutouts_cut_the_view_the_shadows_and_the_rays() {
    on_every_adapter("cut-outs", |gpu| {
        let on = candela_tests::On::Wgpu(gpu);
        candela_tests::cutouts::rays_and_shadows_pass_through_the_cut(&on);
        candela_tests::cutouts::a_fully_cut_surface_casts_no_shadow(&on);
        candela_tests::cutouts::the_raster_and_traced_shadows_of_a_cut_out_agree(&on);
    });
}

/// Normal and bump maps in the wgpu rasterizer and tracer (`normal_maps.rs` says how).
#[test]
fn a_constant_normal_map_shades_as_the_normal_it_gives() {
    on_every_adapter("normal maps", |gpu| {
        let on = candela_tests::On::Wgpu(gpu);
        candela_tests::normal_maps::a_constant_normal_map_shades_as_the_normal_it_gives(&on);
        candela_tests::normal_maps::a_normal_map_under_the_surface_leaks_no_light(&on);
        candela_tests::normal_maps::a_height_ramp_bumps_as_the_slope_it_gives(&on);
    });
}

/// A random unit shading normal and a geometric normal on its side, up to about 60° from it.
fn normal_pair(r: &mut Random) -> (Vec3, Vec3) {
    let n = r.unit_vector();
    let ng = (n + r.unit_vector() * 0.8).normalize();
    (n, if ng.dot(n) < 0.0 { -ng } else { ng })
}

const NORMAL_RULE_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&queries) / 4u {
        return;
    }
    let q = 4u * i;
    out[i] = vec4<f32>(mapped_normal(queries[q].xyz, queries[q + 1u], queries[q + 2u].xyz, queries[q + 3u].xyz), 0.0);
}
"#;

/// `mapped_normal` in WGSL against `math::mapped_normal` on random frames and map directions,
/// a third of them under the geometric horizon (the rule's other branch), the geometric normal
/// up to 60° from the interpolated one, tangents off the surface as interpolated ones are: within
/// 1e-5 per component (unit vectors from a few products and square roots; measured 5.4% of it on
/// llvmpipe GL, 4.8% on lavapipe).
#[test]
fn the_wgsl_normal_rule_matches_the_rust_one() {
    const M: usize = 8192;
    let mut r = Random::new(37);
    let (mut queries, mut cpu) = (GpuBytes::new(), Vec::new());
    for i in 0..M {
        let (n, ng) = normal_pair(&mut r);
        // Tangents as interpolation leaves them: near the surface, not on it (Gram-Schmidt of one
        // nearly along n would amplify rounding, which no mesh's tangent asks of it).
        let along = r.unit_vector();
        let tangent = (along - n * (0.6 * along.dot(n))).normalize().extend(if r.unit() < 0.5 { -1.0 } else { 1.0 });
        let mut mapped = r.unit_vector();
        if i % 3 != 0 {
            mapped.z = mapped.z.abs();
        }
        for v in [n.extend(0.0), tangent, ng.extend(0.0), mapped.extend(0.0)] {
            queries.f32s(&v.to_array());
        }
        cpu.extend(candela_engine::math::mapped_normal(n, tangent, ng, mapped).extend(0.0).to_array());
    }
    let source = assemble(&[], &[NORMAL_RULE_KERNEL]);
    on_every_adapter("normal rule", |gpu| {
        let out = f32s(&candela_tests::gpu::run_compute(gpu, &source, &[&queries.0], M as u32, (M * 16) as u64));
        let (e, at) = super::bsdf::worst_error(&cpu, &out, 0.0, 1e-5);
        println!("normal rule on {}: {:.1}% of the bound (cpu {}, gpu {})", gpu.summary, e * 100.0, cpu[at], out[at]);
        assert!(e <= 1.0, "component {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}

const BUMP_RULE_KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(1) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&queries) / 4u {
        return;
    }
    let q = 4u * i;
    let e1 = queries[q + 2u];
    let e2 = queries[q + 3u];
    let gradient = plane_gradient(e1.xyz, e2.xyz, e1.w, e2.w);
    out[i] = vec4<f32>(bumped_normal(queries[q].xyz, queries[q + 1u].xyz, gradient), 0.0);
}
"#;

/// `plane_gradient` then `bumped_normal` in WGSL against `math`'s on random normals, geometric
/// normals up to 60° from them, edge pairs (a triangle's or a pixel's steps, 0.1 to 1 long) and
/// height changes along them of up to 1, so slopes from none to past the horizon: within 1e-5
/// per component (the normal rule's bound: a 2×2 solve, then unit vectors from a few products
/// and square roots; measured 13% of it on llvmpipe GL, 1.2% on lavapipe).
#[test]
fn the_wgsl_bump_rule_matches_the_rust_one() {
    const M: usize = 8192;
    let mut r = Random::new(41);
    let (mut queries, mut cpu) = (GpuBytes::new(), Vec::new());
    for _ in 0..M {
        let (n, ng) = normal_pair(&mut r);
        // Edges in ng's plane, not too close to parallel (a near-degenerate triangle's
        // gradient is as ill-conditioned on both sides).
        let frame = candela_engine::math::ShadingFrame::from_normal(ng);
        let edge = |r: &mut Random, angle: f32| (frame.s * angle.cos() + frame.t * angle.sin()) * r.range(0.1, 1.0);
        let a = r.range(0.0, std::f32::consts::TAU);
        let between = r.range(0.3, std::f32::consts::PI - 0.3);
        let (e1, e2) = (edge(&mut r, a), edge(&mut r, a + between));
        let (d1, d2) = (r.range(-1.0, 1.0), r.range(-1.0, 1.0));
        for v in [n.extend(0.0), ng.extend(0.0), e1.extend(d1), e2.extend(d2)] {
            queries.f32s(&v.to_array());
        }
        let gradient = candela_engine::math::plane_gradient(e1, e2, d1, d2);
        cpu.extend(candela_engine::math::bumped_normal(n, ng, gradient).extend(0.0).to_array());
    }
    let source = assemble(&[], &[BUMP_RULE_KERNEL]);
    on_every_adapter("bump rule", |gpu| {
        let out = f32s(&candela_tests::gpu::run_compute(gpu, &source, &[&queries.0], M as u32, (M * 16) as u64));
        let (e, at) = super::bsdf::worst_error(&cpu, &out, 0.0, 1e-5);
        println!("bump rule on {}: {:.1}% of the bound (cpu {}, gpu {})", gpu.summary, e * 100.0, cpu[at], out[at]);
        assert!(e <= 1.0, "component {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}

/// Occlusion maps on wgpu (`occlusion_maps.rs` says how).
#[test]
fn an_occlusion_map_darkens_the_raster_ambient_alone() {
    on_every_adapter("occlusion maps", |gpu| {
        candela_tests::occlusion_maps::an_occlusion_map_darkens_the_raster_ambient_alone(&candela_tests::On::Wgpu(gpu));
    });
}

/// Vertex colours on wgpu (`vertex_colors.rs` says how).
#[test]
fn vertex_colors_multiply_the_base_color() {
    on_every_adapter("vertex colours", |gpu| {
        candela_tests::vertex_colors::vertex_colors_multiply_the_base_color(&candela_tests::On::Wgpu(gpu));
    });
}

/// Flat shading reads textures at the centroid and Gouraud shading at the vertices, and a solid
/// checker shows the object's cells, on wgpu (`flat_textures.rs`, `solid_textures.rs` say how).
#[test]
fn flat_and_gouraud_shading_read_textures_where_they_light() {
    on_every_adapter("flat textures", |gpu| {
        candela_tests::flat_textures::flat_shading_reads_textures_at_the_centroid(&candela_tests::On::Wgpu(gpu));
        candela_tests::flat_textures::gouraud_shading_reads_textures_at_the_vertices(&candela_tests::On::Wgpu(gpu));
        candela_tests::solid_textures::a_solid_checker_shows_the_objects_cells(&candela_tests::On::Wgpu(gpu));
    });
}
