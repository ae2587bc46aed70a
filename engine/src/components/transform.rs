//! Placements. Positions are f64 (`DVec3`): a scene 10⁷ m from the origin keeps sub-micrometre
//! detail (f64's step there is 2·10⁻⁹ m; f32's is 1 m). Rotation and scale stay f32 — they are
//! relative quantities. Transforms compose in f64; passes see them in f32 only after
//! `RenderOrigin` has subtracted the camera's position (see `render_origin`).

use bevy_ecs::component::Component;
use glam::{DAffine3, DMat4, DVec3, Mat3, Quat, Vec3};

/// Local placement relative to the parent (or the world for a root): scale, then rotate, then
/// translate. Units: metres; rotation is a unit quaternion.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
#[require(GlobalTransform)]
pub struct Transform {
    pub translation: DVec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

/// Why a matrix is not a placement.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransformError {
    #[error("the matrix is singular or not finite")]
    Singular,
    #[error("the matrix has shear or a projective row (|M − TRS| = {0:.2e}); only translate·rotate·scale is allowed")]
    NotTrs(f32),
}

impl Transform {
    pub const IDENTITY: Transform = Transform { translation: DVec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE };

    pub fn from_translation(translation: DVec3) -> Transform {
        Transform { translation, ..Transform::IDENTITY }
    }

    /// How much longer a length is in the parent's frame than in this entity's: the geometric
    /// mean of the scale's axes, |sx·sy·sz|^(1/3); 0 when a scale is 0.
    pub fn length_scale(&self) -> f32 {
        self.scale.abs().element_product().cbrt()
    }

    /// Parent-from-local, in f64.
    pub fn to_affine(&self) -> DAffine3 {
        DAffine3::from_scale_rotation_translation(self.scale.as_dvec3(), self.rotation.as_dquat(), self.translation)
    }

    /// A camera-style placement at `eye` whose −Z axis points at `target` and whose +Y leans to
    /// `up`. `None` when eye = target or up is parallel to the view direction.
    pub fn try_look_at(eye: DVec3, target: DVec3, up: Vec3) -> Option<Transform> {
        // The direction is taken in f64 (eye and target may both be 10⁷ from the origin and
        // millimetres apart), then it is a unit vector and f32 holds it.
        let back = (eye - target).try_normalize()?.as_vec3();
        let right = up.cross(back).try_normalize()?;
        let true_up = back.cross(right);
        let rotation = Quat::from_mat3(&glam::Mat3::from_cols(right, true_up, back)).normalize();
        Some(Transform { translation: eye, rotation, scale: Vec3::ONE })
    }

    /// Decomposes an affine matrix into TRS, refusing shear (which TRS cannot hold) instead of
    /// silently changing the shape.
    pub fn try_from_matrix(m: DMat4) -> Result<Transform, TransformError> {
        let det = m.determinant();
        if !m.is_finite() || det.abs() < 1e-12 {
            return Err(TransformError::Singular);
        }
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        let t = Transform { translation, rotation: rotation.as_quat().normalize(), scale: scale.as_vec3() };
        // Tolerance: the reconstruction differs from an exact TRS input only by f32 round-off
        // of rotation and scale, relative to the largest entry of the 3×3 part (the translation
        // is kept exactly); shear of 1e-4 or more is reported.
        let linear = |m: DMat4| glam::DMat3::from_mat4(m).to_cols_array();
        let reconstructed = DMat4::from(t.to_affine());
        let error = linear(reconstructed).iter().zip(linear(m)).fold(0f64, |a, (r, e)| a.max((r - e).abs()));
        let projective = (m.row(3) - glam::DVec4::W).abs().max_element();
        let size = linear(m).iter().fold(1f64, |a, e| a.max(e.abs()));
        if error.max(projective) > 1e-4 * size {
            return Err(TransformError::NotTrs(error.max(projective) as f32));
        }
        Ok(t)
    }
}

/// World-from-local placement after hierarchy propagation (the `propagate` stage writes it), in
/// f64. Passes read it through `RenderOrigin::relative`, in f32.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct GlobalTransform(pub DAffine3);

impl Default for GlobalTransform {
    fn default() -> Self {
        GlobalTransform(DAffine3::IDENTITY)
    }
}

impl GlobalTransform {
    pub fn translation(&self) -> DVec3 {
        self.0.translation
    }

    /// The rotation and scale part (f32 holds it: it carries no position).
    pub fn linear(&self) -> Mat3 {
        self.0.matrix3.as_mat3()
    }

    /// How much longer a length is in the world than in the entity's own frame: the geometric
    /// mean of the axes' stretches, |det|^(1/3) (exact for a uniform scale); 0 for a flattened
    /// entity. The shadow pass brings a light's lengths (its PCSS size, its shadows' reach) to
    /// the world with its parent frame's.
    pub fn length_scale(&self) -> f32 {
        self.0.matrix3.determinant().abs().cbrt() as f32
    }

    /// The local −Z axis in world space (the way a camera or light points), normalised.
    pub fn forward(&self) -> Vec3 {
        (-self.0.matrix3.z_axis).normalize_or_zero().as_vec3()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trs_matrix_round_trips_and_shear_is_refused() {
        let t = Transform {
            translation: DVec3::new(1e7 + 0.000_3, -2.0, 3.0),
            rotation: Quat::from_rotation_y(0.4) * Quat::from_rotation_x(-1.2),
            scale: Vec3::new(0.23, 0.19, 0.19),
        };
        let m = DMat4::from(t.to_affine());
        let back = Transform::try_from_matrix(m).unwrap();
        // Tolerance: f32 decomposition round-off of rotation and scale.
        assert!((DMat4::from(back.to_affine()) - m).abs_diff_eq(DMat4::ZERO, 1e-6));
        // The translation survives exactly, sub-millimetre part included.
        assert_eq!(back.translation, t.translation);
        let mut shear = DMat4::IDENTITY;
        shear.y_axis.x = 0.5;
        assert!(matches!(Transform::try_from_matrix(shear), Err(TransformError::NotTrs(_))));
        assert_eq!(Transform::try_from_matrix(DMat4::ZERO), Err(TransformError::Singular));
    }

    #[test]
    fn look_at_points_minus_z_at_the_target() {
        let t = Transform::try_look_at(DVec3::new(0.0, 0.0, 3.9), DVec3::ZERO, Vec3::Y).unwrap();
        let g = GlobalTransform(t.to_affine());
        assert!((g.forward() - Vec3::NEG_Z).length() < 1e-6);
        let t = Transform::try_look_at(DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.0, 0.5), Vec3::Y).unwrap();
        let g = GlobalTransform(t.to_affine());
        let expected = Vec3::new(-2.0, -2.0, -2.5).normalize();
        assert!((g.forward() - expected).length() < 1e-5);
        assert!(Transform::try_look_at(DVec3::ZERO, DVec3::Y, Vec3::Y).is_none());
        // Eye and target 10⁷ from the origin and 1 mm apart still give the direction.
        let eye = DVec3::new(1e7, 1e7, 1e7);
        let t = Transform::try_look_at(eye, eye + DVec3::new(0.0, 0.0, -0.001), Vec3::Y).unwrap();
        assert!((GlobalTransform(t.to_affine()).forward() - Vec3::NEG_Z).length() < 1e-6);
    }
}
