//! `candela info SCENE|FILE.glb`: the entities by kind (and the environment), each glTF file's
//! import report (counts of what was read, and what was skipped and why), the numerical
//! warnings, the memory estimate, the GPU adapters found, the backend and the frame plan (each
//! pass, where it runs or why it is skipped).

use std::path::Path;

use candela_engine::assets::Assets;
use candela_engine::backend::{AdapterSummary, BackendChoice, gpu};
use candela_engine::components::{Camera, DirectionalLight, EnvironmentLight, Mesh3d, Name, PointLight, SpotLight};
use candela_engine::mesh::Mesh;
use candela_systems::Error;

/// The scene's environment lights: none, constants (their radiance), or a map (its size, its
/// mean radiance and its sampling).
fn environment(world: &mut bevy_ecs::world::World) -> String {
    let lights: Vec<EnvironmentLight> = world.query::<&EnvironmentLight>().iter(world).cloned().collect();
    match lights.iter().find_map(|l| l.map.as_ref()) {
        Some(map) => {
            let (t, mean) = (map.texture(), map.mean_radiance());
            format!("map {}×{}, mean radiance {mean:.4}", t.width(), t.height())
        }
        None if lights.is_empty() => "none".into(),
        None => format!("constant {:.4}", lights.iter().map(|l| l.radiance).sum::<glam::Vec3>()),
    }
}

pub fn run(scene: &Path, backend: Option<BackendChoice>) -> Result<(), Error> {
    let mut engine = candela_systems::engine_for_scene_file(scene)?;
    let adapters: Vec<AdapterSummary> = gpu::adapters().iter().map(AdapterSummary::of).collect();
    candela_systems::use_backend(&mut engine, backend, 0)?;
    let world = engine.world_mut();
    let entities = world.query::<&Name>().iter(world).count();
    let cameras = world.query::<&Camera>().iter(world).count();
    let meshes: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
    let triangles: usize = meshes.iter().map(|&h| world.resource::<Assets<Mesh>>().get(h).triangles().len()).sum();
    let points = world.query::<&PointLight>().iter(world).count();
    let spots = world.query::<&SpotLight>().iter(world).count();
    let dirs = world.query::<&DirectionalLight>().iter(world).count();
    let materials = world.resource::<Assets<candela_engine::material::Material>>().len();
    println!("{}", scene.display());
    println!("  entities            {entities}");
    println!("  cameras             {cameras}");
    println!("  meshes              {} ({triangles} triangles)", meshes.len());
    println!("  materials           {materials}");
    println!("  point lights        {points}");
    println!("  spot lights         {spots}");
    println!("  directional lights  {dirs}");
    let features = world.resource::<candela_engine::SceneFeatures>().clone();
    println!("  area lights         {} emissive mesh(es)", features.emissive_meshes);
    println!("  environment         {}", environment(world));
    println!("  casting shadows     {} light(s)", features.shadow_casting_lights);
    let textures = world.resource::<Assets<candela_engine::texture::Texture>>().len();
    println!("  textures            {textures} ({} textured mesh(es))", features.textured_meshes);
    println!("  animated            {}", features.animated);
    if let Some(reports) = world.get_resource::<candela_engine::gltf::GltfReports>() {
        for report in &reports.0 {
            print!("glTF import: {report}");
        }
    }
    println!("numerical warnings:");
    let warnings = candela_systems::transform::placement_warnings(engine.world_mut()).map_err(Error::Invalid)?;
    if warnings.is_empty() {
        println!("  none");
    }
    for w in &warnings {
        println!("  {} {}", w.count, w.what);
    }
    let estimate = candela_systems::memory::MemoryEstimate::of(engine.world_mut());
    println!("memory estimate (one raster frame): {}", candela_systems::memory::gib(estimate.total()));
    for item in &estimate.items {
        println!("  {:>10}  {}", candela_systems::memory::gib(item.bytes), item.what);
    }
    println!("GPU adapters:");
    if adapters.is_empty() {
        println!("  none found");
    }
    for a in &adapters {
        let kind = if a.is_hardware() { "hardware" } else { "software" };
        println!("  {a} [{kind}]");
    }
    println!("backend: {}", engine.backend());
    engine.refresh_plan();
    println!("frame plan:");
    print!("{}", engine.plan());
    Ok(())
}
