//! Texture footprints for the tracer: how much of a surface one pixel's sample stands for, as
//! uv derivatives per pixel step.
//!
//! We use pbrt-v4's *camera-approximated* differentials (`Camera::Approximate_dp_dxy`) at every
//! hit, camera rays and bounces alike: the rays through the film positions one pixel right and
//! one pixel down of the point's own projection are met with the surface's tangent plane. For a
//! camera ray's first hit that is the exact ray differential; after a bounce it is the footprint
//! the point would have if the camera saw it, which ignores the spreading (or focusing) by the
//! surfaces between — pbrt-v4 chose it over tracked differentials because it needs no state on the
//! path and, unlike ray cones, no curvature; we follow it for the same reasons, and because its
//! estimate never collapses to a point at a grazing bounce. Points behind a pinhole use the
//! film centre's differentials.
//!
//! The footprint is scaled by max(1/8, 1/√spp), as pbrt-v4 does: a pixel's spp samples already
//! average over the pixel, so each sample's filter shrinks with their number and the traced
//! image converges to the pixel integral of point lookups rather than being blurred twice.

use candela_engine::material::SurfaceUv;
use glam::{Vec2, Vec3};

use super::camera::TraceCamera;
use super::scene::{Interaction, TraceScene};

/// The footprint model of one traced view.
#[derive(Clone, Copy, Debug)]
pub struct FootprintModel<'a> {
    camera: &'a TraceCamera,
    scale: f32,
}

impl<'a> FootprintModel<'a> {
    /// For `camera` traced with `spp` samples per pixel.
    pub fn new(camera: &'a TraceCamera, spp: u32) -> FootprintModel<'a> {
        FootprintModel { camera, scale: (1.0 / (spp.max(1) as f32).sqrt()).max(0.125) }
    }

    /// Where the pixel steps around `p` meet the plane through `p` with normal `n`: (∂p/∂x,
    /// ∂p/∂y), scaled. Zero where a step's ray runs parallel to the plane.
    pub fn position_derivatives(&self, p: Vec3, n: Vec3) -> (Vec3, Vec3) {
        let camera = self.camera;
        let film = camera.film_position(p).unwrap_or(Vec2::splat(0.5));
        // A pinhole's step rays start at the eye; an orthographic camera's are shifted by the
        // step, which `ray` gives too.
        let step = |offset: Vec2| {
            let ray = camera.ray(film + offset);
            let denom = ray.dir.dot(n);
            if denom.abs() < 1e-12 {
                return Vec3::ZERO;
            }
            let t = (p - ray.origin).dot(n) / denom;
            (ray.origin + ray.dir * t - p) * self.scale
        };
        (step(Vec2::new(camera.pixel.x, 0.0)), step(Vec2::new(0.0, camera.pixel.y)))
    }

    /// The hit's uv and its derivatives per pixel step.
    pub fn surface_uv(&self, scene: &TraceScene, si: &Interaction) -> SurfaceUv {
        let (dpdx, dpdy) = self.position_derivatives(si.p, si.ng);
        let (duv_dx, duv_dy) = (scene.uv_differential(si, dpdx), scene.uv_differential(si, dpdy));
        SurfaceUv { uv: si.uv, duv_dx, duv_dy }
    }
}
