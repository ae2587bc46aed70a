//! What temporal anti-aliasing carries from one frame to the next: where each mesh was drawn
//! (`PreviousTransform`, written after the frame), how far each pixel moved (`MotionVectors`,
//! written by the rasterizer) and the camera's resolved history (`TaaHistory`, written by the
//! resolve; the rasterizer reads its frame count and last projection for the jitter and the
//! motion vectors).

use bevy_ecs::component::Component;
use glam::{Mat4, Vec2};

use crate::image::Film;

/// Where a mesh entity was drawn last frame (TAA's motion vectors).
#[derive(Component, Clone, Copy, Debug)]
pub struct PreviousTransform(pub Mat4);

/// A camera's TAA state between frames.
#[derive(Component, Clone, Debug)]
pub struct TaaHistory {
    /// Last frame's resolved image.
    pub film: Film,
    /// Frames resolved so far.
    pub frames: u32,
    /// Last frame's unjittered projection (motion vectors measure from it).
    pub clip_from_world: Mat4,
}

/// Per-pixel motion (pixels since last frame) of the camera's raster frame.
#[derive(Component, Clone, Debug, Default)]
pub struct MotionVectors(pub Vec<Vec2>);
