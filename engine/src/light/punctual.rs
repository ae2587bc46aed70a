use glam::{Mat4, Vec3};

use crate::components::{DirectionalLight, PointLight, SpotLight};

/// A delta light in world space (render space: see `RenderOrigin`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PunctualLight {
    /// Radiant intensity `intensity` (W·sr⁻¹) in every direction, out to `range`
    /// (`range_window`; ∞ for none).
    Point { position: Vec3, intensity: Vec3, range: f32 },
    /// Radiant intensity on the axis `direction` (unit, the way it shines), full inside
    /// `cos_inner`, zero outside `cos_outer`, smoothstep in between (as pbrt-v4).
    Spot { position: Vec3, direction: Vec3, intensity: Vec3, cos_inner: f32, cos_outer: f32, range: f32 },
    /// Irradiance `irradiance` (W·m⁻²) on a surface facing the light; `direction` is the unit
    /// direction the light travels.
    Directional { direction: Vec3, irradiance: Vec3 },
}

/// The local −Z axis (the way a light shines), normalised.
fn forward(world_from_local: &Mat4) -> Vec3 {
    (-world_from_local.z_axis.truncate()).normalize_or_zero()
}

/// Light arriving at a point from a delta light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Incident {
    /// Unit direction from the point towards the light.
    pub wi: Vec3,
    /// Irradiance on a surface perpendicular to `wi` (W·m⁻²): I/r² for point and spot lights.
    pub irradiance: Vec3,
    /// Distance to the light (∞ for directional lights), for shadow tests.
    pub distance: f32,
}

impl PunctualLight {
    pub fn from_point(light: &PointLight, world_from_local: &Mat4) -> PunctualLight {
        PunctualLight::Point {
            position: world_from_local.w_axis.truncate(),
            intensity: light.intensity,
            range: light.range,
        }
    }

    pub fn from_spot(light: &SpotLight, world_from_local: &Mat4) -> PunctualLight {
        PunctualLight::Spot {
            position: world_from_local.w_axis.truncate(),
            direction: forward(world_from_local),
            intensity: light.intensity,
            cos_inner: light.inner_angle.cos(),
            cos_outer: light.outer_angle.cos(),
            range: light.range,
        }
    }

    pub fn from_directional(light: &DirectionalLight, world_from_local: &Mat4) -> PunctualLight {
        PunctualLight::Directional { direction: forward(world_from_local), irradiance: light.irradiance }
    }

    /// `None` where the light sends nothing (outside a spot cone, at the light's own position).
    pub fn incident(&self, p: Vec3) -> Option<Incident> {
        match *self {
            PunctualLight::Point { position, intensity, range } => {
                let (wi, distance) = towards(position, p)?;
                let window = range_window(distance, range);
                (window > 0.0).then(|| Incident {
                    wi,
                    irradiance: intensity * window / (distance * distance),
                    distance,
                })
            }
            PunctualLight::Spot { position, direction, intensity, cos_inner, cos_outer, range } => {
                let (wi, distance) = towards(position, p)?;
                let falloff = smoothstep(cos_outer, cos_inner, (-wi).dot(direction)) * range_window(distance, range);
                (falloff > 0.0).then(|| Incident {
                    wi,
                    irradiance: intensity * falloff / (distance * distance),
                    distance,
                })
            }
            PunctualLight::Directional { direction, irradiance } => {
                Some(Incident { wi: -direction, irradiance, distance: f32::INFINITY })
            }
        }
    }
}

fn towards(light: Vec3, p: Vec3) -> Option<(Vec3, f32)> {
    let d = light - p;
    let distance = d.length();
    (distance > 0.0).then(|| (d / distance, distance))
}

/// How much of a light reaches `distance` with `range`: glTF `KHR_lights_punctual`'s
/// recommended window, clamp(1 − (d/range)⁴, 0, 1), which leaves the inverse square law nearly
/// untouched close by (0.99 at a third of the range) and reaches zero at the range; 1 for an
/// infinite range. WGSL twin `range_window` in lights.wgsl.
pub fn range_window(distance: f32, range: f32) -> f32 {
    if !range.is_finite() {
        return 1.0;
    }
    let r = distance / range;
    (1.0 - r * r * r * r).clamp(0.0, 1.0)
}

fn smoothstep(edge0: f32, edge1: f32, x: f32) -> f32 {
    if edge1 <= edge0 {
        return if x >= edge1 { 1.0 } else { 0.0 };
    }
    let t = ((x - edge0) / (edge1 - edge0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_light_falls_off_as_inverse_square_and_spot_cone_cuts_off() {
        let point = PunctualLight::Point {
            position: Vec3::new(0.0, 2.0, 0.0),
            intensity: Vec3::splat(8.0),
            range: f32::INFINITY,
        };
        let inc = point.incident(Vec3::ZERO).unwrap();
        assert_eq!(inc.wi, Vec3::Y);
        assert_eq!(inc.irradiance, Vec3::splat(2.0));
        let spot = PunctualLight::Spot {
            position: Vec3::ZERO,
            direction: Vec3::NEG_Y,
            intensity: Vec3::ONE,
            cos_inner: 20f32.to_radians().cos(),
            cos_outer: 30f32.to_radians().cos(),
            range: f32::INFINITY,
        };
        assert_eq!(spot.incident(Vec3::new(0.0, -1.0, 0.0)).unwrap().irradiance, Vec3::ONE);
        assert!(spot.incident(Vec3::new(1.0, -1.0, 0.0)).is_none(), "45° is outside the 30° cone");
        let half = spot.incident(Vec3::new(25f32.to_radians().tan(), -1.0, 0.0)).unwrap();
        assert!(half.irradiance.x > 0.0 && half.irradiance.x < 1.0);
    }

    /// The window is 1 at the light, 15/16 at half the range, 0 from the range on; with it a
    /// light past its range sends nothing.
    #[test]
    fn range_windows_the_inverse_square_law() {
        assert_eq!(range_window(0.0, 4.0), 1.0);
        assert_eq!(range_window(2.0, 4.0), 15.0 / 16.0);
        assert_eq!((range_window(4.0, 4.0), range_window(9.0, 4.0)), (0.0, 0.0));
        assert_eq!(range_window(1e30, f32::INFINITY), 1.0);
        let point =
            PunctualLight::Point { position: Vec3::new(0.0, 2.0, 0.0), intensity: Vec3::splat(8.0), range: 4.0 };
        assert_eq!(point.incident(Vec3::ZERO).unwrap().irradiance, Vec3::splat(2.0 * 15.0 / 16.0));
        assert!(point.incident(Vec3::new(0.0, -3.0, 0.0)).is_none());
    }
}
