//! Transforms and spin animations: finite translations, rotations as angles or quaternions,
//! finite scales (negative ones mirror, zero ones flatten).

use glam::{DMat4, DVec3, EulerRot, Quat, Vec3, Vec4};

use super::At;
use crate::components::{Spin, Transform};
use crate::scene::SceneError;
use crate::scene::desc::*;

pub(super) fn transform(at: &At, t: &TransformDesc) -> Result<Transform, SceneError> {
    match t {
        TransformDesc::Identity => Ok(Transform::IDENTITY),
        TransformDesc::Trs { translation, rotation, scale } => {
            let translation =
                translation.map(|v| at.position("transform.translation", v.0)).transpose()?.unwrap_or(DVec3::ZERO);
            let rotation = match rotation {
                None => Quat::IDENTITY,
                Some(RotationDesc::Euler(v)) => {
                    let d = at.vector("transform.rotation", v.0)?;
                    let r = d * (std::f32::consts::PI / 180.0);
                    Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x)
                }
                Some(RotationDesc::AxisAngle { axis, degrees }) => {
                    let axis = at.vector("transform.rotation.axis", axis.0)?;
                    let axis = axis
                        .try_normalize()
                        .ok_or_else(|| at.err("transform.rotation.axis", "must not be the zero vector"))?;
                    Quat::from_axis_angle(axis, at.finite("transform.rotation.degrees", *degrees)?.to_radians())
                }
                Some(RotationDesc::Quaternion(q)) => {
                    let q = Vec4::from_array(q.0.map(|c| c as f32));
                    if !q.is_finite() || q.length() < 1e-6 {
                        return Err(at.err("transform.rotation", "must be a finite, non-zero quaternion (x, y, z, w)"));
                    }
                    Quat::from_vec4(q.normalize())
                }
            };
            // Negative components mirror (windings are reversed where it matters, see
            // `math::mirrors`); a zero component flattens the entity, which no pass then draws
            // (the frame report names it).
            let scale = scale.map(|s| at.vec3("transform.scale", s.0)).transpose()?.unwrap_or(Vec3::ONE);
            Ok(Transform { translation, rotation, scale })
        }
        TransformDesc::Matrix(rows) => {
            if rows.len() != 4 {
                return Err(at.err("transform", format!("a matrix has 4 rows of 4 numbers, got {} rows", rows.len())));
            }
            let m = DMat4::from_cols_array_2d(&[rows[0].0, rows[1].0, rows[2].0, rows[3].0]).transpose();
            Transform::try_from_matrix(m).map_err(|e| at.err("transform", e.to_string()))
        }
        TransformDesc::LookAt { eye, target, up } => {
            let eye = at.position("transform.eye", eye.0)?;
            let target = at.position("transform.target", target.0)?;
            let up = up.map(|u| at.vector("transform.up", u.0)).transpose()?.unwrap_or(Vec3::Y);
            Transform::try_look_at(eye, target, up).ok_or_else(|| {
                at.err("transform", "look_at needs eye ≠ target and `up` not parallel to the view direction")
            })
        }
    }
}

pub(super) fn spin(at: &At, s: &SpinDesc, start: Quat) -> Result<Spin, SceneError> {
    let axis = at
        .vector("spin.axis", s.axis.0)?
        .try_normalize()
        .ok_or_else(|| at.err("spin.axis", "must not be the zero vector"))?;
    let rate = at.finite("spin.degrees_per_second", s.degrees_per_second)?.to_radians();
    Ok(Spin { axis, rate, start })
}
