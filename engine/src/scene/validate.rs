//! Desc → checked component values. Everything a scene file can get wrong that parsing cannot
//! see is caught here, before the world is touched: non-finite numbers, sizes ≤ 0, zero
//! resolution, fields of view outside (0°, 180°), unknown names, hierarchy cycles, missing files.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{EulerRot, Mat4, Quat, Vec3, Vec4};

use super::SceneError;
use super::desc::*;
use crate::components::{
    AntiAliasing, AreaLight, Camera, CascadeSettings, DirectionalLight, EnvironmentLight, Fov, PointLight, Projection,
    Reference, ShadowBias, ShadowFilter, ShadowSettings, Spin, SpotLight, Transform,
};
use crate::material::microfacet::Ggx;
use crate::material::{BlinnPhong, Conductor, Dielectric, Diffuse, Material, Pbr, ShadingFrequency, Surface};

fn iso(alpha: f32) -> Ggx {
    Ggx { alpha_x: alpha, alpha_y: alpha }
}

/// The largest image side accepted: the rasterizer's fixed-point range is sized for it.
pub const MAX_RESOLUTION: u32 = 16384;

#[derive(Debug, Clone)]
pub struct ValidScene {
    pub path: PathBuf,
    pub time_step: f32,
    pub ambient: Vec3,
    pub materials: Vec<(String, Material)>,
    pub entities: Vec<ValidEntity>,
}

#[derive(Debug, Clone)]
pub struct ValidEntity {
    pub name: String,
    /// Index into `ValidScene::entities`.
    pub parent: Option<usize>,
    pub transform: Transform,
    pub camera: Option<Camera>,
    pub reference: Option<Reference>,
    pub light: Option<ValidLight>,
    /// Shadow-map settings of a light with shadows on.
    pub shadow: Option<ShadowSettings>,
    pub mesh: Option<MeshSource>,
    /// Index into `ValidScene::materials`.
    pub material: Option<usize>,
    pub spin: Option<Spin>,
    pub casts_shadows: bool,
    pub frustum_culling: bool,
}

#[derive(Debug, Clone, Copy)]
pub enum ValidLight {
    Point(PointLight),
    Spot(SpotLight),
    Directional(DirectionalLight),
    Environment(EnvironmentLight),
    Area(AreaLight),
}

/// Where a mesh comes from; equal sources share one asset.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum MeshSource {
    Quad,
    Cube,
    /// Centre and radius as f32 bits so the source can be a hash key.
    Sphere {
        center_bits: [u32; 3],
        radius_bits: u32,
        subdivisions: u32,
    },
    File(PathBuf),
}

/// A checker bound to one location ("entity 'floor'") that turns failed checks into errors.
struct At<'a> {
    path: &'a Path,
    location: String,
}

impl At<'_> {
    fn err(&self, field: &str, message: impl Into<String>) -> SceneError {
        SceneError::invalid(self.path, self.location.clone(), field, message)
    }

    fn finite(&self, field: &str, v: f32) -> Result<f32, SceneError> {
        if v.is_finite() { Ok(v) } else { Err(self.err(field, format!("must be a finite number, got {v}"))) }
    }

    fn positive(&self, field: &str, v: f32) -> Result<f32, SceneError> {
        if self.finite(field, v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.err(field, format!("must be greater than 0, got {v}")))
        }
    }

    fn unit(&self, field: &str, v: f32) -> Result<f32, SceneError> {
        if (0.0..=1.0).contains(&self.finite(field, v)?) {
            Ok(v)
        } else {
            Err(self.err(field, format!("must be in [0, 1], got {v}")))
        }
    }

    fn vec3(&self, field: &str, v: [f32; 3]) -> Result<Vec3, SceneError> {
        for c in v {
            self.finite(field, c)?;
        }
        Ok(Vec3::from_array(v))
    }

    fn non_negative_rgb(&self, field: &str, v: Rgb) -> Result<Vec3, SceneError> {
        let c = self.vec3(field, v.0)?;
        if c.min_element() < 0.0 {
            return Err(self.err(field, format!("must not be negative, got {:?}", v.0)));
        }
        Ok(c)
    }
}

pub fn validate(path: &Path, desc: &SceneDesc) -> Result<ValidScene, SceneError> {
    let settings = At { path, location: "settings".into() };
    let time_step = settings.positive("time_step", desc.settings.time_step)?;
    let ambient = settings.non_negative_rgb("ambient", desc.settings.ambient)?;

    let mut materials = Vec::with_capacity(desc.materials.len());
    for (name, m) in &desc.materials {
        let at = At { path, location: format!("material '{name}'") };
        materials.push((name.clone(), material(&at, m, true)?));
    }
    let material_index: HashMap<&str, usize> =
        materials.iter().enumerate().map(|(i, (n, _))| (n.as_str(), i)).collect();

    let mut entity_index = HashMap::new();
    for (i, e) in desc.entities.iter().enumerate() {
        let at = At { path, location: format!("entity #{i}") };
        if e.name.trim().is_empty() {
            return Err(at.err("name", "must not be empty"));
        }
        if entity_index.insert(e.name.as_str(), i).is_some() {
            return Err(At { path, location: format!("entity '{}'", e.name) }
                .err("name", "is used by an earlier entity; names must be unique"));
        }
    }

    let scene_dir = path.parent().unwrap_or(Path::new("."));
    let mut entities = Vec::with_capacity(desc.entities.len());
    for e in &desc.entities {
        let at = At { path, location: format!("entity '{}'", e.name) };
        let parent = match &e.parent {
            None => None,
            Some(p) => Some(*entity_index.get(p.as_str()).ok_or_else(|| {
                at.err("parent", format!("no entity is named '{p}'; known: {}", known(entity_index.keys().copied())))
            })?),
        };
        let material = match (&e.material, &e.mesh) {
            (Some(m), Some(_)) => Some(*material_index.get(m.as_str()).ok_or_else(|| {
                at.err(
                    "material",
                    format!("no material is named '{m}'; known: {}", known(material_index.keys().copied())),
                )
            })?),
            (Some(_), None) => {
                return Err(at.err("material", "is given but the entity has no mesh"));
            }
            (None, Some(_)) => {
                return Err(at.err("material", "is required for an entity with a mesh"));
            }
            (None, None) => None,
        };
        let transform = transform(&at, &e.transform)?;
        let (light, shadow) = match &e.light {
            Some(l) => {
                let (light, shadow) = light(&at, l)?;
                if matches!(light, ValidLight::Area(_)) && !material.is_some_and(|m| materials[m].1.is_emissive()) {
                    return Err(at.err("light", "an Area light needs a mesh with an emissive material"));
                }
                (Some(light), shadow)
            }
            None => (None, None),
        };
        entities.push(ValidEntity {
            name: e.name.clone(),
            parent,
            transform,
            camera: e.camera.as_ref().map(|c| camera(&at, c)).transpose()?,
            reference: e.camera.as_ref().and_then(|c| c.reference.as_ref()).map(|r| reference(&at, r)).transpose()?,
            light,
            shadow,
            mesh: e.mesh.as_ref().map(|m| mesh(&at, m, scene_dir)).transpose()?,
            material,
            spin: e.spin.as_ref().map(|s| spin(&at, s, transform.rotation)).transpose()?,
            casts_shadows: e.casts_shadows,
            frustum_culling: e.frustum_culling,
        });
    }
    check_hierarchy_is_acyclic(path, &entities)?;
    Ok(ValidScene { path: path.to_owned(), time_step, ambient, materials, entities })
}

fn known<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let mut names: Vec<_> = names.map(|n| format!("'{n}'")).collect();
    names.sort();
    if names.is_empty() { "none".into() } else { names.join(", ") }
}

fn check_hierarchy_is_acyclic(path: &Path, entities: &[ValidEntity]) -> Result<(), SceneError> {
    for (start, e) in entities.iter().enumerate() {
        let mut steps = 0;
        let mut cursor = e.parent;
        while let Some(p) = cursor {
            steps += 1;
            if p == start || steps > entities.len() {
                let at = At { path, location: format!("entity '{}'", e.name) };
                return Err(at.err("parent", "the parent chain leads back to this entity (a cycle in the hierarchy)"));
            }
            cursor = entities[p].parent;
        }
    }
    Ok(())
}

fn transform(at: &At, t: &TransformDesc) -> Result<Transform, SceneError> {
    match t {
        TransformDesc::Identity => Ok(Transform::IDENTITY),
        TransformDesc::Trs { translation, rotation, scale } => {
            let translation =
                translation.map(|v| at.vec3("transform.translation", v.0)).transpose()?.unwrap_or(Vec3::ZERO);
            let rotation = match rotation {
                None => Quat::IDENTITY,
                Some(RotationDesc::Euler(v)) => {
                    let d = at.vec3("transform.rotation", v.0)?;
                    let r = d * (std::f32::consts::PI / 180.0);
                    Quat::from_euler(EulerRot::ZYX, r.z, r.y, r.x)
                }
                Some(RotationDesc::AxisAngle { axis, degrees }) => {
                    let axis = at.vec3("transform.rotation.axis", axis.0)?;
                    let axis = axis
                        .try_normalize()
                        .ok_or_else(|| at.err("transform.rotation.axis", "must not be the zero vector"))?;
                    Quat::from_axis_angle(axis, at.finite("transform.rotation.degrees", *degrees)?.to_radians())
                }
                Some(RotationDesc::Quaternion(q)) => {
                    let q = Vec4::from_array(q.0);
                    if !q.is_finite() || q.length() < 1e-6 {
                        return Err(at.err("transform.rotation", "must be a finite, non-zero quaternion (x, y, z, w)"));
                    }
                    Quat::from_vec4(q.normalize())
                }
            };
            let scale = scale.map(|s| at.vec3("transform.scale", s.0)).transpose()?.unwrap_or(Vec3::ONE);
            if scale.min_element() <= 0.0 {
                return Err(at.err(
                    "transform.scale",
                    format!("every component must be greater than 0 (mirroring is not supported), got {scale}"),
                ));
            }
            Ok(Transform { translation, rotation, scale })
        }
        TransformDesc::Matrix(rows) => {
            if rows.len() != 4 {
                return Err(at.err("transform", format!("a matrix has 4 rows of 4 numbers, got {} rows", rows.len())));
            }
            let m = Mat4::from_cols_array_2d(&[rows[0].0, rows[1].0, rows[2].0, rows[3].0]).transpose();
            let t = Transform::try_from_matrix(m).map_err(|e| at.err("transform", e.to_string()))?;
            if t.scale.min_element() <= 0.0 {
                return Err(at.err("transform", "the matrix mirrors (negative determinant), which is not supported"));
            }
            Ok(t)
        }
        TransformDesc::LookAt { eye, target, up } => {
            let eye = at.vec3("transform.eye", eye.0)?;
            let target = at.vec3("transform.target", target.0)?;
            let up = up.map(|u| at.vec3("transform.up", u.0)).transpose()?.unwrap_or(Vec3::Y);
            Transform::try_look_at(eye, target, up).ok_or_else(|| {
                at.err("transform", "look_at needs eye ≠ target and `up` not parallel to the view direction")
            })
        }
    }
}

fn camera(at: &At, c: &CameraDesc) -> Result<Camera, SceneError> {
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

fn reference(at: &At, r: &ReferenceDesc) -> Result<Reference, SceneError> {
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

fn light(at: &At, l: &LightDesc) -> Result<(ValidLight, Option<ShadowSettings>), SceneError> {
    Ok(match *l {
        LightDesc::Point { intensity, shadows, ref shadow } => (
            ValidLight::Point(PointLight { intensity: at.non_negative_rgb("light.intensity", intensity)?, shadows }),
            shadow_settings(at, shadows, shadow.as_ref(), LightKind::Positional)?,
        ),
        LightDesc::Spot { intensity, inner_angle, outer_angle, shadows, ref shadow } => {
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
            });
            (light, shadow_settings(at, shadows, shadow.as_ref(), LightKind::Positional)?)
        }
        LightDesc::Environment { radiance } => (
            ValidLight::Environment(EnvironmentLight { radiance: at.non_negative_rgb("light.radiance", radiance)? }),
            None,
        ),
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

fn mesh(at: &At, m: &MeshDesc, scene_dir: &Path) -> Result<MeshSource, SceneError> {
    Ok(match m {
        MeshDesc::Quad => MeshSource::Quad,
        MeshDesc::Cube => MeshSource::Cube,
        MeshDesc::Sphere { radius, center, subdivisions } => {
            let radius = at.positive("mesh.radius", *radius)?;
            let center = center.map(|c| at.vec3("mesh.center", c.0)).transpose()?.unwrap_or(Vec3::ZERO);
            if *subdivisions > 8 {
                return Err(at.err("mesh.subdivisions", format!("must be 0…8, got {subdivisions}")));
            }
            MeshSource::Sphere {
                center_bits: center.to_array().map(f32::to_bits),
                radius_bits: radius.to_bits(),
                subdivisions: *subdivisions,
            }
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

fn material(at: &At, m: &MaterialDesc, allow_emission: bool) -> Result<Material, SceneError> {
    Ok(match m {
        MaterialDesc::Diffuse { albedo, two_sided, shading } => Material::reflective(
            Surface::Diffuse(Diffuse { albedo: at.non_negative_rgb("albedo", *albedo)? }),
            *two_sided,
            *shading,
        ),
        MaterialDesc::BlinnPhong { diffuse, specular, shininess, two_sided, shading } => Material::reflective(
            Surface::BlinnPhong(BlinnPhong {
                diffuse: at.non_negative_rgb("diffuse", *diffuse)?,
                specular: at.non_negative_rgb("specular", *specular)?,
                shininess: at.positive("shininess", *shininess)?,
            }),
            *two_sided,
            *shading,
        ),
        MaterialDesc::Conductor { eta, k, alpha, roughness, alpha_x, alpha_y, two_sided } => {
            let ggx = match (alpha, roughness, alpha_x, alpha_y) {
                (None, None, None, None) => Ggx { alpha_x: 0.0, alpha_y: 0.0 },
                (Some(a), None, None, None) => iso(at.unit("alpha", *a)?),
                (None, Some(r), None, None) => iso(at.unit("roughness", *r)?.powi(2)),
                (None, None, Some(x), Some(y)) => {
                    Ggx { alpha_x: at.unit("alpha_x", *x)?, alpha_y: at.unit("alpha_y", *y)? }
                }
                _ => return Err(at.err("alpha", "give one of `alpha`, `roughness`, or both `alpha_x` and `alpha_y`")),
            };
            Material::reflective(
                Surface::Conductor(Conductor {
                    eta: at.non_negative_rgb("eta", *eta)?,
                    k: at.non_negative_rgb("k", *k)?,
                    ggx,
                }),
                *two_sided,
                ShadingFrequency::Phong,
            )
        }
        MaterialDesc::Dielectric { ior, alpha, roughness } => {
            let ggx = match (alpha, roughness) {
                (None, None) => iso(0.0),
                (Some(a), None) => iso(at.unit("alpha", *a)?),
                (None, Some(r)) => iso(at.unit("roughness", *r)?.powi(2)),
                _ => return Err(at.err("alpha", "give `alpha` or `roughness`, not both")),
            };
            Material::reflective(
                Surface::Dielectric(Dielectric { ior: at.positive("ior", *ior)?, ggx }),
                true,
                ShadingFrequency::Phong,
            )
        }
        MaterialDesc::Pbr { base_color, metallic, roughness, two_sided, shading } => Material::reflective(
            Surface::Pbr(Pbr {
                base_color: at.non_negative_rgb("base_color", *base_color)?,
                metallic: at.unit("metallic", *metallic)?,
                roughness: at.unit("roughness", *roughness)?,
            }),
            *two_sided,
            *shading,
        ),
        MaterialDesc::Emissive { radiance, surface, two_sided } => {
            if !allow_emission {
                return Err(at.err("surface", "an Emissive material cannot be the surface of another"));
            }
            let base = match surface {
                Some(s) => material(at, s, false)?,
                None => Material::reflective(Surface::Black, false, ShadingFrequency::default()),
            };
            Material {
                emission: at.non_negative_rgb("radiance", *radiance)?,
                two_sided: *two_sided || base.two_sided,
                ..base
            }
        }
    })
}

fn spin(at: &At, s: &SpinDesc, start: Quat) -> Result<Spin, SceneError> {
    let axis = at
        .vec3("spin.axis", s.axis.0)?
        .try_normalize()
        .ok_or_else(|| at.err("spin.axis", "must not be the zero vector"))?;
    let rate = at.finite("spin.degrees_per_second", s.degrees_per_second)?.to_radians();
    Ok(Spin { axis, rate, start })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_degrees_rotate_x_then_y_then_z() {
        let at = At { path: Path::new("t.ron"), location: "test".into() };
        let t = transform(
            &at,
            &TransformDesc::Trs {
                translation: None,
                rotation: Some(RotationDesc::Euler(V3([90.0, 90.0, 0.0]))),
                scale: None,
            },
        )
        .unwrap();
        // Rx(90°) takes +Y to +Z, then Ry(90°) takes +Z to +X.
        assert!((t.rotation * Vec3::Y - Vec3::X).length() < 1e-6);
    }
}
