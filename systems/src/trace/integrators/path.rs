//! Unidirectional path tracing with next-event estimation and multiple importance sampling.
//!
//! | option | meaning |
//! |---|---|
//! | `max_depth` | −1 unbounded, 1 emitters seen directly, 2 direct lighting, … (Mitsuba's) |
//! | `rr_depth` | Russian roulette from this depth (default 5) |
//!
//! RON: `reference: (spp: 256, max_depth: -1, integrator: Path)`.

use candela_engine::sampling::PixelSampler;
use glam::Vec3;

use super::{TraceOptions, emitted, power_heuristic, shading_frame, shadow_ray, spawn};
use crate::trace::footprint::FootprintModel;
use crate::trace::intersect::Ray;
use crate::trace::scene::TraceScene;

pub fn radiance(
    scene: &TraceScene,
    mut ray: Ray,
    sampler: &mut PixelSampler,
    options: &TraceOptions,
    footprint: &FootprintModel,
) -> Vec3 {
    let mut l = Vec3::ZERO;
    let mut beta = Vec3::ONE;
    // Density of the BSDF sample that produced `ray` (for MIS when it hits an emitter), and
    // whether it was a delta lobe (then emission counts fully: no light sample could find it).
    let mut prev_pdf = 0.0f32;
    let mut prev_delta = true;
    let mut prev_p = ray.origin;
    // Product of η² over refractions, so roulette sees radiance scale, not just throughput.
    let mut eta_scale = 1.0f32;
    let mut segments = 1u32;
    loop {
        let Some(hit) = scene.intersect(&ray, f32::INFINITY) else {
            if let Some(env) = scene.lights.environment_radiance(ray.dir) {
                let w = if prev_delta { 1.0 } else { power_heuristic(prev_pdf, scene.lights.pdf_environment(ray.dir)) };
                l += beta * env * w;
            }
            break;
        };
        let mut si = scene.interaction(&ray, &hit);
        let material = scene.material_at(&mut si, footprint);
        let material = &*material;
        let wo = -ray.dir.normalize();

        let le = emitted(&si, material, wo);
        if le != Vec3::ZERO {
            let w = if prev_delta {
                1.0
            } else {
                power_heuristic(prev_pdf, scene.lights.pdf_emitter(hit.instance, hit.prim, prev_p, si.p, si.ng))
            };
            l += beta * le * w;
        }
        if !options.allows(segments + 1) {
            break;
        }
        let Some((frame, ng)) = shading_frame(&si, material, wo) else { break };
        let wo_local = frame.to_local(wo);
        let surface = &material.surface;

        // Next-event estimation: one light sample, weighted against BSDF sampling.
        if !surface.is_delta()
            && let Some(ls) = scene.lights.sample(si.p, sampler.next_1d(), sampler.next_2d())
        {
            let wi_local = frame.to_local(ls.wi);
            let f = surface.eval_local(wo_local, wi_local) * wi_local.z.abs();
            // The geometric normal must agree that wi leaves on the side the BSDF says.
            if f != Vec3::ZERO && ls.wi.dot(ng) * wi_local.z > 0.0 {
                let (shadow, t_max) = shadow_ray(&si, ls.wi, ls.distance);
                if !scene.occluded(&shadow, t_max) {
                    let w = if ls.delta { 1.0 } else { power_heuristic(ls.pdf, surface.pdf_local(wo_local, wi_local)) };
                    l += beta * f * scene.light_radiance(&ls) * (w / ls.pdf);
                }
            }
        }

        let Some(bs) = surface.sample_local(wo_local, sampler.next_1d(), sampler.next_2d()) else { break };
        let wi = frame.to_world(bs.wi);
        if wi.dot(ng) * bs.wi.z <= 0.0 {
            break; // Shading and geometric normals disagree: the light leak is refused.
        }
        beta *= bs.weight;
        if beta == Vec3::ZERO {
            break;
        }
        if bs.eta != 1.0 {
            eta_scale *= bs.eta * bs.eta;
        }
        prev_pdf = bs.pdf;
        prev_delta = bs.delta;
        prev_p = si.p;
        ray = spawn(&si, wi);
        segments += 1;

        // Russian roulette (Mitsuba 3's rule): survive with q = min(max(β)·η², 0.95).
        if segments > options.rr_depth {
            let q = (beta.max_element() * eta_scale).min(0.95);
            if sampler.next_1d() >= q {
                break;
            }
            beta /= q;
        }
    }
    l
}
