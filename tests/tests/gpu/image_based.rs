//! Image-based lighting on the wgpu rasterizer (`image_based.wgsl`): `ibl_reflected` against
//! `ImageBasedSource::reflected` on 16k random shading points over every material, and the
//! CPU's raster furnaces (`candela_tests::image_based`) on every adapter. The raster parity test
//! holds the two environment scenes to the CPU's frames — the sky's sun with its shadow maps
//! among them (the CPU's sun-shadow test traces 256 spp, minutes on a software adapter).

use std::sync::Arc;

use candela_engine::assets::Assets;
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::light::image_based::{ImageBasedLight, ImageBasedSettings, dfg_table};
use candela_engine::light::{EnvironmentMap, EnvironmentSampling};
use candela_engine::texture::Texture;
use candela_engine::texture::gpu::pool_bytes;
use candela_systems::raster::gpu::image_based_record;
use candela_systems::raster::gpu::shader::image_based_source;
use candela_systems::raster::image_based::{IblPoint, ImageBasedSource};
use candela_tests::environment_maps::sky_and_sun;
use candela_tests::gpu::{f32s, on_every_adapter, run_compute_with};
use candela_tests::{On, image_based};
use glam::{Quat, Vec3};

use super::bsdf::{above, random_material};
use super::random::Random;

#[test]
fn white_furnaces_give_one_in_the_wgpu_rasterizer() {
    on_every_adapter("image-based furnaces", |gpu| image_based::white_furnaces_give_one(&On::Wgpu(gpu)));
}

const N: usize = 16_384;

const KERNEL: &str = r#"
@group(0) @binding(4) var<storage, read> ibl_record: array<ImageBased>;
@group(0) @binding(5) var<storage, read> materials: array<Material>;
@group(0) @binding(6) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> out: array<vec4<f32>>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&materials) {
        return;
    }
    let a = queries[4u * i];
    let b = queries[4u * i + 1u];
    let dpx = queries[4u * i + 2u].xyz;
    let dpy = queries[4u * i + 3u].xyz;
    out[i] = vec4<f32>(ibl_reflected(ibl_record[0], materials[i], a.xyz, b.xyz, a.w, b.w, dpx, dpy), 0.0);
}
"#;

/// The kernel twins the CPU's image-based lighting: a sky with a sun (10³ over a 3° disc,
/// 64×32, turned), prepared at a small ladder (resolution 32, 16 samples: the twins read the
/// same prefiltered texels whatever their count), lights 16k random points — every material
/// kind, normals anywhere, a quarter of the views within 0.1° of the horizon, curvatures
/// convex, concave and flat, occlusion on half, pixel footprints of every size around the
/// sun's glint — and the GPU's radiance matches the CPU's to
/// relative 2·10⁻⁴ plus 10⁻⁵ of the sun's radiance: the map-frame uv through atan2 differs by
/// ULPs, which across the sun's edge move the bilinear value by the sun's gradient (measured:
/// 35% of this bound at worst, 3.9·10⁻³ on 6.33, on both software adapters; a wrong rung or a
/// dropped term is off by tens of percent).
#[test]
fn the_wgsl_image_based_lighting_matches_the_rust_one() {
    let sun = 1e3;
    let panorama = sky_and_sun(
        64,
        32,
        (Vec3::new(0.2, 0.3, 0.5), Vec3::splat(0.1)),
        (Vec3::splat(sun), Vec3::new(0.4, 0.5, -0.7).normalize(), 3f32.to_radians()),
    );
    let map = Arc::new(EnvironmentMap::new(panorama.texture(), 1.5, EnvironmentSampling::Luminance));
    let settings = ImageBasedSettings { resolution: 32, samples: 16, ..ImageBasedSettings::default() };
    let light = Arc::new(ImageBasedLight::new(&map, settings));
    let mut textures = Assets::<Texture>::default();
    let levels: Vec<_> = light.prefiltered_levels().iter().map(|t| textures.add(t.clone())).collect();
    // The mirror rung as the raster pass prepares it: the map without its sun, which comes
    // back as the glint.
    let sunless = light.sunless_map().expect("the sky's sun is taken out");
    let mirror = textures.add(sunless.clone());
    let rungs = std::array::from_fn(|k| if k == 0 { mirror } else { levels[k - 1] });
    let dfg = textures.add(dfg_table().clone());
    let (pool, layout) = pool_bytes(&textures);
    let map_from_world = (Quat::from_rotation_y(0.8) * Quat::from_rotation_x(-0.3)).inverse();
    let source = ImageBasedSource::new(light, map_from_world, map.mean_radiance(), Some((rungs, dfg)));

    let mut r = Random::new(41);
    let (mut materials, mut queries, mut cpu) = (GpuBytes::new(), GpuBytes::new(), Vec::with_capacity(4 * N));
    for i in 0..N {
        let m = random_material(&mut r);
        let n = r.unit_vector();
        let wo = above(&mut r, n);
        let curvature = match i % 3 {
            0 => r.range(0.1, 10.0),
            1 => -r.range(0.1, 10.0),
            _ => 0.0,
        };
        let occlusion = if i % 2 == 0 { 1.0 } else { r.unit() };
        // Pixel steps of 10⁻⁴ to 10⁻¹ m: footprints from inside the sun to far around it.
        let mut step = || r.unit_vector() * 10f32.powf(r.range(-4.0, -1.0));
        let dp = (step(), step());
        m.write_gpu(&mut materials, &Default::default());
        queries.f32s(&[n.x, n.y, n.z, curvature, wo.x, wo.y, wo.z, occlusion]);
        queries.f32s(&[dp.0.x, dp.0.y, dp.0.z, 0.0, dp.1.x, dp.1.y, dp.1.z, 0.0]);
        let v = source.reflected(&m.surface, IblPoint { n, wo, curvature, occlusion, dp });
        cpu.extend([v.x, v.y, v.z, 0.0]);
    }
    let record = image_based_record(Some(&source), &layout);
    let shader = image_based_source(KERNEL);
    // The pool unsplit: part 0 holds it, the others are bound but never read.
    let shift = (pool.len() / 4).next_power_of_two().ilog2().max(4);
    let constants = [("TEXTURE_PART_SHIFT", shift as f64), ("TEXTURE_POOL_SPLIT", 0.0)];
    let empty = [0u8; 16];
    let inputs: [&[u8]; 7] = [&pool.0, &empty, &empty, &empty, &record.0, &materials.0, &queries.0];
    on_every_adapter("image-based lighting kernel", |gpu| {
        let out = f32s(&run_compute_with(gpu, (&shader, &constants), &inputs, N as u32, (N * 16) as u64));
        let (e, at) = (0..cpu.len())
            .map(|i| ((cpu[i] - out[i]).abs() / (2e-4 * cpu[i].abs() + 1e-5 * sun), i))
            .fold((0.0f32, 0), |a, b| if b.0 > a.0 { b } else { a });
        println!(
            "image-based lighting kernel on {}: {:.1}% of the bound (cpu {}, gpu {})",
            gpu.summary,
            e * 100.0,
            cpu[at],
            out[at]
        );
        assert!(e <= 1.0, "output {at}: cpu {} gpu {}", cpu[at], out[at]);
    });
}
