//! Camera-relative rendering: where f64 stops.
//!
//! Scene placements are f64 (`GlobalTransform`, `WorldAabb`). Every pass works in f32, in
//! *render space*: world space translated so that `RenderOrigin` — the first camera's position
//! this frame — is at zero. The subtraction happens in f64, so what reaches f32 is the distance
//! from the camera, and f32's relative precision (6·10⁻⁸) applies to that distance, not to the
//! distance from the world's origin. In f32 code, "world" means render space.
//!
//! One origin serves the whole frame (every camera, light, shadow view and the tracer's
//! scene), so everything a pass exchanges — `SceneLights`, shadow maps, motion vectors — agrees
//! without conversions. A second camera far from the first (kilometres, at 10⁷ from the world's
//! origin) is rendered with the precision of its distance from the first.

use bevy_ecs::resource::Resource;
use glam::{DAffine3, DVec3, Mat4, Vec3};

use crate::components::{GlobalTransform, WorldAabb};
use crate::math::Aabb;

/// The world position (f64) that render space puts at zero this frame.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderOrigin(pub DVec3);

impl RenderOrigin {
    /// `global` in render space: render-from-local, in f32.
    pub fn relative(&self, global: &GlobalTransform) -> Mat4 {
        self.relative_affine(&global.0)
    }

    /// Any f64 world-from-local placement in render space.
    pub fn relative_affine(&self, m: &DAffine3) -> Mat4 {
        let linear = m.matrix3.as_mat3();
        Mat4::from_cols(
            linear.x_axis.extend(0.0),
            linear.y_axis.extend(0.0),
            linear.z_axis.extend(0.0),
            self.point(m.translation).extend(1.0),
        )
    }

    /// A world position in render space.
    pub fn point(&self, world: DVec3) -> Vec3 {
        (world - self.0).as_vec3()
    }

    /// World bounds in render space, grown by the rounding of the conversion so that the f32
    /// box still contains every point of the f64 one.
    pub fn aabb(&self, bounds: &WorldAabb) -> Aabb {
        if bounds.is_empty() {
            return Aabb::EMPTY;
        }
        let (min, max) = (self.point(bounds.min), self.point(bounds.max));
        // Tolerance: one f32 ulp of the larger coordinate (rounding to nearest moves a value by
        // at most half an ulp; a whole one keeps the box conservative).
        let ulp = min.abs().max(max.abs()) * f32::EPSILON;
        Aabb { min: min - ulp, max: max + ulp }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::components::Transform;
    use glam::{Quat, Vec4Swizzles};

    #[test]
    fn sub_millimetre_offsets_far_from_the_origin_survive_in_render_space() {
        // Two points 0.1 mm apart, 10⁷ m from the origin: f32 world coordinates cannot tell
        // them apart (its step there is 1 m); relative to a camera 3 m away they are exact to
        // f32's precision at 3 m.
        let base = DVec3::new(1e7, -1e7, 1e7);
        let origin = RenderOrigin(base + DVec3::new(0.0, 0.0, 3.0));
        let a = origin.point(base);
        let b = origin.point(base + DVec3::new(1e-4, 0.0, 0.0));
        assert_eq!((base.as_vec3() - (base + DVec3::new(1e-4, 0.0, 0.0)).as_vec3()).length(), 0.0);
        // Tolerance: f32 round-off of coordinates below 4 (≈ 5·10⁻⁷ m).
        assert!(((b - a).x - 1e-4).abs() < 1e-6, "{:?}", b - a);

        let t = Transform { translation: base, rotation: Quat::from_rotation_y(0.7), scale: Vec3::splat(0.5) };
        let m = origin.relative(&GlobalTransform(t.to_affine()));
        let p = m * Vec3::new(1.0, 0.0, 0.0).extend(1.0);
        let exact = t.to_affine().transform_point3(DVec3::X) - origin.0;
        assert!((p.xyz().as_dvec3() - exact).length() < 1e-6);
    }

    #[test]
    fn render_space_bounds_contain_the_world_bounds() {
        let origin = RenderOrigin(DVec3::new(0.1, 0.2, 0.3));
        let world = WorldAabb { min: DVec3::new(1e7, 0.0, -5.0), max: DVec3::new(1e7 + 1e-3, 1.0, 5.0) };
        let r = origin.aabb(&world);
        assert!(r.min.as_dvec3().cmple(world.min - origin.0).all());
        assert!(r.max.as_dvec3().cmpge(world.max - origin.0).all());
        assert!(origin.aabb(&WorldAabb::EMPTY).is_empty());
    }
}
