//! `candela bench rays`: ray throughput of the tracer's BVH and intersection, in the workload
//! Embree is measured with on this machine.
//!
//! Camera as `bench raster`. Primary rays through pixel centres (closest hit); from each primary
//! hit — geometric normal flipped to face the viewer, origin offset by 10⁻⁵·diagonal along it —
//! one cosine-distributed incoherent ray (closest hit) and one shadow ray (any hit) towards a
//! point light at centre + normalize(−0.6, 1, 0.5)·diagonal, with t_max = distance·(1 − 10⁻⁴).
//! Each set of rays is generated first and timed alone; with `runs` > 1 the build and each set
//! are timed that many times and the fastest is reported (on a shared machine other work only
//! ever adds time, so the fastest run is the least disturbed one).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use candela_engine::frame::BvhBuild;
use candela_engine::material::{Material, ShadingFrequency, Surface};
use candela_engine::math::ShadingFrame;
use candela_engine::mesh::load_mesh_file;
use candela_engine::sampling::warp::square_to_cosine_hemisphere;
use candela_engine::sampling::{hash_key, unit_float};
use glam::{Mat4, Vec2, Vec3};
use rayon::prelude::*;

use super::bench_camera;
use super::ray_export::export_rays;
use crate::error::Error;
use crate::trace::intersect::Ray;
use crate::trace::scene::{Hit, TraceMesh, TraceScene};

#[derive(Clone, Debug)]
pub struct RaysBench {
    pub mesh: PathBuf,
    pub res: u32,
    pub threads: usize,
    /// Timed runs of the build and of each ray set; the fastest counts.
    pub runs: usize,
    /// Where to write the mesh and the three ray sets for other tracers (see `ray_export`).
    pub export: Option<PathBuf>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct RaysBenchResult {
    pub mesh: String,
    pub triangles: usize,
    pub threads: usize,
    /// Timed runs per figure (the fastest is reported).
    pub runs: usize,
    pub build_ms: f64,
    pub primary_mrays: f64,
    pub incoherent_mrays: f64,
    pub shadow_mrays: f64,
    pub primary_hit_pct: f64,
    pub incoherent_hit_pct: f64,
    pub shadow_occluded_pct: f64,
}

pub fn run_rays_bench(config: &RaysBench) -> Result<RaysBenchResult, Error> {
    let mesh = load_mesh_file(&config.mesh)?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(config.threads).build()?;
    pool.install(|| run(config, &mesh))
}

fn run(config: &RaysBench, mesh: &candela_engine::mesh::Mesh) -> Result<RaysBenchResult, Error> {
    let bounds = mesh.aabb();
    let diagonal = bounds.diagonal();
    let (trace_mesh, build_s) = fastest_of(config.runs, || TraceMesh::new(mesh, BvhBuild::Sah));
    let trace_mesh = Arc::new(trace_mesh);
    let material = Material::reflective(Surface::Black, true, ShadingFrequency::Phong);
    let scene = TraceScene::single_mesh(trace_mesh, Mat4::IDENTITY, material);

    let fov = 40f32.to_radians();
    let placement = bench_camera(&bounds, fov).placement;
    let (right, up, forward) =
        (placement.rotation * Vec3::X, placement.rotation * Vec3::Y, placement.rotation * Vec3::NEG_Z);
    let tan = (0.5 * fov).tan();
    let res = config.res as usize;
    let primary: Vec<Ray> = (0..res * res)
        .map(|i| {
            let (x, y) = ((i % res) as f32 + 0.5, (i / res) as f32 + 0.5);
            let sx = (2.0 * x / res as f32 - 1.0) * tan;
            let sy = -(2.0 * y / res as f32 - 1.0) * tan;
            Ray { origin: placement.translation.as_vec3(), dir: (sx * right + sy * up + forward).normalize() }
        })
        .collect();
    let (primary_hits, primary_s): (Vec<Option<Hit>>, f64) =
        fastest_of(config.runs, || primary.par_iter().map(|r| scene.intersect(r, f32::INFINITY)).collect());

    // Secondary rays from every primary hit (not timed).
    let light = bounds.center() + Vec3::new(-0.6, 1.0, 0.5).normalize() * diagonal;
    let mut incoherent = Vec::new();
    let mut shadow = Vec::new();
    for (i, (ray, hit)) in primary.iter().zip(&primary_hits).enumerate() {
        let Some(hit) = hit else { continue };
        let si = scene.interaction(ray, hit);
        let n = if si.ng.dot(ray.dir) > 0.0 { -si.ng } else { si.ng };
        let origin = ray.origin + hit.t * ray.dir + n * (1e-5 * diagonal);
        let u = Vec2::new(unit_float(hash_key(0, i as u64, 0, 0)), unit_float(hash_key(0, i as u64, 0, 1)));
        incoherent.push(Ray { origin, dir: ShadingFrame::from_normal(n).to_world(square_to_cosine_hemisphere(u)) });
        let to_light = light - origin;
        let distance = to_light.length();
        shadow.push((Ray { origin, dir: to_light / distance }, distance * (1.0 - 1e-4)));
    }
    if let Some(dir) = &config.export {
        let closest = |rays: &[Ray]| rays.iter().map(|r| (*r, f32::INFINITY)).collect::<Vec<_>>();
        let sets = [("primary", &closest(&primary)[..]), ("incoherent", &closest(&incoherent)), ("shadow", &shadow)];
        export_rays(dir, mesh, &sets)?;
    }
    let (incoherent_hits, incoherent_s): (Vec<bool>, f64) = fastest_of(config.runs, || {
        incoherent.par_iter().map(|r| scene.intersect(r, f32::INFINITY).is_some()).collect()
    });
    let (shadow_hits, shadow_s): (Vec<bool>, f64) =
        fastest_of(config.runs, || shadow.par_iter().map(|(r, t)| scene.occluded(r, *t)).collect());

    let pct = |hits: &[bool]| 100.0 * hits.iter().filter(|&&h| h).count() as f64 / hits.len().max(1) as f64;
    let primary_hit_flags: Vec<bool> = primary_hits.iter().map(Option::is_some).collect();
    let mrays = |n: usize, s: f64| n as f64 / s / 1e6;
    Ok(RaysBenchResult {
        mesh: super::display_name(&config.mesh),
        triangles: mesh.triangles().len(),
        threads: rayon::current_num_threads(),
        runs: config.runs.max(1),
        build_ms: build_s * 1e3,
        primary_mrays: mrays(primary.len(), primary_s),
        incoherent_mrays: mrays(incoherent.len(), incoherent_s),
        shadow_mrays: mrays(shadow.len(), shadow_s),
        primary_hit_pct: pct(&primary_hit_flags),
        incoherent_hit_pct: pct(&incoherent_hits),
        shadow_occluded_pct: pct(&shadow_hits),
    })
}

/// Runs `f` `runs` times (at least once) and returns the last run's result with the fewest
/// seconds a run took (every run computes the same result).
fn fastest_of<T>(runs: usize, f: impl Fn() -> T) -> (T, f64) {
    let start = Instant::now();
    let mut result = f();
    let mut fastest = start.elapsed().as_secs_f64();
    for _ in 1..runs {
        let start = Instant::now();
        result = f();
        fastest = fastest.min(start.elapsed().as_secs_f64());
    }
    (result, fastest)
}

#[cfg(test)]
mod tests {
    use std::cell::Cell;

    use candela_engine::mesh::Mesh;

    use super::*;

    #[test]
    fn fastest_of_runs_the_work_as_often_as_asked_and_keeps_the_last_result() {
        for (runs, calls) in [(0, 1), (1, 1), (4, 4)] {
            let count = Cell::new(0);
            let (last, seconds) = fastest_of(runs, || {
                count.set(count.get() + 1);
                count.get()
            });
            assert_eq!((count.get(), last), (calls, calls), "{runs} runs");
            assert!(seconds.is_finite() && seconds >= 0.0);
        }
    }

    #[test]
    fn repeated_runs_trace_the_same_rays_with_the_same_results() {
        // A tetrahedron seen from the bench camera: some rays hit, some miss.
        let mesh = Mesh::new(
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z],
            None,
            None,
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
        .unwrap();
        let config =
            |runs| RaysBench { mesh: PathBuf::from("tetrahedron.ply"), res: 16, threads: 1, runs, export: None };
        let (once, thrice) = (run(&config(1), &mesh).unwrap(), run(&config(3), &mesh).unwrap());
        assert!(once.primary_hit_pct > 0.0 && once.primary_hit_pct < 100.0, "{}", once.primary_hit_pct);
        let percentages = |r: &RaysBenchResult| [r.primary_hit_pct, r.incoherent_hit_pct, r.shadow_occluded_pct];
        assert_eq!(percentages(&once), percentages(&thrice));
        assert_eq!((once.runs, thrice.runs), (1, 3));
        for r in [&once, &thrice] {
            assert!([r.build_ms, r.primary_mrays, r.incoherent_mrays, r.shadow_mrays].iter().all(|v| v.is_finite()));
        }
    }
}
