//! `candela info SCENE`: the entities by kind and the frame plan (each pass, where it runs or
//! why it is skipped).

use std::path::Path;

use bevy_ecs::prelude::*;
use candela_engine::assets::Assets;
use candela_engine::components::{
    Camera, ChildOf, DirectionalLight, Mesh3d, Name, PointLight, Spin, SpotLight, Transform,
};
use candela_engine::mesh::{Mesh, MeshRepairs};
use candela_systems::Error;

pub fn run(scene: &Path) -> Result<(), Error> {
    let mut engine = candela_systems::engine_for_scene_file(scene)?;
    let world = engine.world_mut();
    let entities = world.query::<&Name>().iter(world).count();
    let cameras = world.query::<&Camera>().iter(world).count();
    let meshes: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
    let triangles: usize = meshes.iter().map(|&h| world.resource::<Assets<Mesh>>().get(h).triangles().len()).sum();
    let points = world.query::<&PointLight>().iter(world).count();
    let spots = world.query::<&SpotLight>().iter(world).count();
    let dirs = world.query::<&DirectionalLight>().iter(world).count();
    let animated = world.query::<&Spin>().iter(world).count();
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
    println!("  casting shadows     {} light(s)", features.shadow_casting_lights);
    println!("  animated            {animated}");
    println!("numerical warnings:");
    let warnings = numerical_warnings(engine.world_mut());
    if warnings.iter().all(|(_, n)| *n == 0) {
        println!("  none");
    }
    for (what, n) in warnings.iter().filter(|(_, n)| *n > 0) {
        println!("  {n} {what}");
    }
    let estimate = candela_systems::memory::MemoryEstimate::of(engine.world_mut());
    println!("memory estimate (one raster frame): {}", candela_systems::memory::gib(estimate.total()));
    for item in &estimate.items {
        println!("  {:>10}  {}", candela_systems::memory::gib(item.bytes), item.what);
    }
    println!("frame plan:");
    print!("{}", engine.plan());
    Ok(())
}

/// What the first frame's report will warn of, found before any frame runs: the meshes'
/// repairs (`MeshRepairs`) summed over the entities that draw them, and entities that a zero
/// scale (theirs or an ancestor's) flattens.
fn numerical_warnings(world: &mut World) -> Vec<(&'static str, u64)> {
    let mut repairs = MeshRepairs::default();
    let handles: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
    for handle in handles {
        let r = world.resource::<Assets<Mesh>>().get(handle).repairs();
        repairs.zero_area_triangles += r.zero_area_triangles;
        repairs.normals_replaced += r.normals_replaced;
    }
    let mut placed = world.query_filtered::<Entity, With<Mesh3d>>();
    let flattened = placed
        .iter(world)
        .collect::<Vec<_>>()
        .into_iter()
        .filter(|&entity| {
            let mut cursor = Some(entity);
            while let Some(e) = cursor {
                if world.get::<Transform>(e).is_some_and(|t| t.scale.abs().min_element() == 0.0) {
                    return true;
                }
                cursor = world.get::<ChildOf>(e).map(|c| c.parent());
            }
            false
        })
        .count() as u64;
    let mut warnings = repairs.warnings().to_vec();
    warnings.push((candela_systems::transform::FLATTENED, flattened));
    warnings
}
