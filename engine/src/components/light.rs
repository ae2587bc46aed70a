use bevy_ecs::component::Component;
use glam::Vec3;

/// An isotropic point light at the entity's world position.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Radiant intensity, W·sr⁻¹, linear RGB.
    pub intensity: Vec3,
    /// Whether the light casts shadows (shadow maps arrive with the shadow pass).
    pub shadows: bool,
    /// Distance (m) past which the light reaches nothing, windowed smoothly
    /// (`light::range_window`, glTF's `range`); ∞ for none.
    pub range: f32,
}

/// A spot light at the entity's position pointing along its local −Z.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// Radiant intensity on the axis, W·sr⁻¹, linear RGB.
    pub intensity: Vec3,
    /// Half-angle (radians) inside which the full intensity shines.
    pub inner_angle: f32,
    /// Half-angle (radians) beyond which nothing shines; smooth falloff in between.
    pub outer_angle: f32,
    pub shadows: bool,
    /// As `PointLight::range`.
    pub range: f32,
}

/// A light infinitely far away shining along the entity's local −Z.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// Irradiance on a surface facing the light, W·m⁻², linear RGB.
    pub irradiance: Vec3,
    pub shadows: bool,
}
