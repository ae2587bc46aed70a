//! One shadow map's geometry: where the light looks from, how it projects, and the exact ray
//! behind every texel.
//!
//! Light view space follows the camera convention (looking down −Z, +Y up). Map coordinates
//! (x, y) ∈ [−1, 1]² are NDC; texel (i, j) has row 0 at the top, like the film. Depth is linear:
//! the distance along the view axis (−Z), in metres — for orthographic maps from the view
//! origin's plane, for perspective maps (spot lights, cube faces) from the light's position.

use glam::{Affine3A, Mat4, Vec2, Vec3};

use crate::math::{orthographic_reversed_z, perspective_reversed_z};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowProjection {
    /// A square box `2·half_size` wide, depths `near…far` (directional-light cascades).
    Orthographic { half_size: f32, near: f32, far: f32 },
    /// A square frustum (spot lights, cube faces).
    Perspective { tan_half_fov: f32, near: f32, far: f32 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowView {
    pub view_from_world: Affine3A,
    pub world_from_view: Affine3A,
    pub projection: ShadowProjection,
    /// Texels per side.
    pub resolution: u32,
}

impl ShadowView {
    /// A view at `origin` looking along unit `forward`; `up_hint` must not be parallel to it.
    pub fn looking(origin: Vec3, forward: Vec3, up_hint: Vec3, projection: ShadowProjection, resolution: u32) -> Self {
        let right = forward.cross(up_hint).normalize();
        let up = right.cross(forward);
        let world_from_view = Affine3A::from_cols(right.into(), up.into(), (-forward).into(), origin.into());
        ShadowView { view_from_world: world_from_view.inverse(), world_from_view, projection, resolution }
    }

    /// Into our reversed-Z clip space, for clipping, rasterizing coverage and culling.
    pub fn clip_from_world(&self) -> Mat4 {
        let clip_from_view = match self.projection {
            ShadowProjection::Orthographic { half_size, near, far } => {
                orthographic_reversed_z(half_size, half_size, near, far)
            }
            ShadowProjection::Perspective { tan_half_fov, near, far } => {
                perspective_reversed_z(2.0 * tan_half_fov.atan(), 1.0, near, far)
            }
        };
        clip_from_view * Mat4::from(self.view_from_world)
    }

    /// Map coordinates and linear depth of a view-space point (`None` behind a perspective
    /// light).
    pub fn project(&self, q: Vec3) -> Option<(Vec2, f32)> {
        let depth = -q.z;
        match self.projection {
            ShadowProjection::Orthographic { half_size, .. } => Some((q.truncate() / half_size, depth)),
            ShadowProjection::Perspective { tan_half_fov, .. } => {
                (depth > 0.0).then(|| (q.truncate() / (depth * tan_half_fov), depth))
            }
        }
    }

    /// The view-space ray of map point `xy`, parametrised so that its parameter is the depth.
    pub fn ray(&self, xy: Vec2) -> (Vec3, Vec3) {
        match self.projection {
            ShadowProjection::Orthographic { half_size, .. } => ((xy * half_size).extend(0.0), Vec3::NEG_Z),
            ShadowProjection::Perspective { tan_half_fov, .. } => (Vec3::ZERO, (xy * tan_half_fov).extend(-1.0)),
        }
    }

    /// Depth at which the ray of map point `xy` meets the view-space plane n·q = c; `None` if
    /// it runs parallel to the plane or meets it behind the origin.
    pub fn depth_on_plane(&self, xy: Vec2, n: Vec3, c: f32) -> Option<f32> {
        let (o, d) = self.ray(xy);
        let t = (c - n.dot(o)) / n.dot(d);
        (t.is_finite() && t > 0.0).then_some(t)
    }

    /// The texel containing map point `xy`, if inside the map.
    pub fn texel(&self, xy: Vec2) -> Option<(u32, u32)> {
        let res = self.resolution as f32;
        let (fx, fy) = ((xy.x + 1.0) * 0.5 * res, (1.0 - xy.y) * 0.5 * res);
        (fx >= 0.0 && fy >= 0.0 && fx < res && fy < res).then_some((fx as u32, fy as u32))
    }

    /// The texel nearest to map point `xy` (cube faces: a direction on a face's border belongs
    /// to that face's outermost texels).
    pub fn texel_clamped(&self, xy: Vec2) -> (u32, u32) {
        let res = self.resolution as f32;
        let top = self.resolution - 1;
        let clamp = |v: f32| (v.max(0.0) as u32).min(top);
        (clamp((xy.x + 1.0) * 0.5 * res), clamp((1.0 - xy.y) * 0.5 * res))
    }

    /// The map point at texel (i, j)'s centre.
    pub fn texel_center(&self, i: u32, j: u32) -> Vec2 {
        let res = self.resolution as f32;
        Vec2::new((i as f32 + 0.5) / res * 2.0 - 1.0, 1.0 - (j as f32 + 0.5) / res * 2.0)
    }

    /// A texel's width in map coordinates.
    pub fn texel_ndc(&self) -> f32 {
        2.0 / self.resolution as f32
    }

    /// A texel's width in metres at `depth`, across the view axis.
    pub fn texel_world(&self, depth: f32) -> f32 {
        match self.projection {
            ShadowProjection::Orthographic { half_size, .. } => 2.0 * half_size / self.resolution as f32,
            ShadowProjection::Perspective { tan_half_fov, .. } => 2.0 * depth * tan_half_fov / self.resolution as f32,
        }
    }

    pub fn near(&self) -> f32 {
        match self.projection {
            ShadowProjection::Orthographic { near, .. } | ShadowProjection::Perspective { near, .. } => near,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_projected_point_lies_on_its_own_ray_at_its_depth() {
        for projection in [
            ShadowProjection::Orthographic { half_size: 3.0, near: 0.1, far: 50.0 },
            ShadowProjection::Perspective { tan_half_fov: 0.7, near: 0.1, far: 50.0 },
        ] {
            let view = ShadowView::looking(Vec3::new(1.0, 5.0, 2.0), Vec3::NEG_Y, Vec3::Z, projection, 512);
            let p = Vec3::new(1.7, 0.5, 1.2);
            let q = view.view_from_world.transform_point3(p);
            let (xy, depth) = view.project(q).unwrap();
            let (o, d) = view.ray(xy);
            assert!((o + depth * d).distance(q) < 1e-5, "{projection:?}");
            // The point's plane met along its own ray gives back its depth.
            let n = Vec3::new(0.3, 0.9, -0.2).normalize();
            let t = view.depth_on_plane(xy, n, n.dot(q)).unwrap();
            assert!((t - depth).abs() < 1e-5);
            // The clip matrix agrees on the map coordinates.
            let clip = view.clip_from_world() * p.extend(1.0);
            assert!((clip.truncate().truncate() / clip.w - xy).length() < 1e-5);
        }
    }

    #[test]
    fn texel_centres_round_trip() {
        let view = ShadowView::looking(
            Vec3::ZERO,
            Vec3::NEG_Z,
            Vec3::Y,
            ShadowProjection::Perspective { tan_half_fov: 1.0, near: 0.1, far: 10.0 },
            256,
        );
        for (i, j) in [(0, 0), (255, 0), (17, 200), (255, 255)] {
            assert_eq!(view.texel(view.texel_center(i, j)), Some((i, j)));
        }
        assert_eq!(view.texel(Vec2::new(1.0, 0.0)), None);
    }
}
