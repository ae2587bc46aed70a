//! Cameras and their traced references: resolution, projection, clip planes, anti-aliasing.

use super::{At, MAX_RESOLUTION};
use crate::components::{AntiAliasing, Camera, Fov, Projection, Reference};
use crate::scene::SceneError;
use crate::scene::desc::*;

pub(super) fn camera(at: &At, c: &CameraDesc) -> Result<Camera, SceneError> {
    for (field, v) in [("camera.width", c.width), ("camera.height", c.height)] {
        if v == 0 || v > MAX_RESOLUTION {
            return Err(at.err(field, format!("must be between 1 and {MAX_RESOLUTION} pixels, got {v}")));
        }
    }
    if ![1, 2, 4, 8, 16].contains(&c.msaa) {
        return Err(at.err("camera.msaa", format!("must be 1, 2, 4, 8 or 16, got {}", c.msaa)));
    }
    let projection = match c.projection {
        ProjectionDesc::Perspective { fov, near, far } => {
            let (degrees, make): (f32, fn(f32) -> Fov) = match fov {
                FovDesc::Vertical(d) => (d, Fov::Vertical),
                FovDesc::Horizontal(d) => (d, Fov::Horizontal),
            };
            let degrees = at.finite("camera.projection.fov", degrees)?;
            if degrees <= 0.0 || degrees >= 180.0 {
                return Err(at.err("camera.projection.fov", format!("must be inside (0°, 180°), got {degrees}°")));
            }
            let (near, far) = near_far(at, near, far)?;
            Projection::Perspective { fov: make(degrees.to_radians()), near, far }
        }
        ProjectionDesc::Orthographic { height, near, far } => {
            let height = at.positive("camera.projection.height", height)?;
            let (near, far) = near_far(at, near, far)?;
            Projection::Orthographic { height, near, far }
        }
    };
    let exposure = at.finite("camera.exposure", c.exposure)?;
    let aa = match c.aa {
        AaDesc::None => AntiAliasing::None,
        AaDesc::Fxaa => AntiAliasing::Fxaa,
        AaDesc::Taa { blend } => {
            let blend = blend
                .map(|b| at.positive("camera.aa.blend", b))
                .transpose()?
                .unwrap_or(AntiAliasing::DEFAULT_TAA_BLEND);
            if blend > 1.0 {
                return Err(at.err("camera.aa.blend", format!("must be in (0, 1], got {blend}")));
            }
            AntiAliasing::Taa { blend }
        }
    };
    Ok(Camera { projection, width: c.width, height: c.height, exposure, tonemap: c.tonemap, msaa: c.msaa, aa })
}

pub(super) fn reference(at: &At, r: &ReferenceDesc) -> Result<Reference, SceneError> {
    if r.spp == 0 {
        return Err(at.err("camera.reference.spp", "must be at least 1"));
    }
    if r.max_depth == 0 || r.max_depth < -1 {
        return Err(at.err("camera.reference.max_depth", format!("must be −1 (unbounded) or ≥ 1, got {}", r.max_depth)));
    }
    Ok(Reference { spp: r.spp, max_depth: r.max_depth, integrator: r.integrator })
}

fn near_far(at: &At, near: f32, far: f32) -> Result<(f32, f32), SceneError> {
    let near = at.positive("camera.projection.near", near)?;
    let far = at.finite("camera.projection.far", far)?;
    if far <= near {
        return Err(at.err("camera.projection.far", format!("must be greater than near ({near}), got {far}")));
    }
    Ok((near, far))
}
