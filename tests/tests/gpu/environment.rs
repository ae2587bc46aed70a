//! Environment maps on wgpu: `environment.wgsl` and `distribution2d.wgsl` against
//! `light::environment` on 16k draws and directions, the χ² test of #3 run on GPU-drawn
//! directions (with its control), and the CPU tracer's environment tests
//! (`candela_tests::environment`) on the wgpu tracer.

use std::collections::HashMap;
use std::sync::Arc;

use candela_engine::assets::Assets;
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::light::{EnvironmentMap, EnvironmentSampling, PlacedEnvironment};
use candela_engine::sampling::chi2::{Chi2Config, sphere_test};
use candela_engine::sampling::{hash_key, unit_float};
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::{pool_bytes, pool_declarations};
use candela_engine::wgsl::{ENVIRONMENT, assemble};
use candela_tests::On;
use candela_tests::environment_maps::sky_and_sun;
use candela_tests::gpu::{f32s, on_every_adapter, run_compute_with};
use glam::{Quat, Vec2, Vec3};

use super::random::Random;

const KERNEL: &str = r#"
@group(0) @binding(4) var<storage, read> environment_table: array<u32>;
@group(0) @binding(5) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(6) var<storage, read_write> out: array<vec4<f32>>;

fn environment_word(i: u32) -> u32 {
    return environment_table[i];
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = id.x + id.y * groups.x * 64u;
    if 3u * i + 2u >= arrayLength(&out) {
        return;
    }
    let q = queries[i];
    let s = environment_map_sample(q.xy);
    out[3u * i] = vec4<f32>(s.wi, select(-1.0, s.pdf, s.ok));
    // The query's direction from its zw as uv.
    let d = environment_uv_to_direction(q.zw).xyz;
    out[3u * i + 1u] = vec4<f32>(environment_map_radiance(d), environment_map_pdf(d));
    out[3u * i + 2u] = vec4<f32>(d, 0.0);
}
"#;

/// A sky-and-sun map (a sun of 10³ over a 1° disc, 64×32), turned, and what the kernel binds:
/// the texture pool's four parts (the map alone) and the environment table.
fn placed_map(sun: f32) -> (PlacedEnvironment, GpuBytes, GpuBytes) {
    let sun_direction = Vec3::new(0.4, 0.5, -0.7).normalize();
    let panorama = sky_and_sun(
        64,
        32,
        (Vec3::new(0.2, 0.3, 0.5), Vec3::splat(0.1)),
        (Vec3::splat(sun), sun_direction, 4f32.to_radians()),
    );
    let mut textures = Assets::<Texture>::default();
    let handle = textures.add(panorama.texture());
    let (pool, layout) = pool_bytes(&textures);
    let map = Arc::new(EnvironmentMap::new(panorama.texture(), 1.5, EnvironmentSampling::Luminance));
    let world_from_map = Quat::from_rotation_y(0.8) * Quat::from_rotation_x(-0.3);
    let table = map.gpu_table(world_from_map, layout.of(handle).0);
    (PlacedEnvironment { map, world_from_map, texture: Some(handle), image_based: Default::default() }, pool, table)
}

/// Runs the kernel on `queries` (u for a draw in xy, a direction's uv in zw).
fn run(gpu: &candela_engine::backend::GpuContext, pool: &GpuBytes, table: &GpuBytes, queries: &GpuBytes) -> Vec<f32> {
    let declarations = pool_declarations(0, [0, 1, 2, 3]);
    let source = assemble(&[&ENVIRONMENT], &[&declarations, KERNEL]);
    // The pool unsplit: part 0 holds it, the others are bound but never read.
    let shift = (pool.len() / 4).next_power_of_two().ilog2().max(4);
    let constants = [("TEXTURE_PART_SHIFT", shift as f64), ("TEXTURE_POOL_SPLIT", 0.0)];
    let n = queries.len() / 16;
    let empty = [0u8; 16];
    f32s(&run_compute_with(
        gpu,
        (&source, &constants),
        &[&pool.0, &empty, &empty, &empty, &table.0, &queries.0],
        n as u32,
        (n * 48) as u64,
    ))
}

/// |gpu − cpu| ≤ relative·|cpu| + absolute.
fn close(cpu: f32, gpu: f32, relative: f32, absolute: f32) -> bool {
    (cpu - gpu).abs() <= relative * cpu.abs() + absolute
}

/// On 16k uniform pairs and directions: a GPU draw is the Rust draw (direction to 10⁻³,
/// pdf to 10⁻³ relative) but for draws on a cell's edge, which rounding may put in the
/// neighbour (at most 1 in 500); the radiance along a direction to 10⁻⁴ relative plus how much
/// it changes within 10⁻⁵ rad there (the same bilinear filter; the direction's uv differs by
/// the trigonometry's ULPs, ~10⁻⁶, which at the sun's rim moves Le by 0.1%); the pdf of a
/// direction to 10⁻³ but on cell edges.
#[test]
fn the_wgsl_environment_map_matches_the_rust_one() {
    const N: usize = 16_384;
    let (placed, pool, table) = placed_map(1e3);
    let mut r = Random::new(41);
    let mut queries = GpuBytes::new();
    let cases: Vec<(Vec2, Vec2)> =
        (0..N).map(|_| (Vec2::new(r.unit(), r.unit()), Vec2::new(r.unit(), r.unit()))).collect();
    for (u, uv) in &cases {
        queries.f32s(&[u.x, u.y, uv.x, uv.y]);
    }
    on_every_adapter("environment map", |gpu| {
        let out = run(gpu, &pool, &table, &queries);
        let (mut drawn_elsewhere, mut pdf_elsewhere) = (0, 0);
        for (i, (u, _)) in cases.iter().enumerate() {
            let o = &out[12 * i..12 * i + 12];
            match placed.sample(*u) {
                None => assert_eq!(o[3], -1.0, "draw {i}: the GPU drew where Rust did not"),
                Some((wi, pdf)) => {
                    let same =
                        (Vec3::new(o[0], o[1], o[2]) - wi).abs().max_element() <= 1e-3 && close(pdf, o[3], 1e-3, 0.0);
                    drawn_elsewhere += !same as usize;
                }
            }
            let d = Vec3::new(o[8], o[9], o[10]);
            let le = placed.radiance(d);
            let frame = candela_engine::math::ShadingFrame::from_normal(d);
            let steepness = [frame.s, -frame.s, frame.t, -frame.t]
                .map(|t| (placed.radiance((d + 1e-5 * t).normalize()) - le).abs())
                .into_iter()
                .fold(Vec3::ZERO, Vec3::max);
            let within = (0..3).all(|c| close(le[c], o[4 + c], 1e-4, 1e-5 + steepness[c]));
            assert!(within, "direction {i} {d}: Le {le} against {:?}", &o[4..7]);
            pdf_elsewhere += !close(placed.pdf(d), o[7], 1e-3, 0.0) as usize;
        }
        println!(
            "environment map on {}: {drawn_elsewhere} draws and {pdf_elsewhere} pdfs of {N} in another cell",
            gpu.summary
        );
        assert!(
            drawn_elsewhere * 500 <= N && pdf_elsewhere * 500 <= N,
            "{drawn_elsewhere} draws, {pdf_elsewhere} pdfs differ"
        );
    });
}

/// The χ² sphere test (10⁶ draws, 20×40 cells, α = 10⁻³) on directions the GPU drew, against
/// the Rust pdf; the control: the same draws against the pdf of the map whose sun is 10%
/// brighter, rejected.
#[test]
fn gpu_drawn_directions_fit_the_rust_pdf() {
    let (placed, pool, table) = placed_map(1e3);
    let (brighter, ..) = placed_map(1.1e3);
    let config = Chi2Config::default();
    // The uniforms `sphere_test` draws, in its order, so the GPU's draws can stand in for it.
    let uniforms: Vec<Vec2> = (0..config.samples as u64)
        .map(|i| Vec2::new(unit_float(hash_key(config.seed, i, 0, 1)), unit_float(hash_key(config.seed, i, 0, 2))))
        .collect();
    on_every_adapter("environment map chi2", |gpu| {
        let mut drawn: HashMap<[u32; 2], Option<Vec3>> = HashMap::with_capacity(uniforms.len());
        // In dispatches of 2¹⁸ draws: each buffer stays far under any adapter's binding limit.
        for chunk in uniforms.chunks(1 << 18) {
            let mut queries = GpuBytes::new();
            for u in chunk {
                queries.f32s(&[u.x, u.y, 0.5, 0.5]);
            }
            let out = run(gpu, &pool, &table, &queries);
            drawn.extend(chunk.iter().enumerate().map(|(i, u)| {
                let o = &out[12 * i..12 * i + 4];
                ([u.x.to_bits(), u.y.to_bits()], (o[3] >= 0.0).then(|| Vec3::new(o[0], o[1], o[2])))
            }));
        }
        let sampled = |_: f32, u: Vec2| drawn[&[u.x.to_bits(), u.y.to_bits()]];
        let result = sphere_test(&config, sampled, |d| placed.pdf(d));
        let control = sphere_test(&config, sampled, |d| brighter.pdf(d));
        println!("  p = {:.3}; against the brighter sun: p = {:.1e}", result.p_value, control.p_value);
        assert!(result.passes(1e-3), "on {}: {result:?}", gpu.summary);
        assert!(!control.passes(1e-3), "on {}: a sun 10% brighter passed: {control:?}", gpu.summary);
    });
}

#[test]
fn a_white_map_returns_the_albedo() {
    on_every_adapter("white map furnace", |gpu| {
        candela_tests::environment::a_white_map_returns_the_albedo(&On::Wgpu(gpu));
    });
}

#[test]
fn a_two_hemisphere_map_gives_the_closed_form_irradiance() {
    on_every_adapter("two-hemisphere map", |gpu| {
        candela_tests::environment::a_two_hemisphere_map_gives_the_closed_form_irradiance(&On::Wgpu(gpu));
    });
}

#[test]
fn an_asymmetric_map_shows_its_orientation() {
    on_every_adapter("asymmetric map", |gpu| {
        candela_tests::environment::an_asymmetric_map_shows_its_orientation(&On::Wgpu(gpu));
    });
}

#[test]
fn importance_sampling_a_sun_beats_uniform_sampling() {
    on_every_adapter("sun sampling", |gpu| {
        candela_tests::environment::importance_sampling_a_sun_beats_uniform_sampling(&On::Wgpu(gpu));
    });
}
