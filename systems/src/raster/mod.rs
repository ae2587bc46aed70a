//! The `raster` pass: every camera's visible meshes drawn into its film.
//!
//! `clip`, `edge` and `msaa` are the backend-independent math (homogeneous clipping, fixed-point
//! edge functions with the fill rule, sample patterns); `cpu` is the tiled software rasterizer.

pub mod clip;
pub mod cpu;
pub mod edge;
pub mod msaa;

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::backend::CpuBackend;
use candela_engine::components::{
    Camera, CameraFilm, DirectionalLight, EnvironmentLight, GlobalTransform, Mesh3d, MeshMaterial, PointLight,
    Projection, SpotLight, VisibleEntities,
};
use candela_engine::frame::{FrameReport, FrameSet, PassInfo, PassTimer, SceneFeatures};
use candela_engine::light::{EmissiveTriangle, PunctualLight};
use candela_engine::material::Material;
use candela_engine::mesh::Mesh;
use candela_engine::scene::SceneSettings;
use candela_engine::{Engine, Plugin};

use self::cpu::shade::{Eye, Lighting};
use self::cpu::{Draw, RasterStats, View, rasterize};

#[derive(Debug, Clone, Copy, Default)]
pub struct RasterPlugin;

impl Plugin for RasterPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.add_pass(PassInfo { name: "raster", stage: FrameSet::Draw, needed: raster_needed }, draw_raster_frames);
    }
}

fn raster_needed(world: &World) -> Result<(), String> {
    if world.resource::<SceneFeatures>().cameras == 0 {
        Err("the scene has no camera".into())
    } else if world.get_resource::<crate::RenderMode>().is_some_and(|m| !m.raster) {
        Err("--mode trace".into())
    } else {
        Ok(())
    }
}

/// The camera's view for the rasterizer.
pub fn view_for(camera: &Camera, global: &GlobalTransform) -> View {
    let eye = match camera.projection {
        Projection::Perspective { .. } => Eye::Point(global.translation()),
        Projection::Orthographic { .. } => Eye::Direction(-global.forward()),
    };
    View {
        clip_from_world: camera.clip_from_world(global),
        width: camera.width,
        height: camera.height,
        msaa: camera.msaa,
        eye,
    }
}

/// Everything that lights a frame, as one system parameter.
#[derive(bevy_ecs::system::SystemParam)]
#[allow(missing_debug_implementations)] // Queries and resources have no useful Debug.
pub struct LightSources<'w, 's> {
    points: Query<'w, 's, (&'static PointLight, &'static GlobalTransform)>,
    spots: Query<'w, 's, (&'static SpotLight, &'static GlobalTransform)>,
    dirs: Query<'w, 's, (&'static DirectionalLight, &'static GlobalTransform)>,
    emitters: Query<'w, 's, (&'static Mesh3d, &'static MeshMaterial, &'static GlobalTransform)>,
    environments: Query<'w, 's, &'static EnvironmentLight>,
    meshes: Res<'w, Assets<Mesh>>,
    materials: Res<'w, Assets<Material>>,
    settings: Res<'w, SceneSettings>,
}

impl LightSources<'_, '_> {
    /// The frame's lights in world space: punctual lights, every triangle of every emissive
    /// mesh (lights shine into the view from outside it, so this ignores culling), and the
    /// ambient term.
    pub fn collect(&self) -> Lighting {
        let mut punctual: Vec<PunctualLight> =
            self.points.iter().map(|(l, g)| PunctualLight::from_point(l, g)).collect();
        punctual.extend(self.spots.iter().map(|(l, g)| PunctualLight::from_spot(l, g)));
        punctual.extend(self.dirs.iter().map(|(l, g)| PunctualLight::from_directional(l, g)));
        let mut area = Vec::new();
        for (mesh, material, global) in &self.emitters {
            let material = self.materials.get(material.0);
            if !material.is_emissive() {
                continue;
            }
            let mesh = self.meshes.get(mesh.0);
            let m = global.matrix();
            area.extend(mesh.triangles().iter().filter_map(|tri| {
                let vertices = tri.map(|i| m.transform_point3(mesh.positions()[i as usize]));
                EmissiveTriangle::new(vertices, material.emission, material.two_sided)
            }));
        }
        // A constant environment lights an unoccluded surface like ambient light of the same
        // radiance: exact for the diffuse part of convex objects (the white furnace).
        let environment: glam::Vec3 = self.environments.iter().map(|e| e.radiance).sum();
        Lighting { punctual, area, ambient: self.settings.ambient + environment }
    }
}

fn draw_raster_frames(
    mut cameras: Query<(&Camera, &GlobalTransform, &VisibleEntities, &mut CameraFilm)>,
    drawables: Query<(&Mesh3d, &MeshMaterial, &GlobalTransform)>,
    lights: LightSources,
    meshes: Res<Assets<Mesh>>,
    materials: Res<Assets<Material>>,
    backend: Res<CpuBackend>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    let lighting = lights.collect();
    let table: Vec<Material> = materials.iter().map(|(_, m)| *m).collect();
    let mut total = RasterStats::default();
    let mut views = 0;
    for (camera, global, visible, mut film) in &mut cameras {
        let draws: Vec<Draw> = visible
            .entities
            .iter()
            .filter_map(|&e| drawables.get(e).ok())
            .map(|(mesh, material, g)| Draw {
                mesh: meshes.get(mesh.0),
                material: material.0.index() as u32,
                world_from_local: g.matrix(),
            })
            .collect();
        let view = view_for(camera, global);
        let (image, stats) = backend.install(|| rasterize(&view, &draws, &table, &lighting));
        film.0 = image;
        views += 1;
        total.triangles_submitted += stats.triangles_submitted;
        total.triangles_rasterized += stats.triangles_rasterized;
        total.triangles_clipped += stats.triangles_clipped;
        total.triangles_backface_culled += stats.triangles_backface_culled;
        total.fragments += stats.fragments;
        total.samples += stats.samples;
    }
    report.ran(
        "raster",
        timer.ms(),
        &[
            ("views", views),
            ("triangles", total.triangles_submitted),
            ("triangles_rasterized", total.triangles_rasterized),
            ("triangles_clipped", total.triangles_clipped),
            ("triangles_backface_culled", total.triangles_backface_culled),
            ("fragments", total.fragments),
            ("samples", total.samples),
            ("area_light_triangles", lighting.area.len() as u64),
            ("punctual_lights", lighting.punctual.len() as u64),
        ],
    );
}
