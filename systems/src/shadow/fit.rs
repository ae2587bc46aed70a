//! Fitting shadow views to lights: a spot light's cone, a point light's six cube faces, and a
//! directional light's cascades over a camera's view frustum.

use candela_engine::components::{Camera, CascadeSettings, Projection, RenderOrigin};
use candela_engine::math::Aabb;
use candela_engine::shadow::{ShadowProjection, ShadowView};
use glam::{Mat4, Vec2, Vec3};

/// Near planes sit this fraction of the far distance from a positional light. Depth is stored
/// linearly (not as z/w), so a close near plane costs no precision; it only has to clip
/// geometry at the light itself.
const NEAR_FRACTION: f32 = 1e-5;

/// The far distance that holds every caster: the farthest corner of their bounds, plus 1%.
/// Casters that shrink to the light's own position would give an empty projection: the floor
/// is relative to the scene (a thousandth of the casters' size, 64 ulps of the position), so a
/// scene 10⁻⁴ the size gets the same map; `MIN_POSITIVE.sqrt()` only keeps near and far
/// normal floats when everything is a point at the origin. (Empty bounds give ∞ either way.)
fn far_for(position: Vec3, casters: &Aabb) -> f32 {
    let far = casters.corners().iter().map(|c| c.distance(position)).fold(0.0, f32::max) * 1.01;
    let floor = (1e-3 * (casters.max - casters.min).length()).max(64.0 * f32::EPSILON * position.abs().max_element());
    far.max(floor).max(f32::MIN_POSITIVE.sqrt())
}

/// An up vector not parallel to `forward`.
fn up_hint(forward: Vec3) -> Vec3 {
    if forward.y.abs() < 0.99 { Vec3::Y } else { Vec3::Z }
}

pub fn spot_view(position: Vec3, direction: Vec3, outer_angle: f32, casters: &Aabb, resolution: u32) -> ShadowView {
    let far = far_for(position, casters);
    let projection = ShadowProjection::Perspective { tan_half_fov: outer_angle.tan(), near: far * NEAR_FRACTION, far };
    ShadowView::looking(position, direction, up_hint(direction), projection, resolution)
}

/// The six faces in `candela_engine::shadow::cube_face` order, each exactly 90° wide.
pub fn cube_views(position: Vec3, casters: &Aabb, resolution: u32) -> [ShadowView; 6] {
    let far = far_for(position, casters);
    let projection = ShadowProjection::Perspective { tan_half_fov: 1.0, near: far * NEAR_FRACTION, far };
    [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z]
        .map(|axis| ShadowView::looking(position, axis, up_hint(axis), projection, resolution))
}

/// A camera's view frustum as the cascades see it.
#[derive(Clone, Copy, Debug)]
pub struct CameraFrustum {
    pub eye: Vec3,
    pub forward: Vec3,
    pub right: Vec3,
    pub up: Vec3,
    pub shape: FrustumShape,
    pub near: f32,
    pub far: f32,
}

#[derive(Clone, Copy, Debug)]
pub enum FrustumShape {
    /// Half-extents grow with depth: tan of the half fields of view.
    Perspective { tan_x: f32, tan_y: f32 },
    /// Constant half-extents in metres.
    Orthographic { half_x: f32, half_y: f32 },
}

impl CameraFrustum {
    /// The frustum of `camera` placed by `world_from_view` (render space). The clip planes and
    /// an orthographic height are lengths in the camera's own frame (its view matrix inverts
    /// the whole placement, scale included), so in render space they stretch with the
    /// placement's axes: a camera under a root scaled by 10⁻⁴ sees the same frustum, 10⁻⁴ the
    /// size.
    pub fn new(camera: &Camera, world_from_view: &Mat4) -> CameraFrustum {
        let m = world_from_view;
        let stretch = |axis: glam::Vec4| axis.truncate().length();
        let (sx, sy, sz) = (stretch(m.x_axis), stretch(m.y_axis), stretch(m.z_axis));
        let (near, far, shape) = match camera.projection {
            Projection::Perspective { near, far, .. } => {
                let tan_y = (0.5 * camera.fov_y().unwrap_or(1.0)).tan();
                let shape =
                    FrustumShape::Perspective { tan_x: tan_y * camera.aspect() * sx / sz, tan_y: tan_y * sy / sz };
                (near * sz, far * sz, shape)
            }
            Projection::Orthographic { height, near, far } => {
                let shape = FrustumShape::Orthographic {
                    half_x: 0.5 * height * camera.aspect() * sx,
                    half_y: 0.5 * height * sy,
                };
                (near * sz, far * sz, shape)
            }
        };
        CameraFrustum {
            eye: m.w_axis.truncate(),
            forward: (-m.z_axis.truncate()).normalize_or_zero(),
            right: m.transform_vector3(Vec3::X).normalize(),
            up: m.transform_vector3(Vec3::Y).normalize(),
            shape,
            near,
            far,
        }
    }

    /// Half-extents across the view at `depth`.
    fn half_extent(&self, depth: f32) -> Vec2 {
        match self.shape {
            FrustumShape::Perspective { tan_x, tan_y } => Vec2::new(tan_x, tan_y) * depth,
            FrustumShape::Orthographic { half_x, half_y } => Vec2::new(half_x, half_y),
        }
    }

    /// The point at view depth `depth` and (−1…1, −1…1) across the view.
    pub fn point(&self, depth: f32, across: Vec2) -> Vec3 {
        let h = self.half_extent(depth) * across;
        self.eye + self.forward * depth + self.right * h.x + self.up * h.y
    }

    /// The farthest depth of `bounds`, clamped into the camera's depth range.
    pub fn farthest(&self, bounds: &Aabb) -> f32 {
        let far = bounds.corners().iter().map(|c| (*c - self.eye).dot(self.forward)).fold(f32::MIN, f32::max);
        far.clamp(self.near * 1.001, self.far)
    }
}

/// The practical split scheme: `count + 1` depths from `near` to `far`.
pub fn cascade_splits(near: f32, far: f32, count: u32, lambda: f32) -> Vec<f32> {
    (0..=count)
        .map(|i| {
            let f = i as f32 / count as f32;
            let log = near * (far / near).powf(f);
            let uniform = near + (far - near) * f;
            lambda * log + (1.0 - lambda) * uniform
        })
        .collect()
}

/// One cascade's orthographic view: a box around the bounding sphere of the frustum slice
/// `a…b`, reaching back towards the light past every caster. The sphere's radius does not
/// change as the camera turns, and its centre is snapped to whole texels in light space, so the
/// map's texel grid stays fixed on the world and shadow edges do not shimmer as the camera moves.
#[allow(clippy::too_many_arguments)] // The slice, the light, the casters, the map, the origin.
pub fn cascade_view(
    frustum: &CameraFrustum,
    a: f32,
    b: f32,
    direction: Vec3,
    casters: &Aabb,
    resolution: u32,
    origin: &RenderOrigin,
) -> ShadowView {
    // The slice's corners are at lateral radius r_a, r_b at depths a, b; the centre m on the axis
    // equalising the corner distances gives the smallest sphere through them.
    let (ra, rb) = (frustum.half_extent(a).length(), frustum.half_extent(b).length());
    let m = ((b * b + rb * rb - a * a - ra * ra) / (2.0 * (b - a))).clamp(a, b);
    let radius = ((b - m) * (b - m) + rb * rb).sqrt().max((m - a).hypot(ra));
    let centre = frustum.eye + frustum.forward * m;

    // Light space with a fixed orientation (it depends on the light only).
    let orient = ShadowView::looking(
        Vec3::ZERO,
        direction,
        up_hint(direction),
        ShadowProjection::Orthographic { half_size: radius, near: 0.0, far: 1.0 },
        resolution,
    );
    // The grid is the world's, not render space's (which moves with the camera): the centre is
    // snapped in light-space coordinates of the world position, in f64 (10⁷ from the origin
    // f32 has no texels to snap to), then brought back to render space.
    let texel = 2.0 * radius as f64 / resolution as f64;
    let rotation = glam::Mat3::from_mat4(Mat4::from(orient.view_from_world)).as_dmat3();
    let offset = rotation * origin.0;
    let c = rotation * centre.as_dvec3() + offset;
    let snapped = glam::DVec3::new((c.x / texel).round() * texel, (c.y / texel).round() * texel, c.z) - offset;
    let centre = orient.world_from_view.transform_point3(snapped.as_vec3());
    // How far towards the light the casters reach from the centre, plus a margin.
    let back = casters.corners().iter().map(|k| -(*k - centre).dot(direction)).fold(radius, f32::max);
    let margin = 0.01 * radius;
    let origin = centre - direction * (back + margin);
    let projection =
        ShadowProjection::Orthographic { half_size: radius, near: 0.5 * margin, far: back + margin + radius };
    ShadowView::looking(origin, direction, up_hint(direction), projection, resolution)
}

/// The reach of a directional light's shadows for a camera: as configured (in world lengths),
/// or just past the farthest mesh. The last cascade fades into unshadowed light over its last
/// `blend` of depth, and that fade must not begin before the farthest receiver (a floor seen
/// from straight above lies wholly at the farthest depth: it lost every shadow): the reach is
/// the far end whose fade starts at the farthest mesh. With the splits of the farthest mesh,
/// the last one at s, that is (farthest − blend·s)/(1 − blend); the splits of that reach lie
/// no nearer, so its fade starts at or past the farthest mesh.
pub fn shadow_distance(frustum: &CameraFrustum, settings: &CascadeSettings, scene: &Aabb) -> f32 {
    let limit = |d: f32| d.clamp(frustum.near * 1.001, frustum.far);
    if let Some(d) = settings.max_distance {
        return limit(d);
    }
    let farthest = frustum.farthest(scene);
    let splits = cascade_splits(frustum.near, farthest, settings.count, settings.split_lambda);
    let last = splits[splits.len() - 2];
    limit((farthest - settings.blend * last) / (1.0 - settings.blend))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_run_from_near_to_far_between_uniform_and_logarithmic() {
        let s = cascade_splits(0.1, 100.0, 4, 0.5);
        assert_eq!(s.len(), 5);
        assert!((s[0] - 0.1).abs() < 1e-6 && (s[4] - 100.0).abs() < 1e-3);
        let log = cascade_splits(0.1, 100.0, 4, 1.0);
        let uniform = cascade_splits(0.1, 100.0, 4, 0.0);
        assert!((log[2] - 10f32.sqrt()).abs() < 1e-3, "logarithmic midpoint √(0.1·100)");
        assert!((uniform[2] - 50.05).abs() < 1e-3);
        assert!(s.windows(2).all(|w| w[0] < w[1]));
    }

    /// A floor seen from straight above lies wholly at the farthest mesh depth, 3 m: the
    /// automatic reach puts the last cascade's fade past it (it used to end there, fading the
    /// whole floor's shadows out), and a configured reach stays as given.
    #[test]
    fn the_last_cascade_fades_past_the_farthest_mesh() {
        use candela_engine::components::{AntiAliasing, Fov, Tonemap};
        use glam::Vec4;
        let camera = Camera {
            projection: Projection::Perspective { fov: Fov::Vertical(50f32.to_radians()), near: 0.1, far: 10.0 },
            width: 64,
            height: 64,
            exposure: 0.0,
            tonemap: Tonemap::None,
            msaa: 1,
            aa: AntiAliasing::None,
        };
        // Looking down −y from 3 m, up −z: the view's x, y and z (back) axes, then the eye.
        let down = Mat4::from_cols(Vec4::X, Vec4::NEG_Z, Vec4::Y, Vec4::new(0.0, 3.0, 0.0, 1.0));
        let frustum = CameraFrustum::new(&camera, &down);
        let floor = Aabb { min: Vec3::new(-1.5, 0.0, -1.5), max: Vec3::new(1.5, 0.0, 1.5) };
        let settings = CascadeSettings::default();
        let far = shadow_distance(&frustum, &settings, &floor);
        let splits = cascade_splits(frustum.near, far, settings.count, settings.split_lambda);
        let fade_starts = far - settings.blend * (far - splits[splits.len() - 2]);
        // Derived bounds: 1e-5 is a few f32 ULP of 3 m through the splits' powers; the reach is
        // (3 − 0.1·s)/0.9 ≤ 3/0.9 = 3.33 for any last split s ≥ 0, so under 3.5 (the old reach,
        // 3 exactly, fails the first half).
        assert!(fade_starts >= 3.0 - 1e-5 && far < 3.5, "the fade starts at {fade_starts}, the reach is {far}");
        let fixed = CascadeSettings { max_distance: Some(2.0), ..settings };
        assert_eq!(shadow_distance(&frustum, &fixed, &floor), 2.0);
    }

    #[test]
    fn cube_faces_tile_every_direction() {
        let views = cube_views(Vec3::ZERO, &Aabb { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) }, 64);
        for k in 0..200 {
            let d = Vec3::new((k as f32 * 0.7).sin(), (k as f32 * 1.3).cos(), (k as f32 * 0.37).sin() - 0.2);
            let face = candela_engine::shadow::cube_face(d);
            let (xy, depth) = views[face].project(views[face].view_from_world.transform_point3(d)).unwrap();
            assert!(depth > 0.0 && xy.abs().max_element() <= 1.0 + 1e-6, "{d} in face {face}: {xy}");
        }
    }
}
