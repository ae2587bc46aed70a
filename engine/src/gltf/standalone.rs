//! A glTF file rendered on its own (`candela render FILE.glb`): its scene, its own cameras if it
//! has any, else one that frames its bounds, and its own lights if it has any, else
//! `DEFAULT_RIG` (punctual lights; light from the world is the environment's).

use std::path::Path;

use bevy_ecs::entity::Entity;
use bevy_ecs::world::World;
use glam::{DAffine3, DVec3, Vec3};

use super::{DEFAULT_WIDTH, GltfImport, import_gltf, spawn_gltf};
use crate::components::{
    AntiAliasing, Camera, DirectionalLight, Fov, Name, Projection, ShadowSettings, Tonemap, Transform,
};
use crate::math::Aabb;
use crate::scene::{SceneError, SceneSettings};

/// The lights a file without lights is lit by, as (name, where it shines from relative to the
/// bounds' centre in units of their radius, irradiance W·m⁻², shadows): a key light from above
/// front left casting shadows, and a fill light from the right, a third as bright, without.
pub const DEFAULT_RIG: [(&str, [f64; 3], f32, bool); 2] =
    [("key light", [-1.0, 2.0, 1.5], 3.0, true), ("fill light", [1.5, 0.5, 1.0], 1.0, false)];

/// The framing camera's vertical field of view (degrees) and the direction it looks from (the
/// file's front, +Z, a little above).
const FRAMING_FOV: f32 = 45.0;
const FRAMING_FROM: [f64; 3] = [0.0, 0.3, 1.0];

/// Whether `path` names a glTF file (`.gltf` or `.glb`, any case).
pub fn is_gltf_path(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Imports the glTF file at `path` (its default scene) and spawns it with a camera and lights
/// where it has none; on error the world is unchanged.
pub fn spawn_gltf_file(world: &mut World, path: &Path) -> Result<Vec<Entity>, SceneError> {
    let import = import_gltf(path, None).map_err(SceneError::Gltf)?;
    let (center, radius) = bounds(&import);
    let (cameras, lights) = (import.report.cameras, import.report.lights);
    let mut entities = spawn_gltf(world, import, None, "");
    let at = |from: [f64; 3], distance: f64| center + DVec3::from_array(from).normalize() * distance;
    if cameras == 0 {
        let distance = radius / (0.5 * FRAMING_FOV as f64).to_radians().sin();
        let eye = at(FRAMING_FROM, distance);
        let transform = Transform::try_look_at(eye, center, Vec3::Y).expect("the eye is off the centre");
        let camera = Camera {
            projection: Projection::Perspective {
                fov: Fov::Vertical(FRAMING_FOV.to_radians()),
                near: (0.5 * (distance - radius)) as f32,
                far: (2.0 * (distance + radius)) as f32,
            },
            width: DEFAULT_WIDTH,
            height: DEFAULT_WIDTH * 3 / 4,
            exposure: 0.0,
            tonemap: Tonemap::default(),
            msaa: 1,
            aa: AntiAliasing::None,
        };
        entities.push(world.spawn((Name::new("camera"), transform, camera)).id());
    }
    if lights == 0 {
        for (name, from, irradiance, shadows) in DEFAULT_RIG {
            let transform =
                Transform::try_look_at(at(from, radius), center, Vec3::Y).expect("the rig is off the centre");
            let light = DirectionalLight { irradiance: Vec3::splat(irradiance), shadows };
            let mut e = world.spawn((Name::new(name), transform, light));
            if shadows {
                e.insert(ShadowSettings::default());
            }
            entities.push(e.id());
        }
    }
    world.get_resource_or_insert_with(SceneSettings::default);
    Ok(entities)
}

/// The centre and radius of a sphere around the scene's meshes in world space (the unit sphere
/// for a scene without meshes).
fn bounds(import: &GltfImport) -> (DVec3, f64) {
    let mut world_from: Vec<DAffine3> = Vec::with_capacity(import.nodes.len());
    let mut aabb: Option<Aabb> = None;
    for node in &import.nodes {
        let local = node.transform.to_affine();
        let m = node.parent.map_or(local, |p| world_from[p] * local);
        world_from.push(m);
        let primitives = node.mesh.and_then(|i| import.meshes[i].as_ref()).into_iter().flatten();
        for (mesh, _) in primitives {
            let b = mesh.aabb();
            for corner in 0..8 {
                let pick = |bit: usize, lo: f32, hi: f32| (if corner & bit == 0 { lo } else { hi }) as f64;
                let local = DVec3::new(pick(1, b.min.x, b.max.x), pick(2, b.min.y, b.max.y), pick(4, b.min.z, b.max.z));
                let p = m.transform_point3(local).as_vec3();
                aabb = Some(match aabb {
                    Some(a) => Aabb { min: a.min.min(p), max: a.max.max(p) },
                    None => Aabb { min: p, max: p },
                });
            }
        }
    }
    match aabb {
        Some(a) => {
            let center = ((a.min + a.max) * 0.5).as_dvec3();
            let radius = (0.5 * (a.max - a.min).length() as f64).max(1e-6);
            (center, radius)
        }
        None => (DVec3::ZERO, 1.0),
    }
}
