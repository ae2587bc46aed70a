//! Every raster scene of `scenes/` and `scenes/hard/` on the CPU and on each adapter: mean FLIP
//! between the two frames (as displayed: the camera's exposure and tonemap) at most 0.02.
//!
//! Measured (lavapipe and llvmpipe, Mesa 22.3.6): every scene ≤ 0.004 on both. GL is a little
//! further off on single-sampled scenes (cornell_box 0.0018 against Vulkan's 0.0003) because
//! llvmpipe's GL cannot render into `Rgba32Float`, so its frames go through `Rgba16Float`.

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

fn mean_flip(scene: &str, gpu: &std::sync::Arc<candela_engine::backend::GpuContext>) -> f32 {
    let path = repo_root().join(scene);
    let shrink = scene.ends_with("many_instances.ron") && !gpu.summary.is_hardware();
    let load = || {
        let mut e = engine(&path);
        if shrink {
            coarse_instances(&mut e);
        }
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
    flip(&reference, &test, camera.exposure, camera.tonemap).mean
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

#[test]
fn raster_scenes_match_the_cpu() {
    on_every_adapter("raster parity", |gpu| {
        for scene in raster_scenes() {
            let start = std::time::Instant::now();
            let f = mean_flip(&scene, gpu);
            println!("  {scene}: mean FLIP {f:.4} ({:.1} s)", start.elapsed().as_secs_f32());
            assert!(f <= 0.02, "{scene} on {}: mean FLIP {f}", gpu.summary);
        }
    });
}
