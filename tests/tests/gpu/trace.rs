//! The path tracer on wgpu against the CPU's (#18), on every adapter: statistically equal
//! frames (a z-test on 8×8 block means from both variance images, independent seeds) on the
//! Cornell boxes, the furnace and every `scenes/hard/` scene; the Cornell box mean against
//! Mitsuba; the same sample streams giving the same paths; watertight ray queries; and a BVH
//! the builder had to cap still found exactly.

use std::path::PathBuf;
use std::sync::Arc;

use candela_engine::Engine;
use candela_engine::components::{Camera, Integrator};
use candela_engine::frame::{BvhBuild, RenderMode, TraceOptions};
use candela_engine::image::TraceFilm;
use candela_engine::material::{Diffuse, Material, ShadingFrequency, Surface};
use candela_engine::mesh::Mesh;
use candela_engine::sampling::warp::square_to_uniform_sphere;
use candela_engine::sampling::{hash_key, unit_float};
use candela_systems::trace::gpu::{GpuTracer, ProbeHit};
use candela_systems::trace::intersect::Ray;
use candela_systems::trace::scene::{TraceMesh, TraceScene};
use candela_tests::gpu::{on_every_adapter, use_gpu};
use candela_tests::stats::{self, FilmStats, SceneComparison, Verdict};
use candela_tests::{On, closed_form, engine, repo_root, scene};
use glam::{Mat4, Vec2, Vec3};

/// Traces the first camera on `on` with `options` at `side` pixels on its longer side (aspect
/// kept); returns its film (mean and variance).
fn traced(on: &On, e: &mut Engine, side: u32, options: TraceOptions) -> TraceFilm {
    let camera = e.cameras()[0];
    let c = e.world().get::<Camera>(camera).unwrap();
    let scale = side as f32 / c.width.max(c.height) as f32;
    let size = |n: u32| ((n as f32 * scale).round() as u32).max(8);
    let (width, height) = (size(c.width), size(c.height));
    on.trace(e, width, height, options)
}

fn equality_scenes() -> Vec<PathBuf> {
    let mut hard: Vec<PathBuf> = std::fs::read_dir(repo_root().join("scenes/hard"))
        .expect("scenes/hard exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    hard.sort();
    let mut scenes = vec![
        scene("cornell_box.ron"),
        scene("cornell_spheres.ron"),
        scene("furnace.ron"),
        scene("textured.ron"),
        scene("materials_textured.ron"),
        scene("env_spheres.ron"),
    ];
    scenes.extend(hard);
    scenes
}

/// The GPU tracer against the CPU's on every scene of `equality_scenes`, independent seeds:
/// one family per adapter (`candela_tests::stats`: blocks, image means and Stouffer's Z, α =
/// 0.01 over the whole run). The negative control, in the same run at the same α: the GPU's
/// films with their means scaled by 0.98 must be rejected; the smallest bias the run detects
/// is printed (measured: see `docs/testing.md`).
#[test]
fn the_gpu_tracer_is_statistically_equal_to_the_cpu_tracer() {
    // 32 px on the long side × 64 spp per backend: 4096 paths per 8×8 block. Every film has its
    // own seed, so the renders are independent (two scenes that are the same picture at two
    // scales would otherwise give the same z twice).
    const SIDE: u32 = 32;
    let options = |seed: u64| TraceOptions { spp: 64, seed, ..TraceOptions::default() };
    let scenes = equality_scenes();
    let cpu: Vec<FilmStats> = scenes
        .iter()
        .enumerate()
        .map(|(i, s)| FilmStats::of(&traced(&On::Cpu, &mut engine(s), SIDE, options(2 * i as u64 + 1))))
        .collect();
    on_every_adapter("trace equality", |gpu| {
        let pairs: Vec<(String, FilmStats, FilmStats)> = scenes
            .iter()
            .zip(&cpu)
            .enumerate()
            .map(|(i, (path, cpu))| {
                let on = On::Wgpu(gpu);
                let ours = traced(&on, &mut on.place(engine(path)), SIDE, options(2 * i as u64 + 2));
                (path.file_name().unwrap().to_string_lossy().into_owned(), cpu.clone(), FilmStats::of(&ours))
            })
            .collect();
        let compare = |k: f64| -> Vec<SceneComparison> {
            pairs.iter().map(|(name, a, b)| SceneComparison::new(name, a, &b.scaled(k))).collect()
        };
        let comparisons = compare(1.0);
        for c in &comparisons {
            let worst = c.block_z.iter().fold(0.0f64, |m, z| m.max(z.abs()));
            println!(
                "  {}: {} blocks × channels, largest |z| {worst:.2}; image-mean z {:.2?}",
                c.name,
                c.block_z.len(),
                c.mean_z
            );
        }
        let verdict = Verdict::of(&comparisons);
        println!(
            "  {} block tests, smallest p {:.2e}; smallest image-mean p {:.2e}; Stouffer's Z per channel {:.2?}",
            verdict.blocks, verdict.smallest_block_p, verdict.smallest_mean_p, verdict.stouffer_z
        );
        assert!(verdict.rejected.is_none(), "on {}: {:?}", gpu.summary, verdict.rejected);
        // The control must fall to the statistics, not only to the constant regions.
        let control = Verdict::of(&compare(0.98));
        assert!(control.rejected_statistically.is_some(), "a 2% bias passed on {}: {control:?}", gpu.summary);
        println!("  control (mean × 0.98) rejected: {}", control.rejected_statistically.unwrap());
        // Power against a uniform scale: over the whole run (the furnaces' near-noiseless
        // regions dominate), and on the Cornell box alone (noise everywhere).
        println!(
            "  smallest bias detected: {:.3}% over every scene, {:.2}% on the Cornell box alone",
            100.0 * stats::smallest_detected_bias(&pairs),
            100.0 * stats::smallest_detected_bias(&pairs[..1])
        );
    });
}

/// The Cornell box's and the sphere scene's image means on the GPU against Mitsuba 3.9's
/// (`stats::MITSUBA_*`, as `trace.rs` holds the CPU's): a z-test per channel with both standard
/// errors (`stats::mean_matches`, α = 0.01 over both scenes' channels). 64² × 256 spp is 10⁶ paths, a
/// relative standard error of 0.2–0.3% per channel. The negative control: the same mean biased
/// by 1% is rejected.
#[test]
fn the_gpu_cornell_scenes_means_match_mitsuba() {
    on_every_adapter("trace mitsuba", |gpu| {
        for (name, mitsuba) in stats::MITSUBA_SCENES {
            let on = On::Wgpu(gpu);
            let film = traced(
                &on,
                &mut on.place(engine(&scene(name))),
                64,
                TraceOptions { spp: 256, seed: 7, ..TraceOptions::default() },
            );
            let what = format!("{name} on {}", gpu.summary);
            println!(
                "  {}",
                stats::assert_mean_matches_with_control(&what, &film, mitsuba, stats::MITSUBA_SCENES.len())
            );
        }
    });
}

#[test]
fn the_same_sample_streams_give_the_same_paths() {
    // Same seed on both backends: every random number is the same, so a pixel differs only
    // where float rounding sends a path another way (a roulette draw or a lobe choice right at
    // its threshold, an edge hit). Bound: 1e-3 relative per pixel for 99% of the pixels, per
    // sampler (Sobol and stratified exercise the GPU's twin of each stream). Measured: 100%
    // for every sampler on lavapipe and llvmpipe (Mesa 22.3.6); one pixel of the 1024 taking
    // another path leaves 99.9%.
    for sampler in [
        candela_engine::sampling::SamplerKind::Independent,
        candela_engine::sampling::SamplerKind::Stratified,
        candela_engine::sampling::SamplerKind::Sobol,
    ] {
        let options = TraceOptions { spp: 4, seed: 5, sampler, ..TraceOptions::default() };
        let cpu = traced(&On::Cpu, &mut engine(&scene("cornell_spheres.ron")), 32, options).mean();
        on_every_adapter("trace streams", |gpu| {
            let on = On::Wgpu(gpu);
            let ours = traced(&on, &mut on.place(engine(&scene("cornell_spheres.ron"))), 32, options).mean();
            let close = cpu
                .pixels()
                .iter()
                .zip(ours.pixels())
                .filter(|(a, b)| (**a - **b).abs().max_element() <= 1e-3 * a.max_element().max(1e-3))
                .count();
            let share = close as f64 / cpu.pixels().len() as f64;
            println!("  {sampler:?}: {:.1}% of pixels agree within 1e-3", 100.0 * share);
            // ≥ 99%: measured 100% (see above); one pixel in 100 may take another path.
            assert!(share >= 0.99, "{sampler:?}: only {:.1}% of pixels agree", 100.0 * share);
        });
    }
}

fn tracer_for(gpu: &Arc<candela_engine::backend::GpuContext>, scene: TraceScene) -> GpuTracer {
    let mut tracer = GpuTracer::new(gpu.clone()).expect("the trace pipelines build");
    tracer
        .upload(&Arc::new(scene), (&mut Default::default(), &Default::default()), &mut Default::default())
        .expect("the scene uploads");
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

/// The GPU tracer against the closed forms the CPU's meets (`trace.rs`): the emitting shell at
/// every finite `max_depth` 1…6 and `direct` gathers 1 − 2^−d (4σ of the image mean from its
/// own variance image; the depths without roulette are noiseless, hence exact), and an emitter
/// seen through k = 1…3 mirrors at 45° has F(45°)^k · L, one segment fewer shows nothing (7e-6
/// relative: f32 Fresnel on the GPU, a few ulps a bounce; measured ≤ 2.4e-6 on both adapters).
#[test]
fn the_gpu_tracer_meets_the_shell_and_mirror_closed_forms() {
    on_every_adapter("trace closed forms", |gpu| {
        // 64 spp: the GPU waits for every sample's dispatch, so samples are its cost here.
        closed_form::shell_gives_its_closed_form_at_every_depth(&On::Wgpu(gpu), 64);
        closed_form::periscope_gives_fresnel_to_the_k(&On::Wgpu(gpu), &[Integrator::Path], 7e-6);
    });
}
