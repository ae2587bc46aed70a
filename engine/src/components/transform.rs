use bevy_ecs::component::Component;
use glam::{Mat4, Quat, Vec3};

/// Local placement relative to the parent (or the world for a root): scale, then rotate, then
/// translate. Units: metres; rotation is a unit quaternion.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
#[require(GlobalTransform)]
pub struct Transform {
    pub translation: Vec3,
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
    pub const IDENTITY: Transform = Transform { translation: Vec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE };

    pub fn from_translation(translation: Vec3) -> Transform {
        Transform { translation, ..Transform::IDENTITY }
    }

    pub fn to_matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// A camera-style placement at `eye` whose −Z axis points at `target` and whose +Y leans to
    /// `up`. `None` when eye = target or up is parallel to the view direction.
    pub fn try_look_at(eye: Vec3, target: Vec3, up: Vec3) -> Option<Transform> {
        let back = (eye - target).try_normalize()?;
        let right = up.cross(back).try_normalize()?;
        let true_up = back.cross(right);
        let rotation = Quat::from_mat3(&glam::Mat3::from_cols(right, true_up, back)).normalize();
        Some(Transform { translation: eye, rotation, scale: Vec3::ONE })
    }

    /// Decomposes an affine matrix into TRS, refusing shear (which TRS cannot hold) instead of
    /// silently changing the shape.
    pub fn try_from_matrix(m: Mat4) -> Result<Transform, TransformError> {
        let det = m.determinant();
        if !m.is_finite() || det.abs() < 1e-12 {
            return Err(TransformError::Singular);
        }
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        let t = Transform { translation, rotation: rotation.normalize(), scale };
        // Tolerance: the reconstruction differs from an exact TRS input only by f32 round-off,
        // relative to the largest entry; shear of 1e-4 or more is reported.
        let error = (t.to_matrix() - m).to_cols_array().iter().fold(0f32, |a, e| a.max(e.abs()));
        let size = m.to_cols_array().iter().fold(1f32, |a, e| a.max(e.abs()));
        if error > 1e-4 * size {
            return Err(TransformError::NotTrs(error));
        }
        Ok(t)
    }
}

/// World-from-local matrix after hierarchy propagation (the `propagate` stage writes it).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct GlobalTransform(pub Mat4);

impl Default for GlobalTransform {
    fn default() -> Self {
        GlobalTransform(Mat4::IDENTITY)
    }
}

impl GlobalTransform {
    pub fn matrix(&self) -> Mat4 {
        self.0
    }

    pub fn translation(&self) -> Vec3 {
        self.0.w_axis.truncate()
    }

    /// The local −Z axis in world space (the way a camera or light points), normalised.
    pub fn forward(&self) -> Vec3 {
        (-self.0.z_axis.truncate()).normalize_or_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trs_matrix_round_trips_and_shear_is_refused() {
        let t = Transform {
            translation: Vec3::new(1.0, -2.0, 3.0),
            rotation: Quat::from_rotation_y(0.4) * Quat::from_rotation_x(-1.2),
            scale: Vec3::new(0.23, 0.19, 0.19),
        };
        let back = Transform::try_from_matrix(t.to_matrix()).unwrap();
        // Tolerance: f32 decomposition round-off.
        assert!((back.to_matrix() - t.to_matrix()).abs_diff_eq(Mat4::ZERO, 1e-5));
        let mut shear = Mat4::IDENTITY;
        shear.y_axis.x = 0.5;
        assert!(matches!(Transform::try_from_matrix(shear), Err(TransformError::NotTrs(_))));
        assert_eq!(Transform::try_from_matrix(Mat4::ZERO), Err(TransformError::Singular));
    }

    #[test]
    fn look_at_points_minus_z_at_the_target() {
        let t = Transform::try_look_at(Vec3::new(0.0, 0.0, 3.9), Vec3::ZERO, Vec3::Y).unwrap();
        let g = GlobalTransform(t.to_matrix());
        assert!((g.forward() - Vec3::NEG_Z).length() < 1e-6);
        let t = Transform::try_look_at(Vec3::new(1.0, 2.0, 3.0), Vec3::new(-1.0, 0.0, 0.5), Vec3::Y).unwrap();
        let g = GlobalTransform(t.to_matrix());
        let expected = (Vec3::new(-1.0, 0.0, 0.5) - Vec3::new(1.0, 2.0, 3.0)).normalize();
        assert!((g.forward() - expected).length() < 1e-5);
        assert!(Transform::try_look_at(Vec3::ZERO, Vec3::Y, Vec3::Y).is_none());
    }
}
