//! Lights and their shadow settings.

use std::path::Path;

use super::{At, EnvironmentMapFile, MapFiles, ValidLight};
use crate::components::{
    AreaLight, CascadeSettings, DirectionalLight, EnvironmentLight, PointLight, ShadowBias, ShadowFilter,
    ShadowSettings, SpotLight,
};
use crate::light::cube_map::CUBE_FACES;
use crate::light::image_based::ImageBasedSettings;
use crate::scene::SceneError;
use crate::scene::desc::*;

pub(super) fn light(
    at: &At,
    l: &LightDesc,
    scene_dir: &Path,
) -> Result<(ValidLight, Option<ShadowSettings>), SceneError> {
    Ok(match *l {
        LightDesc::Point { intensity, shadows, ref shadow, range } => (
            ValidLight::Point(PointLight {
                intensity: at.non_negative_rgb("light.intensity", intensity)?,
                shadows,
                range: light_range(at, range)?,
            }),
            shadow_settings(at, shadows, shadow.as_ref(), LightKind::Positional)?,
        ),
        LightDesc::Spot { intensity, inner_angle, outer_angle, shadows, ref shadow, range } => {
            let inner = at.finite("light.inner_angle", inner_angle)?;
            let outer = at.finite("light.outer_angle", outer_angle)?;
            if !(0.0..90.0).contains(&outer) || outer <= 0.0 {
                return Err(at.err("light.outer_angle", format!("must be inside (0°, 90°), got {outer}°")));
            }
            if !(0.0..=outer).contains(&inner) {
                return Err(
                    at.err("light.inner_angle", format!("must be inside [0°, outer_angle = {outer}°], got {inner}°"))
                );
            }
            let light = ValidLight::Spot(SpotLight {
                intensity: at.non_negative_rgb("light.intensity", intensity)?,
                inner_angle: inner.to_radians(),
                outer_angle: outer.to_radians(),
                shadows,
                range: light_range(at, range)?,
            });
            (light, shadow_settings(at, shadows, shadow.as_ref(), LightKind::Positional)?)
        }
        LightDesc::Environment { radiance, ref map, ref cube, intensity, rotation, sampling, image_based } => {
            let map_fields = EnvironmentMapFields { intensity, rotation, sampling, image_based };
            (environment(at, radiance, (map.as_deref(), cube.as_ref()), map_fields, scene_dir)?, None)
        }
        LightDesc::Directional { irradiance, shadows, ref shadow } => (
            ValidLight::Directional(DirectionalLight {
                irradiance: at.non_negative_rgb("light.irradiance", irradiance)?,
                shadows,
            }),
            shadow_settings(at, shadows, shadow.as_ref(), LightKind::Directional)?,
        ),
        LightDesc::Area { shadows, ref shadow } => {
            (ValidLight::Area(AreaLight { shadows }), shadow_settings(at, shadows, shadow.as_ref(), LightKind::Area)?)
        }
    })
}

/// The fields of `LightDesc::Environment` that only a map takes.
struct EnvironmentMapFields {
    intensity: Option<f32>,
    rotation: Option<f32>,
    sampling: Option<crate::light::EnvironmentSampling>,
    image_based: Option<ImageBasedSettings>,
}

/// A constant environment, a map or a cube map: one of the three, the maps' fields only with
/// a map.
fn environment(
    at: &At,
    radiance: Option<Rgb>,
    (map, cube): (Option<&str>, Option<&CubeFacesDesc>),
    fields: EnvironmentMapFields,
    scene_dir: &Path,
) -> Result<ValidLight, SceneError> {
    let EnvironmentMapFields { intensity, rotation, sampling, image_based } = fields;
    let existing = |field: &str, file: &str| {
        let path = scene_dir.join(file);
        if path.is_file() { Ok(path) } else { Err(at.err(field, format!("{} does not exist", path.display()))) }
    };
    let source = match (radiance, map, cube) {
        (Some(radiance), None, None) => {
            if intensity.is_some() || rotation.is_some() || sampling.is_some() || image_based.is_some() {
                return Err(
                    at.err("light", "intensity, rotation, sampling and image_based apply to an environment map only")
                );
            }
            let radiance = at.non_negative_rgb("light.radiance", radiance)?;
            return Ok(ValidLight::Environment(EnvironmentLight::constant(radiance)));
        }
        (None, Some(file), None) => MapFiles::Equirectangular(existing("light.map", file)?),
        (None, None, Some(faces)) => {
            let mut paths = Vec::with_capacity(6);
            for (name, file) in CUBE_FACES.iter().zip(faces.files()) {
                paths.push(existing(&format!("light.cube.{name}"), file)?);
            }
            MapFiles::Cube(paths.try_into().expect("six faces"))
        }
        (None, None, None) => {
            return Err(at.err(
                "light",
                "an environment needs a `radiance` (constant), a `map` (a file) or a `cube` (six files)",
            ));
        }
        _ => return Err(at.err("light", "an environment has one of `radiance`, `map` and `cube`")),
    };
    let intensity = intensity.map_or(Ok(1.0), |i| at.non_negative("light.intensity", i))?;
    let degrees = rotation.map_or(Ok(0.0), |r| at.finite("light.rotation", r))?;
    let rotation = glam::Quat::from_rotation_y(degrees.to_radians());
    let sampling = sampling.unwrap_or_default();
    let image_based = image_based.unwrap_or_default();
    let in_range = |field: &str, value: u32, range: std::ops::RangeInclusive<u32>| {
        if range.contains(&value) {
            Ok(())
        } else {
            Err(at.err(field, format!("{value} is outside {}…{}", range.start(), range.end())))
        }
    };
    in_range("light.image_based.resolution", image_based.resolution, ImageBasedSettings::RESOLUTIONS)?;
    in_range("light.image_based.samples", image_based.samples, ImageBasedSettings::SAMPLES)?;
    Ok(ValidLight::EnvironmentMap(EnvironmentMapFile { source, intensity, rotation, sampling, image_based }))
}

/// A range in metres (> 0), ∞ when not given.
fn light_range(at: &At, range: Option<f32>) -> Result<f32, SceneError> {
    range.map_or(Ok(f32::INFINITY), |r| at.positive("light.range", r))
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum LightKind {
    Positional,
    Directional,
    Area,
}

/// Defaults filled in and ranges checked; `None` when the light has no shadows.
fn shadow_settings(
    at: &At,
    shadows: bool,
    desc: Option<&ShadowDesc>,
    kind: LightKind,
) -> Result<Option<ShadowSettings>, SceneError> {
    if !shadows {
        return match desc {
            Some(_) => Err(at.err("light.shadow", "is given but `shadows` is false; add `shadows: true`")),
            None => Ok(None),
        };
    }
    let default_desc = ShadowDesc::default();
    let d = desc.unwrap_or(&default_desc);
    let mut s = ShadowSettings::default();
    if kind == LightKind::Area {
        s.filter = ShadowFilter::DEFAULT_PCSS;
    }
    if let Some(r) = d.resolution {
        let range = ShadowSettings::RESOLUTIONS;
        if !range.contains(&r) {
            let (lo, hi) = (range.start(), range.end());
            return Err(at.err("light.shadow.resolution", format!("must be in {lo}…{hi}, got {r}")));
        }
        s.resolution = r;
    }
    let taps = |field: &str, t: Option<u32>| match t {
        None => Ok(ShadowFilter::DEFAULT_TAPS),
        Some(t @ 1..=64) => Ok(t),
        Some(t) => Err(at.err(field, format!("must be in 1…64, got {t}"))),
    };
    match &d.filter {
        None => {}
        Some(ShadowFilterDesc::Hard) => s.filter = ShadowFilter::Hard,
        Some(ShadowFilterDesc::Pcf { taps: t, radius }) => {
            let radius = radius
                .map(|r| at.positive("light.shadow.filter.radius", r))
                .transpose()?
                .unwrap_or(ShadowFilter::DEFAULT_PCF_RADIUS);
            s.filter = ShadowFilter::Pcf { taps: taps("light.shadow.filter.taps", *t)?, radius };
        }
        Some(ShadowFilterDesc::Pcss { light_size, taps: t }) => {
            let light_size = light_size.map(|l| at.positive("light.shadow.filter.light_size", l)).transpose()?;
            if light_size.is_none() && kind != LightKind::Area {
                return Err(at.err(
                    "light.shadow.filter.light_size",
                    "is required for Pcss on point, spot and directional lights (diameter in metres; degrees for directional)",
                ));
            }
            s.filter = ShadowFilter::Pcss { light_size, taps: taps("light.shadow.filter.taps", *t)? };
        }
    }
    if let Some(b) = &d.bias {
        let non_negative = |field: &str, v: Option<f32>, default: f32| -> Result<f32, SceneError> {
            match v {
                None => Ok(default),
                Some(v) if at.finite(field, v)? >= 0.0 => Ok(v),
                Some(v) => Err(at.err(field, format!("must not be negative, got {v}"))),
            }
        };
        let defaults = ShadowBias::default();
        s.bias = ShadowBias {
            constant: non_negative("light.shadow.bias.constant", b.constant, defaults.constant)?,
            slope: non_negative("light.shadow.bias.slope", b.slope, defaults.slope)?,
            normal: non_negative("light.shadow.bias.normal", b.normal, defaults.normal)?,
        };
    }
    let cascade_fields = [d.cascades.is_some(), d.split_lambda.is_some(), d.max_distance.is_some(), d.blend.is_some()];
    if kind != LightKind::Directional && cascade_fields.iter().any(|&f| f) {
        return Err(
            at.err("light.shadow", "cascades, split_lambda, max_distance and blend apply to directional lights only")
        );
    }
    let mut c = CascadeSettings::default();
    if let Some(n) = d.cascades {
        if !(1..=4).contains(&n) {
            return Err(at.err("light.shadow.cascades", format!("must be in 1…4, got {n}")));
        }
        c.count = n;
    }
    if let Some(l) = d.split_lambda {
        c.split_lambda = at.unit("light.shadow.split_lambda", l)?;
    }
    c.max_distance = d.max_distance.map(|m| at.positive("light.shadow.max_distance", m)).transpose()?;
    if let Some(b) = d.blend {
        if !(0.0..=0.5).contains(&at.finite("light.shadow.blend", b)?) {
            return Err(at.err("light.shadow.blend", format!("must be in [0, 0.5], got {b}")));
        }
        c.blend = b;
    }
    s.cascades = c;
    Ok(Some(s))
}
