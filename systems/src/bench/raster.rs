//! `candela bench raster`: a fixed workload, so the numbers compare with other rasterizers run
//! the same way on the same machine.
//!
//! The camera looks at the mesh's bounding-box centre from direction normalize(0.35, 0.3, 1.0),
//! up +Y, vertical fov 40°, square image, backed off until all eight bbox corners are inside the
//! frustum and then 5% further; near = 0.01·diagonal, far = 10·diagonal. One directional light
//! from normalize(−0.6, 1, 0.5); Blinn-Phong per pixel from interpolated smooth vertex normals
//! (diffuse 0.8 grey, specular 0.2, shininess 32, ambient 0.05); depth test; no back-face
//! culling. A frame is timed from the start of the raster pass to the resolved linear film.
//!
//! Given a scene (`.ron`) instead of a mesh, the scene's first camera is drawn as the scene
//! describes it, at `res` pixels wide (its aspect kept) and `msaa`, and `untextured` takes the
//! scene's textures off first: the textured scene against itself untextured.

use std::path::PathBuf;

use candela_engine::assets::Assets;
use candela_engine::components::{
    AntiAliasing, Camera, DirectionalLight, Fov, Mesh3d, MeshMaterial, Projection, Tonemap, Transform,
};
use candela_engine::frame::PassId;
use candela_engine::material::{BlinnPhong, Material, ShadingFrequency, Surface};
use candela_engine::math::Aabb;
use candela_engine::mesh::{Mesh, load_mesh_file};
use candela_engine::scene::SceneSettings;
use glam::Vec3;

use crate::error::Error;

#[derive(Clone, Debug)]
pub struct RasterBench {
    pub mesh: PathBuf,
    pub res: u32,
    pub msaa: u32,
    pub threads: usize,
    pub backend: candela_engine::backend::BackendChoice,
    pub frames: usize,
    /// For a scene: draw it with its materials' textures removed.
    pub untextured: bool,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct RasterBenchResult {
    pub mesh: String,
    pub triangles: usize,
    /// The image's width (and for a mesh its height), and its height.
    pub res: u32,
    pub height: u32,
    pub msaa: u32,
    pub threads: usize,
    /// The backend that drew the frames (`cpu`, or `wgpu` and the adapter).
    pub backend: String,
    pub frame_ms_min: f64,
    pub frame_ms_median: f64,
    pub frame_ms_max: f64,
    pub mtris_per_s: f64,
}

/// Where the benchmark camera stands for a mesh, and its clip planes.
#[derive(Clone, Copy, Debug)]
pub struct BenchCamera {
    pub placement: Transform,
    pub near: f32,
    pub far: f32,
}

/// The benchmark camera shared by `bench raster` and `bench rays`, for a mesh's bounds.
pub fn bench_camera(bounds: &Aabb, fov_y: f32) -> BenchCamera {
    let centre = bounds.center();
    let back = Vec3::new(0.35, 0.3, 1.0).normalize();
    let placement = Transform::try_look_at((centre + back).as_dvec3(), centre.as_dvec3(), Vec3::Y)
        .expect("the direction is not vertical");
    let right = placement.rotation * Vec3::X;
    let up = placement.rotation * Vec3::Y;
    let tan = (0.5 * fov_y).tan();
    // A corner c is inside when its lateral offsets fit within depth·tan(fov/2), with depth
    // = d − (c − centre)·back at camera distance d: solve for the smallest d per corner.
    let distance = bounds
        .corners()
        .iter()
        .map(|&c| {
            let v = c - centre;
            v.dot(back) + v.dot(right).abs().max(v.dot(up).abs()) / tan
        })
        .fold(0.0f32, f32::max)
        * 1.05;
    let diagonal = bounds.diagonal();
    let eye = centre + back * distance;
    let placement =
        Transform::try_look_at(eye.as_dvec3(), centre.as_dvec3(), Vec3::Y).expect("eye differs from centre");
    BenchCamera { placement, near: 0.01 * diagonal, far: 10.0 * diagonal }
}

pub fn run_raster_bench(config: &RasterBench) -> Result<RasterBenchResult, Error> {
    if config.mesh.extension().is_some_and(|e| e == "ron") || candela_engine::gltf::is_gltf_path(&config.mesh) {
        return run_scene_raster_bench(config);
    }
    let mesh = load_mesh_file(&config.mesh)?;
    let triangles = mesh.triangles().len();
    let bounds = mesh.aabb();
    let mut engine = crate::default_engine();
    crate::use_backend(&mut engine, Some(config.backend), config.threads)?;
    let fov = 40f32.to_radians();
    let BenchCamera { placement, near, far } = bench_camera(&bounds, fov);
    let world = engine.world_mut();
    world.insert_resource(SceneSettings { ambient: Vec3::splat(0.05), ..SceneSettings::default() });
    let mesh_handle = world.resource_mut::<Assets<Mesh>>().add(mesh);
    let surface =
        Surface::BlinnPhong(BlinnPhong { diffuse: Vec3::splat(0.8), specular: Vec3::splat(0.2), shininess: 32.0 });
    let material =
        world.resource_mut::<Assets<Material>>().add(Material::reflective(surface, true, ShadingFrequency::Phong));
    world.spawn((Transform::IDENTITY, Mesh3d(mesh_handle), MeshMaterial(material)));
    world.spawn((
        placement,
        Camera {
            projection: Projection::Perspective { fov: Fov::Vertical(fov), near, far },
            width: config.res,
            height: config.res,
            exposure: 0.0,
            tonemap: Tonemap::Aces,
            msaa: config.msaa,
            aa: AntiAliasing::None,
        },
    ));
    let towards_light = Vec3::new(-0.6, 1.0, 0.5).normalize();
    let light = Transform::try_look_at(glam::DVec3::ZERO, -towards_light.as_dvec3(), Vec3::Y).expect("not vertical");
    world.spawn((light, DirectionalLight { irradiance: Vec3::splat(3.0), shadows: false }));

    timed_frames(&mut engine, config, triangles, config.res)
}

/// A scene's first camera, drawn as the scene describes it (see the module doc).
fn run_scene_raster_bench(config: &RasterBench) -> Result<RasterBenchResult, Error> {
    let crate::SceneCamera { mut engine, camera } =
        crate::engine_and_first_camera(&config.mesh, config.threads, Some(config.backend))?;
    let world = engine.world_mut();
    if config.untextured {
        candela_engine::material::strip_textures(&mut world.resource_mut::<Assets<Material>>());
    }
    let mut c = world.get_mut::<Camera>(camera).expect("camera");
    let height = ((config.res as u64 * c.height as u64) / c.width as u64).max(1) as u32;
    (c.width, c.height, c.msaa) = (config.res, height, config.msaa);
    world.insert_resource(candela_engine::frame::RenderMode::default());
    let handles: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
    let meshes = world.resource::<Assets<Mesh>>();
    let triangles = handles.iter().map(|&h| meshes.get(h).triangles().len()).sum();
    timed_frames(&mut engine, config, triangles, height)
}

/// One warm-up frame, then `config.frames` timed ones.
fn timed_frames(
    engine: &mut candela_engine::Engine,
    config: &RasterBench,
    triangles: usize,
    height: u32,
) -> Result<RasterBenchResult, Error> {
    let first = engine.run_frame();
    Error::from_report(&first)?;
    let mut times: Vec<f64> = (0..config.frames.max(1))
        .map(|_| engine.run_frame().pass(PassId::Raster).and_then(|p| p.ms).ok_or(Error::PassDidNotRun(PassId::Raster)))
        .collect::<Result<_, _>>()?;
    let median = super::median(&mut times);
    Ok(RasterBenchResult {
        mesh: super::display_name(&config.mesh),
        triangles,
        res: config.res,
        height,
        msaa: config.msaa,
        threads: engine.world().resource::<candela_engine::backend::Backend>().threads(),
        backend: engine.backend().to_string(),
        frame_ms_min: times[0],
        frame_ms_median: median,
        frame_ms_max: times[times.len() - 1],
        mtris_per_s: triangles as f64 / (median * 1e-3) / 1e6,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use candela_engine::components::RenderOrigin;
    use candela_engine::math::{Frustum, perspective_reversed_z};

    #[test]
    fn bench_camera_sees_every_corner_with_margin() {
        let b = Aabb { min: Vec3::new(-0.1, 0.03, -0.06), max: Vec3::new(0.06, 0.19, 0.06) };
        let fov = 40f32.to_radians();
        let BenchCamera { placement: t, near, far } = bench_camera(&b, fov);
        let view = |t: &Transform| RenderOrigin::default().relative_affine(&t.to_affine()).inverse();
        let frustum = Frustum::from_clip_from_world(&(perspective_reversed_z(fov, 1.0, near, far) * view(&t)));
        assert!(b.corners().iter().all(|&c| frustum.contains_point(c)));
        // Without the 5% the closest corner touches the frustum; 2% closer must lose a corner.
        let centre = b.center().as_dvec3();
        let eye = centre + (t.translation - centre) * (0.98 / 1.05);
        let closer = Transform::try_look_at(eye, centre, Vec3::Y).unwrap();
        let frustum = Frustum::from_clip_from_world(&(perspective_reversed_z(fov, 1.0, near, far) * view(&closer)));
        assert!(!b.corners().iter().all(|&c| frustum.contains_point(c)));
    }
}
