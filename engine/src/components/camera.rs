use bevy_ecs::component::Component;
use glam::Mat4;

use crate::image::Film;
use crate::math::{orthographic_reversed_z, perspective_reversed_z};

/// A camera looking down its local −Z with +Y up. Rendering fills its `CameraFilm`.
#[derive(Component, Clone, Debug, PartialEq)]
#[require(CameraFilm, crate::components::VisibleEntities)]
pub struct Camera {
    pub projection: Projection,
    /// Image size in pixels (both ≥ 1).
    pub width: u32,
    pub height: u32,
    /// Exposure compensation in stops (EV): PNG output multiplies radiance by 2^exposure before
    /// tonemapping. EXR output is always plain linear radiance.
    pub exposure: f32,
    pub tonemap: Tonemap,
    /// Raster samples per pixel: 1, 2, 4, 8 or 16 (the standard D3D sample patterns).
    pub msaa: u32,
    /// Post-process anti-aliasing of the raster frame, on top of `msaa`.
    pub aa: AntiAliasing,
}

/// Post-process anti-aliasing (the `post` pass).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum AntiAliasing {
    #[default]
    None,
    /// Fast approximate AA: luma edges found and blended along, one frame (Lottes 2009).
    Fxaa,
    /// Temporal AA: the projection jittered by sub-pixel Halton(2, 3) offsets, history
    /// reprojected by per-pixel motion, clamped to the current 3×3 neighbourhood, blended
    /// exponentially with weight `blend` for the new frame (1/n over the first frames).
    Taa { blend: f32 },
}

impl AntiAliasing {
    /// TAA's weight for the new frame unless a scene says otherwise.
    pub const DEFAULT_TAA_BLEND: f32 = 0.1;
}

/// How the view volume is shaped. Lengths in metres, angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    Perspective {
        fov: Fov,
        near: f32,
        far: f32,
    },
    /// `height` is the full height of the view box; its width follows the aspect ratio.
    Orthographic {
        height: f32,
        near: f32,
        far: f32,
    },
}

/// A perspective field of view, the full angle across one image axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fov {
    Vertical(f32),
    Horizontal(f32),
}

/// Display transform applied to PNG output after exposure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Tonemap {
    /// Clamp to [0, 1].
    None,
    /// Narkowicz's fit of the ACES filmic curve.
    #[default]
    Aces,
}

impl Camera {
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// Vertical field of view in radians (perspective cameras only).
    pub fn fov_y(&self) -> Option<f32> {
        match self.projection {
            Projection::Perspective { fov: Fov::Vertical(v), .. } => Some(v),
            Projection::Perspective { fov: Fov::Horizontal(h), .. } => {
                Some(2.0 * ((0.5 * h).tan() / self.aspect()).atan())
            }
            Projection::Orthographic { .. } => None,
        }
    }

    /// Clip-from-view matrix into reversed-Z clip space (see `math::projection`).
    pub fn clip_from_view(&self) -> Mat4 {
        match self.projection {
            Projection::Perspective { near, far, .. } => {
                perspective_reversed_z(self.fov_y().unwrap_or(1.0), self.aspect(), near, far)
            }
            Projection::Orthographic { height, near, far } => {
                orthographic_reversed_z(0.5 * height * self.aspect(), 0.5 * height, near, far)
            }
        }
    }
}

impl Camera {
    /// Clip-from-world (render space, see `RenderOrigin`) for a camera placed at
    /// `world_from_view` (its view matrix is the inverse).
    pub fn clip_from_world(&self, world_from_view: &Mat4) -> Mat4 {
        self.clip_from_view() * world_from_view.inverse()
    }
}

/// The camera's latest frame: linear radiance, written by the draw stage.
#[derive(Component, Clone, Debug, Default)]
pub struct CameraFilm(pub Film);
