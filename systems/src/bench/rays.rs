//! `candela bench rays`: ray throughput of the tracer's BVH and intersection, in the workload
//! Embree is measured with on this machine.
//!
//! Camera as `bench raster`. Primary rays through pixel centres (closest hit); from each primary
//! hit — geometric normal flipped to face the viewer, origin offset by 10⁻⁵·diagonal along it —
//! one cosine-distributed incoherent ray (closest hit) and one shadow ray (any hit) towards a
//! point light at centre + normalize(−0.6, 1, 0.5)·diagonal, with t_max = distance·(1 − 10⁻⁴).
//! Each set of rays is generated first and timed alone.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use candela_engine::material::{Material, ShadingFrequency, Surface};
use candela_engine::math::ShadingFrame;
use candela_engine::mesh::load_mesh_file;
use candela_engine::sampling::warp::square_to_cosine_hemisphere;
use candela_engine::sampling::{hash_key, unit_float};
use glam::{Mat4, Vec2, Vec3};
use rayon::prelude::*;

use super::bench_camera;
use super::ray_export::export_rays;
use crate::trace::bvh::BvhBuild;
use crate::trace::extract::{Hit, TraceMesh, TraceScene};
use crate::trace::intersect::Ray;

#[derive(Clone, Debug)]
pub struct RaysBench {
    pub mesh: PathBuf,
    pub res: u32,
    pub threads: usize,
    /// Where to write the mesh and the three ray sets for other tracers (see `ray_export`).
    pub export: Option<PathBuf>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct RaysBenchResult {
    pub mesh: String,
    pub triangles: usize,
    pub threads: usize,
    pub build_ms: f64,
    pub primary_mrays: f64,
    pub incoherent_mrays: f64,
    pub shadow_mrays: f64,
    pub primary_hit_pct: f64,
    pub incoherent_hit_pct: f64,
    pub shadow_occluded_pct: f64,
}

pub fn run_rays_bench(config: &RaysBench) -> Result<RaysBenchResult, String> {
    let mesh = load_mesh_file(&config.mesh).map_err(|e| e.to_string())?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(config.threads).build().map_err(|e| e.to_string())?;
    pool.install(|| run(config, &mesh))
}

fn run(config: &RaysBench, mesh: &candela_engine::mesh::Mesh) -> Result<RaysBenchResult, String> {
    let bounds = mesh.aabb();
    let diagonal = bounds.diagonal();
    let start = Instant::now();
    let trace_mesh = Arc::new(TraceMesh::new(mesh, BvhBuild::Sah));
    let build_ms = start.elapsed().as_secs_f64() * 1e3;
    let material = Material::reflective(Surface::Black, true, ShadingFrequency::Phong);
    let scene = TraceScene::single_mesh(trace_mesh, Mat4::IDENTITY, material);

    let fov = 40f32.to_radians();
    let (placement, _, _) = bench_camera(&bounds, fov);
    let (right, up, forward) =
        (placement.rotation * Vec3::X, placement.rotation * Vec3::Y, placement.rotation * Vec3::NEG_Z);
    let tan = (0.5 * fov).tan();
    let res = config.res as usize;
    let primary: Vec<Ray> = (0..res * res)
        .map(|i| {
            let (x, y) = ((i % res) as f32 + 0.5, (i / res) as f32 + 0.5);
            let sx = (2.0 * x / res as f32 - 1.0) * tan;
            let sy = -(2.0 * y / res as f32 - 1.0) * tan;
            Ray { origin: placement.translation, dir: (sx * right + sy * up + forward).normalize() }
        })
        .collect();
    let (primary_hits, primary_s): (Vec<Option<Hit>>, f64) =
        timed(|| primary.par_iter().map(|r| scene.intersect(r, f32::INFINITY)).collect());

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
    let (incoherent_hits, incoherent_s): (Vec<bool>, f64) =
        timed(|| incoherent.par_iter().map(|r| scene.intersect(r, f32::INFINITY).is_some()).collect());
    let (shadow_hits, shadow_s): (Vec<bool>, f64) =
        timed(|| shadow.par_iter().map(|(r, t)| scene.occluded(r, *t)).collect());

    let pct = |hits: &[bool]| 100.0 * hits.iter().filter(|&&h| h).count() as f64 / hits.len().max(1) as f64;
    let primary_hit_flags: Vec<bool> = primary_hits.iter().map(Option::is_some).collect();
    let mrays = |n: usize, s: f64| n as f64 / s / 1e6;
    Ok(RaysBenchResult {
        mesh: super::display_name(&config.mesh),
        triangles: mesh.triangles().len(),
        threads: rayon::current_num_threads(),
        build_ms,
        primary_mrays: mrays(primary.len(), primary_s),
        incoherent_mrays: mrays(incoherent.len(), incoherent_s),
        shadow_mrays: mrays(shadow.len(), shadow_s),
        primary_hit_pct: pct(&primary_hit_flags),
        incoherent_hit_pct: pct(&incoherent_hits),
        shadow_occluded_pct: pct(&shadow_hits),
    })
}

/// Runs `f` and returns its result with the seconds it took.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64) {
    let start = Instant::now();
    let out = f();
    (out, start.elapsed().as_secs_f64())
}
