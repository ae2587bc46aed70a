//! What a raster view is, for both twins: the camera's projection and size, the eye, the
//! motion-vector projections, and the mesh instances to draw.

use candela_engine::mesh::Mesh;
use glam::{Mat4, Vec2, Vec3, Vec4};

/// Where the viewer is, for the outgoing direction wo.
#[derive(Clone, Copy, Debug)]
pub enum Eye {
    Point(Vec3),
    /// Orthographic: wo is the same everywhere (towards the camera).
    Direction(Vec3),
}

/// One mesh instance to draw.
#[derive(Debug)]
pub struct Draw<'a> {
    pub mesh: &'a Mesh,
    /// Index into the frame's material table.
    pub material: u32,
    pub world_from_local: Mat4,
    /// Where the instance was last frame (for motion vectors; the current transform if new).
    pub prev_world_from_local: Mat4,
}

/// What a camera sees and at which resolution.
#[derive(Clone, Copy, Debug)]
pub struct View {
    /// The (possibly jittered) projection the frame is drawn with.
    pub clip_from_world: Mat4,
    pub width: u32,
    pub height: u32,
    pub msaa: u32,
    pub eye: Eye,
    /// Ask for per-pixel motion vectors (TAA).
    pub motion: Option<MotionView>,
}

impl View {
    /// The unit direction of the camera ray through film position `pixel` (pixels, y down),
    /// with `world_from_clip` this view's inverse projection: from the eye through the point the
    /// pixel shows on the near plane (reversed Z: depth 1), or the view direction for an
    /// orthographic view.
    pub fn ray_direction(&self, world_from_clip: &Mat4, pixel: Vec2) -> Vec3 {
        match self.eye {
            Eye::Direction(towards) => -towards,
            Eye::Point(eye) => {
                let ndc = Vec2::new(2.0 * pixel.x / self.width as f32 - 1.0, 1.0 - 2.0 * pixel.y / self.height as f32);
                (world_from_clip.project_point3(ndc.extend(1.0)) - eye).normalize_or_zero()
            }
        }
    }
}

/// The unjittered projections of this frame and the last, between which motion is measured.
#[derive(Clone, Copy, Debug)]
pub struct MotionView {
    pub clip_from_world: Mat4,
    pub prev_clip_from_world: Mat4,
}

impl MotionView {
    /// Pixels a surface point moved since last frame: where this frame's unjittered projection
    /// puts `world` minus where last frame's put `prev_world` (y down, like the film).
    pub fn motion(&self, view: &View, world: Vec3, prev_world: Vec3) -> Vec2 {
        let to_pixels = |clip: Vec4| {
            let ndc = clip.truncate().truncate() / clip.w;
            Vec2::new((ndc.x + 1.0) * 0.5 * view.width as f32, (1.0 - ndc.y) * 0.5 * view.height as f32)
        };
        let now = to_pixels(self.clip_from_world * world.extend(1.0));
        let before = to_pixels(self.prev_clip_from_world * prev_world.extend(1.0));
        let m = now - before;
        if m.is_finite() { m } else { Vec2::ZERO }
    }
}
