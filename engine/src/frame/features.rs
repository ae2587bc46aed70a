use bevy_ecs::resource::Resource;
use bevy_ecs::world::World;

use crate::assets::Assets;
use crate::components::{
    AreaLight, Camera, DirectionalLight, EnvironmentLight, Keyframes, Mesh3d, MeshMaterial, PointLight, Reference,
    Spin, SpotLight, Transform,
};
use crate::material::Material;
use crate::scene::SceneSettings;

/// What the scene calls for, so passes run only where they have work. Detected from the World
/// when a frame starts (cheap: a walk over a few component columns).
#[derive(Resource, Clone, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct SceneFeatures {
    /// Entities with a `Transform`.
    pub placed: usize,
    pub cameras: usize,
    pub meshes: usize,
    pub point_lights: usize,
    pub spot_lights: usize,
    pub directional_lights: usize,
    /// Lights (area lights included) with `shadows: true`, and environment maps' suns.
    pub shadow_casting_lights: usize,
    /// Mesh entities with an emissive material (area lights).
    pub emissive_meshes: usize,
    /// Mesh entities whose material reads a texture.
    pub textured_meshes: usize,
    /// Entities with an animation component.
    pub animated: usize,
    pub ambient: bool,
    /// Entities with an `EnvironmentLight`.
    pub environment_lights: usize,
    /// Cameras with a `Reference` (a traced reference is called for).
    pub references: usize,
}

impl SceneFeatures {
    pub fn detect(world: &mut World) -> SceneFeatures {
        let placed = world.query::<&Transform>().iter(world).count();
        let cameras = world.query::<&Camera>().iter(world).count();
        let meshes = world.query::<&Mesh3d>().iter(world).count();
        let points: Vec<bool> = world.query::<&PointLight>().iter(world).map(|l| l.shadows).collect();
        let spots: Vec<bool> = world.query::<&SpotLight>().iter(world).map(|l| l.shadows).collect();
        let dirs: Vec<bool> = world.query::<&DirectionalLight>().iter(world).map(|l| l.shadows).collect();
        let areas: Vec<bool> = world.query::<&AreaLight>().iter(world).map(|l| l.shadows).collect();
        let animated = world.query::<&Spin>().iter(world).count() + world.query::<&Keyframes>().iter(world).count();
        let environment_lights = world.query::<&EnvironmentLight>().iter(world).count();
        // A map's sun is a shadowed directional light in raster (`light::image_based::sun`).
        let suns = world
            .query::<&EnvironmentLight>()
            .iter(world)
            .filter(|l| l.map.as_ref().is_some_and(|m| l.image_based.sun_of(m).is_some()))
            .count();
        let references = world.query::<&Reference>().iter(world).count();
        let (emissive_meshes, textured_meshes) = match world.get_resource::<Assets<Material>>() {
            Some(_) => {
                let handles: Vec<_> = world.query::<(&Mesh3d, &MeshMaterial)>().iter(world).map(|(_, m)| m.0).collect();
                let materials = world.resource::<Assets<Material>>();
                let count = |f: fn(&Material) -> bool| handles.iter().filter(|&&h| f(materials.get(h))).count();
                (count(Material::is_emissive), count(Material::is_textured))
            }
            None => (0, 0),
        };
        let ambient = world.get_resource::<SceneSettings>().is_some_and(|s| s.ambient.max_element() > 0.0);
        SceneFeatures {
            placed,
            cameras,
            meshes,
            point_lights: points.len(),
            spot_lights: spots.len(),
            directional_lights: dirs.len(),
            shadow_casting_lights: points.iter().chain(&spots).chain(&dirs).chain(&areas).filter(|&&s| s).count()
                + suns,
            emissive_meshes,
            textured_meshes,
            animated,
            ambient,
            environment_lights,
            references,
        }
    }
}
