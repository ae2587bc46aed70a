//! Light transport estimators: `path` (unidirectional, next-event estimation, MIS with the
//! power heuristic, Russian roulette), `whitted` (the notes' recursive ray tracing) and `direct`
//! (direct lighting only: the path integrator at max_depth 2, the raster pass's counterpart).

mod path;
mod whitted;

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::material::Material;
use candela_engine::math::ShadingFrame;
use candela_engine::sampling::PixelSampler;
use glam::Vec3;

use super::footprint::FootprintModel;
use super::intersect::{Ray, offset_origin};
use super::scene::{Interaction, TraceScene};

/// Radiance arriving along a camera ray.
pub fn radiance(
    scene: &TraceScene,
    ray: Ray,
    sampler: &mut PixelSampler,
    options: &TraceOptions,
    footprint: &FootprintModel,
) -> Vec3 {
    let l = match options.integrator {
        Integrator::Path => path::radiance(scene, ray, sampler, options, footprint),
        Integrator::Direct => {
            let direct = TraceOptions {
                max_depth: if options.max_depth < 0 { 2 } else { options.max_depth.min(2) },
                ..*options
            };
            path::radiance(scene, ray, sampler, &direct, footprint)
        }
        Integrator::Whitted => whitted::radiance(scene, ray, sampler, options, footprint, 0),
    };
    // A sample that went numerically wrong counts as zero rather than poisoning the pixel's
    // mean forever (the furnace and analytic tests would show the bias if it happened often).
    if l.is_finite() { l } else { Vec3::ZERO }
}

/// The shading frame at a hit as seen from direction `wo` (world, pointing away from the
/// surface), and the geometric normal on the frame's side (flipped with it for the back of a
/// two-sided surface). `None` at the back of a one-sided, opaque surface: it neither reflects
/// nor emits there.
fn shading_frame(si: &Interaction, material: &Material, wo: Vec3) -> Option<(ShadingFrame, Vec3)> {
    let front = wo.dot(si.ng) > 0.0;
    if material.surface.transmits() || front {
        return Some((ShadingFrame::from_normal(si.ns), si.ng));
    }
    material.two_sided.then(|| (ShadingFrame::from_normal(-si.ns), -si.ng))
}

/// Emitted radiance towards wo.
fn emitted(si: &Interaction, material: &Material, wo: Vec3) -> Vec3 {
    if material.is_emissive() && (material.two_sided || wo.dot(si.ng) > 0.0) { material.emission } else { Vec3::ZERO }
}

/// A ray leaving the surface in direction w, its origin moved off the surface by the error bound.
fn spawn(si: &Interaction, w: Vec3) -> Ray {
    Ray { origin: offset_origin(si.p, si.p_error, si.ng, w), dir: w }
}

/// A shadow ray towards a light at `distance` along `wi` (∞: unbounded); returns the ray and its
/// t_max. Finite targets stop just short (pbrt's ShadowEpsilon, 10⁻⁴ of the segment).
fn shadow_ray(si: &Interaction, wi: Vec3, distance: f32) -> (Ray, f32) {
    let origin = offset_origin(si.p, si.p_error, si.ng, wi);
    if distance.is_finite() {
        let target = si.p + wi * distance;
        (Ray { origin, dir: target - origin }, 1.0 - 1e-4)
    } else {
        (Ray { origin, dir: wi }, f32::INFINITY)
    }
}

/// The power heuristic (β = 2) for the technique with density `a` against one with `b`.
fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 == 0.0 {
        0.0
    } else if a2.is_infinite() {
        1.0
    } else {
        a2 / (a2 + b2)
    }
}
