//! A texture reference's uv transform, as glTF's `KHR_texture_transform` defines it:
//! uv' = offset + R(rotation) · (scale ⊙ uv), with R rotating +u towards +v
//! (the extension's GLSL: `translation * rotation * scale`, its rotation matrix's columns
//! (cos, sin) and (−sin, cos)). The map is affine, so uv derivatives (footprints) transform by
//! its linear part alone.

use glam::{Mat2, Vec2};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct UvTransform {
    pub offset: Vec2,
    /// Radians in code; scenes give degrees (`scene::desc`).
    pub rotation: f32,
    pub scale: Vec2,
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform { offset: Vec2::ZERO, rotation: 0.0, scale: Vec2::ONE }
    }
}

impl UvTransform {
    pub const IDENTITY: UvTransform = UvTransform { offset: Vec2::ZERO, rotation: 0.0, scale: Vec2::ONE };

    /// The linear part: R · diag(scale).
    pub fn linear(&self) -> Mat2 {
        Mat2::from_angle(self.rotation) * Mat2::from_diagonal(self.scale)
    }

    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.offset + self.linear() * uv
    }

    /// A derivative (or any difference of uvs) under the transform.
    pub fn apply_vector(&self, duv: Vec2) -> Vec2 {
        self.linear() * duv
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_extensions_matrix_product() {
        let t = UvTransform { offset: Vec2::new(0.5, -0.25), rotation: 0.3, scale: Vec2::new(2.0, 3.0) };
        let (s, c) = t.rotation.sin_cos();
        let uv = Vec2::new(0.7, 0.2);
        // translation * rotation * scale, written out from the extension's GLSL columns.
        let scaled = uv * t.scale;
        let rotated = Vec2::new(c * scaled.x - s * scaled.y, s * scaled.x + c * scaled.y);
        assert!(t.apply(uv).abs_diff_eq(rotated + t.offset, 1e-6));
        assert!(t.apply_vector(uv).abs_diff_eq(rotated, 1e-6));
        assert_eq!(UvTransform::IDENTITY.apply(uv), uv);
    }
}
