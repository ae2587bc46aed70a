//! What temporal anti-aliasing carries from one frame to the next: where each mesh was drawn
//! (`PreviousTransform`, written after the frame), how far each pixel moved (`MotionVectors`,
//! written by the rasterizer) and the camera's resolved history (`TaaHistory`, written by the
//! resolve; the rasterizer reads its frame count and last projection for the jitter and the
//! motion vectors).

use bevy_ecs::component::Component;
use glam::{DAffine3, DVec3, Mat4, Vec2};

use crate::image::Film;

/// Where a mesh entity was drawn last frame (TAA's motion vectors), in world space (f64: the
/// render origin may have moved since).
#[derive(Component, Clone, Copy, Debug)]
pub struct PreviousTransform(pub DAffine3);

/// A camera's TAA state between frames.
#[derive(Component, Clone, Debug)]
pub struct TaaHistory {
    /// Last frame's resolved image.
    pub film: Film,
    /// Frames resolved so far.
    pub frames: u32,
    /// Last frame's unjittered projection (motion vectors measure from it), in last frame's
    /// render space.
    pub clip_from_world: Mat4,
    /// Last frame's render origin: this frame's render space is last frame's shifted by
    /// `origin_now − origin`.
    pub origin: DVec3,
}

/// Per-pixel motion (pixels since last frame) of the camera's raster frame.
#[derive(Component, Clone, Debug, Default)]
pub struct MotionVectors(pub Vec<Vec2>);
