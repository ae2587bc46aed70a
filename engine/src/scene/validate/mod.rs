//! Desc → checked component values. Everything a scene file can get wrong that parsing cannot
//! see is caught here, before the world is touched: non-finite numbers, sizes ≤ 0, zero
//! resolution, fields of view outside (0°, 180°), unknown names, hierarchy cycles, missing files.

//!
//! One file per kind of component, as in `desc`: `transform` (and spin), `camera` (and its
//! reference), `light` (and shadow settings), `mesh`, `material`; this file checks the scene as a
//! whole (names, parents, the hierarchy).

mod camera;
mod light;
mod material;
mod mesh;
mod transform;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};

use self::camera::{camera, reference};
use self::light::light;
use self::material::material;
pub use self::material::{TextureFile, ValidMaterial, ValidSource};
use self::mesh::mesh;
use self::transform::{spin, transform};
use super::SceneError;
use super::desc::*;
use crate::backend::BackendChoice;
use crate::components::{
    AreaLight, Camera, DirectionalLight, EnvironmentLight, PointLight, Reference, ShadowSettings, Spin, SpotLight,
    Transform,
};

/// The largest image side accepted: the rasterizer's fixed-point range is sized for it.
pub const MAX_RESOLUTION: u32 = 16384;

#[derive(Debug, Clone)]
pub struct ValidScene {
    pub path: PathBuf,
    pub time_step: f32,
    pub ambient: Vec3,
    pub backend: BackendChoice,
    pub materials: Vec<(String, ValidMaterial)>,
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
    /// A glTF scene spawned under the entity.
    pub gltf: Option<GltfSource>,
    pub spin: Option<Spin>,
    pub casts_shadows: bool,
    pub frustum_culling: bool,
}

#[derive(Debug, Clone)]
pub enum ValidLight {
    Point(PointLight),
    Spot(SpotLight),
    Directional(DirectionalLight),
    Environment(EnvironmentLight),
    /// An environment map, loaded when the scene is spawned.
    EnvironmentMap(EnvironmentMapFile),
    Area(AreaLight),
}

/// An environment map's files (checked to exist), its radiance scale and its turn about +y.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentMapFile {
    pub source: MapFiles,
    pub intensity: f32,
    pub rotation: glam::Quat,
    pub sampling: crate::light::EnvironmentSampling,
    pub image_based: crate::light::image_based::ImageBasedSettings,
}

/// An environment map's image, or a cube map's six (in `light::cube_map::CUBE_FACES`' order).
#[derive(Debug, Clone, PartialEq)]
pub enum MapFiles {
    Equirectangular(PathBuf),
    Cube([PathBuf; 6]),
}

/// A glTF file (checked to exist) and the scene of it to spawn.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GltfSource {
    pub path: PathBuf,
    pub scene: Option<String>,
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
    Icosphere {
        radius_bits: u32,
        levels: u32,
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

    fn non_negative(&self, field: &str, v: f32) -> Result<f32, SceneError> {
        if self.finite(field, v)? >= 0.0 { Ok(v) } else { Err(self.err(field, format!("must be at least 0, got {v}"))) }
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

    /// A direction, an angle triple or a local offset: finite, and within f32's range.
    fn vector(&self, field: &str, v: [f64; 3]) -> Result<Vec3, SceneError> {
        self.position(field, v)?;
        self.vec3(field, v.map(|c| c as f32))
    }

    /// A world position, kept in f64.
    fn position(&self, field: &str, v: [f64; 3]) -> Result<DVec3, SceneError> {
        for c in v {
            if !c.is_finite() {
                return Err(self.err(field, format!("must be a finite number, got {c}")));
            }
        }
        Ok(DVec3::from_array(v))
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
        materials.push((name.clone(), material(&at, m)?));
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
    // The first environment's entity, and whether it is a map.
    let mut first_environment: Option<(String, bool)> = None;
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
        // A camera or a light needs a frame to look or shine along; a mesh may be flattened.
        if (e.camera.is_some() || e.light.is_some() && e.mesh.is_none()) && transform.scale.abs().min_element() == 0.0 {
            return Err(at.err(
                "transform.scale",
                format!(
                    "a camera or a light cannot have a zero scale (it needs a frame to point along), got {}",
                    transform.scale
                ),
            ));
        }
        let (light, shadow) = match &e.light {
            Some(l) => {
                let (light, shadow) = light(&at, l, scene_dir)?;
                if let ValidLight::Environment(_) | ValidLight::EnvironmentMap(_) = light {
                    let map = matches!(light, ValidLight::EnvironmentMap(_));
                    match &first_environment {
                        Some((first, first_map)) if map || *first_map => {
                            return Err(at.err(
                                "light",
                                format!(
                                    "entity '{first}' is an environment already: a scene has one environment \
                                     map, or constant environments (which add), not both"
                                ),
                            ));
                        }
                        Some(_) => {}
                        None => first_environment = Some((e.name.clone(), map)),
                    }
                }
                if matches!(light, ValidLight::Area(_))
                    && !material.is_some_and(|m| materials[m].1.material.is_emissive())
                {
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
            gltf: e.gltf.as_ref().map(|g| gltf_source(&at, g, scene_dir)).transpose()?,
            spin: e.spin.as_ref().map(|s| spin(&at, s, transform.rotation)).transpose()?,
            casts_shadows: e.casts_shadows,
            frustum_culling: e.frustum_culling,
        });
    }
    check_hierarchy_is_acyclic(path, &entities)?;
    Ok(ValidScene { path: path.to_owned(), time_step, ambient, backend: desc.settings.backend, materials, entities })
}

fn gltf_source(at: &At, g: &GltfDesc, scene_dir: &Path) -> Result<GltfSource, SceneError> {
    let path = scene_dir.join(&g.file);
    if !crate::gltf::is_gltf_path(&path) {
        return Err(at.err("gltf.file", format!("'{}' is not a .gltf or .glb file", g.file)));
    }
    if !path.is_file() {
        return Err(at.err("gltf.file", format!("file '{}' not found (looked for {})", g.file, path.display())));
    }
    Ok(GltfSource { path, scene: g.scene.clone() })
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
