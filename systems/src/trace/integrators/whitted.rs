//! Whitted-style recursive ray tracing (the notes' chapter): at every hit, emission plus direct
//! light from every light through a shadow ray; perfect mirrors and glass recurse (glass into
//! both the reflected and the refracted ray, weighted by Fresnel); everything else stops.
//!
//! RON: `reference: (spp: 4, max_depth: 8, integrator: Whitted)`. `max_depth` counts segments as
//! for the path integrator (Mitsuba's): 1 emitters seen directly, 2 direct light or one mirror
//! bounce, …; −1 means at most 16 recursions (two facing mirrors would recurse forever).

use candela_engine::material::Surface;
use candela_engine::material::fresnel::fresnel_dielectric;
use candela_engine::sampling::PixelSampler;
use glam::Vec3;

use super::{TraceOptions, emitted, shading_frame, shadow_ray, spawn};
use crate::trace::footprint::FootprintModel;
use crate::trace::intersect::Ray;
use crate::trace::scene::TraceScene;

const UNBOUNDED_DEPTH: u32 = 16;

/// Radiance along `ray`, which follows `depth` earlier segments (0 for a camera ray).
pub fn radiance(
    scene: &TraceScene,
    ray: Ray,
    sampler: &mut PixelSampler,
    options: &TraceOptions,
    footprint: &FootprintModel,
    depth: u32,
) -> Vec3 {
    let Some(hit) = scene.intersect(&ray, f32::INFINITY) else {
        return scene.lights.environment_radiance(ray.dir).unwrap_or(Vec3::ZERO);
    };
    let mut si = scene.interaction(&ray, &hit);
    let material = scene.material_at(&mut si, footprint);
    let material = &*material;
    let wo = -ray.dir.normalize();
    let mut l = emitted(&si, material, wo);
    let Some((frame, ng)) = shading_frame(&si, material, wo) else { return l };
    let wo_local = frame.to_local(wo);
    // The ray that reached this hit is segment depth + 1; a shadow ray or a recursion adds one.
    if !options.allows(depth + 2) || depth >= UNBOUNDED_DEPTH {
        return l;
    }
    match material.surface {
        Surface::Dielectric(d) if d.is_specular() => {
            let (f, cos_t, eta) = fresnel_dielectric(wo_local.z, d.ior);
            let reflected = frame.to_world(glam::Vec3::new(-wo_local.x, -wo_local.y, wo_local.z));
            l += f * radiance(scene, spawn(&si, reflected), sampler, options, footprint, depth + 1);
            if f < 1.0 {
                let s = 1.0 / eta;
                let refracted = frame.to_world(Vec3::new(-wo_local.x * s, -wo_local.y * s, cos_t));
                l += (1.0 - f)
                    * s
                    * s
                    * d.tint
                    * radiance(scene, spawn(&si, refracted), sampler, options, footprint, depth + 1);
            }
        }
        Surface::Conductor(c) if c.ggx.is_smooth() => {
            if let Some(bs) = material.surface.sample_local(wo_local, 0.5, glam::Vec2::splat(0.5)) {
                l += bs.weight
                    * radiance(scene, spawn(&si, frame.to_world(bs.wi)), sampler, options, footprint, depth + 1);
            }
        }
        _ => {
            for index in 0..scene.lights.lights.len() {
                let Some(ls) = scene.lights.sample_light_without_mis(index, si.p, sampler.next_2d()) else { continue };
                let wi_local = frame.to_local(ls.wi);
                let f = material.surface.eval_local(wo_local, wi_local) * wi_local.z.abs();
                if f == Vec3::ZERO || ls.wi.dot(ng) * wi_local.z <= 0.0 {
                    continue;
                }
                let (shadow, t_max) = shadow_ray(&si, ls.wi, ls.distance);
                if !scene.occluded(&shadow, t_max) {
                    l += f * scene.light_radiance(&ls) / ls.pdf;
                }
            }
        }
    }
    l
}
