//! Mesh sources: primitives with sane subdivisions, files that exist.

use std::path::Path;

use glam::Vec3;

use super::{At, MeshSource};
use crate::scene::SceneError;
use crate::scene::desc::*;

pub(super) fn mesh(at: &At, m: &MeshDesc, scene_dir: &Path) -> Result<MeshSource, SceneError> {
    Ok(match m {
        MeshDesc::Quad => MeshSource::Quad,
        MeshDesc::Cube => MeshSource::Cube,
        MeshDesc::Sphere { radius, center, subdivisions } => {
            let radius = at.positive("mesh.radius", *radius)?;
            let center = center.map(|c| at.vector("mesh.center", c.0)).transpose()?.unwrap_or(Vec3::ZERO);
            if *subdivisions > 8 {
                return Err(at.err("mesh.subdivisions", format!("must be 0…8, got {subdivisions}")));
            }
            MeshSource::Sphere {
                center_bits: center.to_array().map(f32::to_bits),
                radius_bits: radius.to_bits(),
                subdivisions: *subdivisions,
            }
        }
        MeshDesc::Icosphere { radius, levels } => {
            let radius = at.positive("mesh.radius", *radius)?;
            if *levels > crate::mesh::MAX_ICOSPHERE_LEVELS {
                let max = crate::mesh::MAX_ICOSPHERE_LEVELS;
                return Err(at.err("mesh.levels", format!("must be 0…{max}, got {levels}")));
            }
            MeshSource::Icosphere { radius_bits: radius.to_bits(), levels: *levels }
        }
        MeshDesc::File(file) => {
            let full = scene_dir.join(file);
            if !full.is_file() {
                return Err(at.err("mesh", format!("file '{file}' not found (looked for {})", full.display())));
            }
            MeshSource::File(full)
        }
    })
}
