//! Every raster scene of `scenes/` and `scenes/hard/` on the CPU and on each adapter: FLIP
//! between the two frames (as displayed: the camera's exposure and tonemap), its mean and its
//! 99th percentile, each within the scene's own bound in `BOUNDS`.
//!
//! The bounds are 3× the larger of the two adapters' measurements (lavapipe and llvmpipe GL,
//! Mesa 22.3.6, LLVM 15.0.6), with floors of 1e-4 (mean) and 1e-3 (percentile) where both
//! measured 0 (frames identical once quantised to 8 bits). GL is a little further off on
//! single-sampled scenes (cornell_box 0.0018 against Vulkan's 0.0003) because llvmpipe's GL
//! cannot render into `Rgba32Float`, so its frames go through `Rgba16Float`. A scene without a
//! bound fails: measure it and add it.

use candela_engine::components::Camera;
use candela_engine::frame::PassId;
use candela_engine::image::{Film, flip};
use candela_tests::gpu::{on_every_adapter, use_gpu};
use candela_tests::{engine, frame_on, repo_root};

/// One raster frame, whose raster pass (and shadow pass where the scene has shadows) ran on the
/// engine's backend.
fn frame_of(e: &mut candela_engine::Engine) -> Film {
    e.world_mut().insert_resource(candela_engine::frame::RenderMode::default());
    let backend = e.backend().kind();
    let shadows = e.refresh_plan().runs(PassId::Shadow);
    let passes: &[PassId] = if shadows { &[PassId::Shadow, PassId::Raster] } else { &[PassId::Raster] };
    frame_on(e, backend, passes);
    let camera = e.cameras()[0];
    e.frame(camera).expect("a film").clone()
}

/// Takes the cameras' `Reference`s away: a scene that asks for a traced reference would trace
/// it every frame beside the raster one, which this test does not compare (on a software
/// adapter, minutes of the CI run for `furnace.ron` and the environment scenes).
fn without_references(e: &mut candela_engine::Engine) {
    use candela_engine::components::Reference;
    let world = e.world_mut();
    let cameras: Vec<_> =
        world.query_filtered::<bevy_ecs::entity::Entity, bevy_ecs::query::With<Reference>>().iter(world).collect();
    for camera in cameras {
        world.entity_mut(camera).remove::<Reference>();
    }
    e.refresh_plan();
}

/// `many_instances.ron` at a size a software adapter draws in seconds: the thirty-two
/// instances keep sharing one mesh, a 4-level icosphere (5120 triangles) instead of 7 levels.
fn coarse_instances(e: &mut candela_engine::Engine) {
    use candela_engine::components::{Mesh3d, Name};
    let world = e.world_mut();
    let coarse = world
        .resource_mut::<candela_engine::assets::Assets<candela_engine::mesh::Mesh>>()
        .add(candela_engine::mesh::icosphere(1.0, 4));
    for (name, mut mesh) in world.query::<(&Name, &mut Mesh3d)>().iter_mut(world) {
        if name.as_str().starts_with("ball_") {
            mesh.0 = coarse;
        }
    }
}

fn flip_of(scene: &str, gpu: &std::sync::Arc<candela_engine::backend::GpuContext>) -> candela_engine::image::FlipError {
    let path = repo_root().join(scene);
    let shrink = scene.ends_with("many_instances.ron") && !gpu.summary.is_hardware();
    let load = || {
        let mut e = engine(&path);
        if shrink {
            coarse_instances(&mut e);
        }
        without_references(&mut e);
        e
    };
    let mut cpu = load();
    let reference = frame_of(&mut cpu);
    let mut on_gpu = load();
    use_gpu(&mut on_gpu, gpu);
    assert_eq!(on_gpu.backend().kind(), candela_engine::backend::BackendKind::Wgpu);
    let test = frame_of(&mut on_gpu);
    let first = on_gpu.cameras()[0];
    let camera = on_gpu.world().get::<Camera>(first).expect("a camera").clone();
    flip(&reference, &test, camera.exposure, camera.tonemap)
}

/// The `q`-quantile of a FLIP map's pixels.
fn quantile(error: &candela_engine::image::FlipError, q: f64) -> f32 {
    let mut v = error.per_pixel.clone();
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

/// Every scene that draws a raster frame: `scenes/*.ron` and `scenes/hard/*.ron`.
fn raster_scenes() -> Vec<String> {
    let mut scenes = Vec::new();
    for dir in ["scenes", "scenes/hard"] {
        for entry in std::fs::read_dir(repo_root().join(dir)).expect("scenes") {
            let name = entry.expect("entry").file_name().to_string_lossy().into_owned();
            if name.ends_with(".ron") {
                scenes.push(format!("{dir}/{name}"));
            }
        }
    }
    scenes.sort();
    scenes
}

/// (scene, mean FLIP bound, 99th-percentile bound); measured (the larger adapter) in comments.
#[rustfmt::skip]
const BOUNDS: &[(&str, f32, f32)] = &[
    ("scenes/aa_edges.ron", 1e-4, 1e-3),                      // 0, 0
    ("scenes/bunny.ron", 0.008, 0.1),                         // 0.00263, 0.0337
    ("scenes/cornell_box.ron", 0.0053, 0.029),                // 0.00175, 0.0096
    ("scenes/cornell_spheres.ron", 0.0063, 0.031),            // 0.00210, 0.0102
    ("scenes/env_spheres.ron", 0.0054, 0.033),                // 0.00171, 0.0110 (image-based lighting, the sun and its glint)
    ("scenes/env_studio.ron", 0.0043, 0.037),                 // 0.00146, 0.0119
    ("scenes/furnace.ron", 1e-4, 1e-3),                       // 0, 0
    ("scenes/lights.ron", 0.009, 0.068),                      // 0.00300, 0.0226
    ("scenes/materials_textured.ron", 0.0031, 0.034),         // 0.00104, 0.0113
    ("scenes/shadows_point.ron", 0.0113, 0.094),              // 0.00377, 0.0312
    ("scenes/shadows_spot.ron", 0.0098, 0.085),               // 0.00326, 0.0281
    ("scenes/spinning_hierarchy.ron", 0.0056, 0.059),         // 0.00184, 0.0194
    ("scenes/textured.ron", 0.0029, 0.033),                   // 0.00095, 0.0110 (gpu::textures)
    ("scenes/hard/camera_inside_box.ron", 0.00075, 0.021),    // 0.00025, 0.0068
    ("scenes/hard/clip_extremes.ron", 0.0103, 0.185),         // 0.00343, 0.0616
    ("scenes/hard/dark_lights.ron", 0.00093, 0.023),          // 0.00031, 0.0074
    ("scenes/hard/degenerate_geometry.ron", 0.0039, 0.048),   // 0.00130, 0.0157
    ("scenes/hard/far_from_origin.ron", 0.0089, 0.152),       // 0.00296, 0.0505
    ("scenes/hard/glass_slab_stack.ron", 1e-4, 1e-3),         // 0, 0
    ("scenes/hard/grazing_lights.ron", 0.0039, 0.029),        // 0.00127, 0.0095
    ("scenes/hard/index_matched_furnace.ron", 1e-4, 1e-3),    // 0, 0
    ("scenes/hard/light_inside_box.ron", 1e-4, 1e-3),         // 0, 0
    ("scenes/hard/many_instances.ron", 0.0036, 0.037),        // 0.00120, 0.0122 (coarse instances)
    ("scenes/hard/mirrored_and_flattened.ron", 0.0031, 0.028),// 0.00102, 0.0092
    ("scenes/hard/orthographic_extremes.ron", 0.0115, 0.152), // 0.00382, 0.0504
    ("scenes/hard/scaled_root_huge.ron", 0.0034, 0.026),      // 0.00111, 0.0085
    ("scenes/hard/scaled_root_tiny.ron", 0.0034, 0.026),      // 0.00111, 0.0085
    ("scenes/hard/scaled_shadows.ron", 0.0048, 0.030),        // 0.00160, 0.0098
    ("scenes/hard/white_furnace.ron", 0.0076, 0.244),         // 0.00252, 0.0813
];

#[test]
fn raster_scenes_match_the_cpu() {
    on_every_adapter("raster parity", |gpu| {
        for scene in raster_scenes() {
            let start = std::time::Instant::now();
            let error = flip_of(&scene, gpu);
            let (f, p99) = (error.mean, quantile(&error, 0.99));
            println!("  {scene}: mean FLIP {f:.5}, 99th percentile {p99:.4} ({:.1} s)", start.elapsed().as_secs_f32());
            let &(_, mean_bound, p99_bound) = BOUNDS
                .iter()
                .find(|(name, ..)| *name == scene)
                .unwrap_or_else(|| panic!("{scene} has no parity bound: measure it and add it to BOUNDS"));
            assert!(
                f <= mean_bound && p99 <= p99_bound,
                "{scene} on {}: mean FLIP {f}, 99th percentile {p99}",
                gpu.summary
            );
        }
    });
}
