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
        SurfaceUv { uv: si.uv, duv_dx, duv_dy, color: si.color, object: si.p_object }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::scene::TraceMesh;
    use candela_engine::components::{AntiAliasing, Camera, Fov, Projection, Tonemap};
    use candela_engine::frame::BvhBuild;
    use candela_engine::material::{Diffuse, Material, ShadingFrequency, Surface};
    use glam::Mat4;
    use std::sync::Arc;

    fn camera(width: u32, height: u32) -> TraceCamera {
        let camera = Camera {
            projection: Projection::Perspective { fov: Fov::Vertical(90f32.to_radians()), near: 0.1, far: 100.0 },
            width,
            height,
            exposure: 0.0,
            tonemap: Tonemap::None,
            msaa: 1,
            aa: AntiAliasing::None,
        };
        TraceCamera::new(&camera, &Mat4::IDENTITY)
    }

    /// A pinhole at the origin, 90° vertical field, 64×32 pixels, sees a plane facing it at
    /// distance d through pixels 2d/32 m square (square pixels: the width holds twice the
    /// height's field). 4 spp scale the footprint by ½.
    #[test]
    fn a_facing_plane_has_the_pixels_own_footprint() {
        let c = camera(64, 32);
        let model = FootprintModel::new(&c, 4);
        for (d, film) in [(2.0f32, Vec2::splat(0.5)), (5.0, Vec2::new(0.2, 0.7))] {
            let p = c.ray(film).dir * (d / c.ray(film).dir.dot(-Vec3::Z));
            let (dx, dy) = model.position_derivatives(p, Vec3::Z);
            let pixel = 2.0 * d / 32.0;
            // 1e-5 relative: f32 ray-plane intersections.
            assert!(dx.abs_diff_eq(Vec3::X * pixel * 0.5, 1e-5 * d), "{dx}");
            assert!(dy.abs_diff_eq(-Vec3::Y * pixel * 0.5, 1e-5 * d), "{dy}");
        }
        // Past 64 spp the scale stops at 1/8 (pbrt-v4's floor).
        let fine = FootprintModel::new(&c, 1 << 20);
        let (dx, _) = fine.position_derivatives(-2.0 * Vec3::Z, Vec3::Z);
        assert!((dx.length() - 2.0 * 2.0 / 32.0 / 8.0).abs() < 1e-6);
    }

    /// On a quad scaled to 16 m facing the camera at 2 m, a pixel (2·2/32 m) moves uv by
    /// (1/128, 1/128), v growing down the image (the quad's uv runs down −y).
    #[test]
    fn the_quads_uv_follows_the_footprint() {
        let quad = Arc::new(TraceMesh::new(&candela_engine::mesh::quad(), BvhBuild::Sah));
        let placement = Mat4::from_translation(-2.0 * Vec3::Z) * Mat4::from_scale(Vec3::splat(8.0));
        let material =
            Material::reflective(Surface::Diffuse(Diffuse { albedo: Vec3::ONE }), false, ShadingFrequency::Phong);
        let scene = TraceScene::single_mesh(quad, placement, material);
        let c = camera(32, 32);
        let model = FootprintModel::new(&c, 1);
        let ray = c.ray(Vec2::new(0.3, 0.6));
        let hit = scene.intersect(&ray, f32::INFINITY).expect("the quad fills the view");
        let at = model.surface_uv(&scene, &scene.interaction(&ray, &hit));
        assert!(at.duv_dx.abs_diff_eq(glam::Vec4::new(1.0 / 128.0, 0.0, 1.0 / 128.0, 0.0), 1e-6), "{}", at.duv_dx);
        assert!(at.duv_dy.abs_diff_eq(glam::Vec4::new(0.0, 1.0 / 128.0, 0.0, 1.0 / 128.0), 1e-6), "{}", at.duv_dy);
    }
}
