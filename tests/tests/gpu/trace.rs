//! The path tracer on wgpu against the CPU's (#18), on every adapter: statistically equal
//! frames (a z-test on 8×8 block means from both variance images, independent seeds) on the
//! Cornell boxes, the furnace and every `scenes/hard/` scene; the Cornell box mean against
//! Mitsuba; the same sample streams giving the same paths; watertight ray queries; and a BVH
//! the builder had to cap still found exactly.

use std::path::PathBuf;
use std::sync::Arc;

use candela_engine::Engine;
use candela_engine::components::{Camera, Integrator};
use candela_engine::frame::{BvhBuild, PassId, RenderMode, TraceOptions};
use candela_engine::image::TraceFilm;
use candela_engine::material::{Diffuse, Material, ShadingFrequency, Surface};
use candela_engine::mesh::Mesh;
use candela_engine::sampling::chi2::sidak;
use candela_engine::sampling::warp::square_to_uniform_sphere;
use candela_engine::sampling::{hash_key, unit_float};
use candela_systems::trace::gpu::{GpuTracer, ProbeHit};
use candela_systems::trace::intersect::Ray;
use candela_systems::trace::scene::{TraceMesh, TraceScene};
use candela_tests::gpu::{on_every_adapter, use_gpu};
use candela_tests::{engine, frame_on, repo_root, scene};
use glam::{DVec3, Mat4, Vec2, Vec3};

/// Traces the first camera with `options` at `side` pixels on its longer side (aspect kept);
/// returns its film (mean and variance).
fn traced(e: &mut Engine, side: u32, options: TraceOptions) -> TraceFilm {
    let camera = e.cameras()[0];
    {
        let mut c = e.world_mut().get_mut::<Camera>(camera).unwrap();
        let scale = side as f32 / c.width.max(c.height) as f32;
        c.width = ((c.width as f32 * scale).round() as u32).max(8);
        c.height = ((c.height as f32 * scale).round() as u32).max(8);
    }
    e.world_mut().insert_resource(RenderMode { raster: false, trace: Some(options) });
    // On the engine's own backend: a GPU engine whose trace pass the plan sent to the CPU
    // would otherwise compare the CPU with itself.
    let backend = e.backend().kind();
    frame_on(e, backend, &[PassId::Trace]);
    e.world().get::<TraceFilm>(camera).unwrap().clone()
}

/// erfc(x) for x ≥ 0 (Numerical Recipes' Chebyshev fit, relative error < 1.2·10⁻⁷).
fn erfc(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.5 * x);
    let poly = -x * x - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98 + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    t * poly.exp()
}

/// The two-sided p-value of a standard normal z.
fn p_value(z: f64) -> f64 {
    erfc(z.abs() / std::f64::consts::SQRT_2)
}

/// Block means of 8×8 pixels per channel and the variance of each (from the films' variance of
/// the pixel means; pixels are independent).
fn blocks(film: &TraceFilm) -> Vec<(DVec3, DVec3)> {
    const B: u32 = 8;
    let (mean, variance) = (film.mean(), film.variance());
    let mut out = Vec::new();
    for by in 0..film.height.div_ceil(B) {
        for bx in 0..film.width.div_ceil(B) {
            let (mut m, mut v, mut n) = (DVec3::ZERO, DVec3::ZERO, 0.0);
            for y in by * B..((by + 1) * B).min(film.height) {
                for x in bx * B..((bx + 1) * B).min(film.width) {
                    m += mean.get(x, y).as_dvec3();
                    v += variance.get(x, y).as_dvec3();
                    n += 1.0;
                }
            }
            out.push((m / n, v / (n * n)));
        }
    }
    out
}

/// The z-test of two films' block means: the smallest p-value over blocks and channels, and
/// how many tests it is one of. Blocks with no variance on either side must agree exactly.
fn block_test(a: &TraceFilm, b: &TraceFilm) -> (f64, usize, String) {
    let (mut worst, mut tests, mut at) = (1.0f64, 0usize, String::new());
    for (i, ((ma, va), (mb, vb))) in blocks(a).into_iter().zip(blocks(b)).enumerate() {
        for c in 0..3 {
            let (d, var) = (ma[c] - mb[c], va[c] + vb[c]);
            let p = if var > 0.0 {
                p_value(d / var.sqrt())
            } else if d.abs() < 1e-6 {
                1.0
            } else {
                0.0
            };
            tests += 1;
            if p < worst {
                (worst, at) = (p, format!("block {i} channel {c}: {} vs {} (σ {})", ma[c], mb[c], var.sqrt()));
            }
        }
    }
    (worst, tests, at)
}

/// The image means and the standard deviation of their difference.
fn image_means(a: &TraceFilm, b: &TraceFilm) -> (DVec3, DVec3, DVec3) {
    let stats = |f: &TraceFilm| {
        let n = (f.width * f.height) as f64;
        let mean = f.mean().pixels().iter().map(|p| p.as_dvec3()).sum::<DVec3>() / n;
        let var = f.variance().pixels().iter().map(|p| p.as_dvec3()).sum::<DVec3>() / (n * n);
        (mean, var)
    };
    let ((ma, va), (mb, vb)) = (stats(a), stats(b));
    (ma, mb, (va + vb).max(DVec3::splat(0.0)).map(f64::sqrt))
}

fn equality_scenes() -> Vec<PathBuf> {
    let mut hard: Vec<PathBuf> = std::fs::read_dir(repo_root().join("scenes/hard"))
        .expect("scenes/hard exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    hard.sort();
    let mut scenes = vec![scene("cornell_box.ron"), scene("cornell_spheres.ron"), scene("furnace.ron")];
    scenes.extend(hard);
    scenes
}

#[test]
fn the_gpu_tracer_is_statistically_equal_to_the_cpu_tracer() {
    // 32 px on the long side × 64 spp per backend, independent seeds: 4096 paths per block.
    const SIDE: u32 = 32;
    let cpu_options = TraceOptions { spp: 64, seed: 1, ..TraceOptions::default() };
    let gpu_options = TraceOptions { seed: 2, ..cpu_options };
    let scenes = equality_scenes();
    let cpu: Vec<TraceFilm> = scenes.iter().map(|s| traced(&mut engine(s), SIDE, cpu_options)).collect();
    on_every_adapter("trace equality", |gpu| {
        for (path, cpu) in scenes.iter().zip(&cpu) {
            let name = path.file_name().unwrap().to_string_lossy();
            let mut e = engine(path);
            use_gpu(&mut e, gpu);
            let ours = traced(&mut e, SIDE, gpu_options);
            let (p, tests, at) = block_test(cpu, &ours);
            let (mc, mg, sigma) = image_means(cpu, &ours);
            println!(
                "  {name}: smallest block p {p:.2e} of {tests}; means cpu {mc:.5} gpu {mg:.5} (σ {:.1e})",
                sigma.max_element()
            );
            // α = 0.01 over the blocks and channels of a scene (Šidák).
            assert!(p >= sidak(0.01, tests), "{name} on {}: {at}, p = {p:.2e}", gpu.summary);
            let off = (mc - mg).abs() - 3.0 * sigma;
            assert!(off.max_element() <= 1e-9, "{name}: image means {mc} vs {mg}, σ {sigma}");
        }
    });
}

#[test]
fn the_gpu_cornell_box_mean_matches_mitsuba_within_half_a_percent() {
    // Mitsuba 3.9, path, unbounded depth, box filter, 16384 spp (as `trace.rs` for the CPU):
    // 64² × 256 spp is 10⁶ paths, a relative standard error of about 0.1%.
    let mitsuba = Vec3::new(0.244420, 0.141436, 0.060006);
    on_every_adapter("trace mitsuba", |gpu| {
        let mut e = engine(&scene("cornell_box.ron"));
        use_gpu(&mut e, gpu);
        let film = traced(&mut e, 64, TraceOptions { spp: 256, seed: 7, ..TraceOptions::default() });
        let mean = film.mean().mean();
        let relative = (mean - mitsuba) / mitsuba;
        println!("  mean {mean} vs Mitsuba {mitsuba}: {relative}");
        assert!(relative.abs().max_element() < 5e-3, "mean {mean} vs Mitsuba {mitsuba}: {relative}");
    });
}

#[test]
fn the_same_sample_streams_give_the_same_paths() {
    // Same seed on both backends: every random number is the same, so a pixel differs only
    // where float rounding sends a path another way (a roulette draw or a lobe choice right at
    // its threshold, an edge hit). Bound: 1e-3 relative per pixel for 95% of the pixels, per
    // sampler (Sobol and stratified exercise the GPU's twin of each stream).
    for sampler in [
        candela_engine::sampling::SamplerKind::Independent,
        candela_engine::sampling::SamplerKind::Stratified,
        candela_engine::sampling::SamplerKind::Sobol,
    ] {
        let options = TraceOptions { spp: 4, seed: 5, sampler, ..TraceOptions::default() };
        let cpu = traced(&mut engine(&scene("cornell_spheres.ron")), 32, options).mean();
        on_every_adapter("trace streams", |gpu| {
            let mut e = engine(&scene("cornell_spheres.ron"));
            use_gpu(&mut e, gpu);
            let ours = traced(&mut e, 32, options).mean();
            let close = cpu
                .pixels()
                .iter()
                .zip(ours.pixels())
                .filter(|(a, b)| (**a - **b).abs().max_element() <= 1e-3 * a.max_element().max(1e-3))
                .count();
            let share = close as f64 / cpu.pixels().len() as f64;
            println!("  {sampler:?}: {:.1}% of pixels agree within 1e-3", 100.0 * share);
            assert!(share >= 0.95, "{sampler:?}: only {:.1}% of pixels agree", 100.0 * share);
        });
    }
}

fn tracer_for(gpu: &Arc<candela_engine::backend::GpuContext>, scene: TraceScene) -> GpuTracer {
    let mut tracer = GpuTracer::new(gpu.clone()).expect("the trace pipelines build");
    tracer.upload(&Arc::new(scene), &mut Default::default()).expect("the scene uploads");
    tracer
}

fn diffuse() -> Material {
    Material::reflective(Surface::Diffuse(Diffuse { albedo: Vec3::splat(0.5) }), false, ShadingFrequency::Phong)
}

#[test]
fn rays_from_inside_a_closed_mesh_always_hit_on_the_gpu() {
    // #3's watertightness test on the GPU walk: 10⁵ rays from inside a closed icosphere, aimed
    // at every vertex and edge midpoint (where the GPU's tie rule decides) and at random.
    let mesh = candela_engine::mesh::sphere(Vec3::ZERO, 1.0, 4);
    let origin = Vec3::new(0.013, -0.021, 0.017);
    let mut targets: Vec<Vec3> = mesh.positions().to_vec();
    for t in mesh.triangles() {
        for k in 0..3 {
            targets.push(0.5 * (mesh.positions()[t[k] as usize] + mesh.positions()[t[(k + 1) % 3] as usize]));
        }
    }
    let random = 100_000 - targets.len().min(100_000);
    let rays: Vec<(Ray, f32)> = targets
        .iter()
        .map(|&p| p - origin)
        .chain((0..random as u64).map(|i| {
            square_to_uniform_sphere(Vec2::new(unit_float(hash_key(8, i, 0, 0)), unit_float(hash_key(8, i, 0, 1))))
        }))
        .map(|dir| (Ray { origin, dir }, f32::INFINITY))
        .collect();
    let trace_mesh = Arc::new(TraceMesh::new(&mesh, BvhBuild::Sah));
    on_every_adapter("trace watertight", |gpu| {
        let tracer = tracer_for(gpu, TraceScene::single_mesh(trace_mesh.clone(), Mat4::IDENTITY, diffuse()));
        let hits = tracer.probe(&rays).expect("the probe runs");
        let misses = hits.iter().filter(|h| h.closest.is_none() || !h.occluded).count();
        println!("  {misses} of {} rays escaped", rays.len());
        assert_eq!(misses, 0, "rays escaped a closed mesh on the GPU");
    });
}

#[test]
fn a_bvh_the_builder_capped_finds_the_cpus_hits() {
    // Nested quads shrinking by 5%: SAH peels one or two off per split, so the tree reaches
    // the depth cap (`bvh::MAX_DEPTH`) and is halved below it. Every ray finds the CPU's hit.
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for i in 0..3000 {
        let s = 0.95f32.powi(i);
        let base = positions.len() as u32;
        let z = -s;
        positions.extend([Vec3::new(0.5 * s, 0.5 * s, z), Vec3::new(s, 0.5 * s, z), Vec3::new(0.5 * s, s, z)]);
        triangles.push([base, base + 1, base + 2]);
    }
    let mesh = Mesh::new(positions, None, None, triangles).expect("a valid mesh");
    let trace_mesh = Arc::new(TraceMesh::new(&mesh, BvhBuild::Sah));
    let depth = trace_mesh.bvh.depth();
    assert!(depth >= 50, "the list is a hard case for SAH: depth {depth}");
    let scene = TraceScene::single_mesh(trace_mesh, Mat4::IDENTITY, diffuse());
    let rays: Vec<(Ray, f32)> = (0..20_000u64)
        .map(|i| {
            let r = |d| unit_float(hash_key(12, i, 0, d));
            let target = Vec3::new(0.5 + 0.5 * r(0), 0.5 + 0.5 * r(1), 0.0) * 0.95f32.powf(r(2) * 200.0);
            let origin = Vec3::new(0.0, 0.0, 1.0);
            (Ray { origin, dir: Vec3::new(target.x, target.y, -1.0) - origin }, f32::INFINITY)
        })
        .collect();
    let cpu: Vec<Option<u32>> = rays.iter().map(|(ray, t)| scene.intersect(ray, *t).map(|h| h.prim)).collect();
    assert!(cpu.iter().filter(|h| h.is_some()).count() > 1000);
    on_every_adapter("trace capped bvh", |gpu| {
        let tracer =
            tracer_for(gpu, TraceScene::single_mesh(scene.instances[0].mesh.clone(), Mat4::IDENTITY, diffuse()));
        let hits: Vec<ProbeHit> = tracer.probe(&rays).expect("the probe runs");
        let differ = cpu.iter().zip(&hits).filter(|(c, g)| **c != g.closest.map(|(_, _, prim)| prim)).count();
        println!("  {differ} of {} rays differ from the CPU", rays.len());
        assert_eq!(differ, 0);
    });
}

#[test]
fn whitted_is_a_clear_error_on_wgpu() {
    on_every_adapter("trace whitted", |gpu| {
        let mut e = engine(&scene("cornell_box.ron"));
        use_gpu(&mut e, gpu);
        let options = TraceOptions { spp: 1, integrator: Integrator::Whitted, ..TraceOptions::default() };
        e.world_mut().insert_resource(RenderMode { raster: false, trace: Some(options) });
        let report = e.run_frame();
        let message = report.errors.join("\n");
        assert!(message.contains("Whitted") && message.contains("--backend cpu"), "{message}");
    });
}
