use bevy_ecs::component::Component;
use glam::{Quat, Vec3};

use crate::assets::Handle;
use crate::light::EnvironmentMap;
use crate::light::image_based::ImageBasedSettings;
use crate::texture::Texture;

/// Asks for a path-traced reference of this camera's view every frame (the `trace` pass).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// Samples per pixel per frame (static scenes accumulate over frames).
    pub spp: u32,
    /// −1 unbounded, 1 emitters seen directly, 2 direct lighting, … (Mitsuba 3's convention).
    pub max_depth: i32,
    pub integrator: Integrator,
}

/// The light-transport estimator of a traced reference.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Integrator {
    /// Unidirectional path tracing with next-event estimation, MIS and Russian roulette.
    #[default]
    Path,
    /// Recursive mirror/glass rays with shadow rays at every hit; stops at rough surfaces.
    Whitted,
    /// Direct lighting only (the path integrator at max_depth 2).
    Direct,
}

/// Light arriving from every direction not blocked by the scene: a constant radiance
/// (W·sr⁻¹·m⁻²), or an equirectangular map oriented by the entity's rotation
/// (`light::environment`).
#[derive(Component, Clone, Debug)]
pub struct EnvironmentLight {
    /// The constant radiance; zero with a map.
    pub radiance: Vec3,
    pub map: Option<std::sync::Arc<EnvironmentMap>>,
    /// The map's image as a texture asset: in the GPU's texture pool with every other texture.
    pub texture: Option<Handle<Texture>>,
    /// The map's frame in the entity's (the scene's `rotation` about +y).
    pub map_rotation: Quat,
    /// How the rasterizers prepare the map (ignored for a constant).
    pub image_based: ImageBasedSettings,
}

impl EnvironmentLight {
    pub fn constant(radiance: Vec3) -> EnvironmentLight {
        EnvironmentLight {
            radiance,
            map: None,
            texture: None,
            map_rotation: Quat::IDENTITY,
            image_based: ImageBasedSettings::default(),
        }
    }

    /// `map`, its image the asset `texture`.
    pub fn map(map: EnvironmentMap, texture: Handle<Texture>, map_rotation: Quat) -> EnvironmentLight {
        EnvironmentLight {
            radiance: Vec3::ZERO,
            map: Some(std::sync::Arc::new(map)),
            texture: Some(texture),
            map_rotation,
            image_based: ImageBasedSettings::default(),
        }
    }
}
