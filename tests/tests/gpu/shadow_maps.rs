//! The shadow pass on wgpu against the CPU's: the same maps (spot, cube faces, cascades, area
//! lights), texel by texel. Coverage follows each rasterizer's own fill rule, so texels along a
//! caster's silhouette may be covered by one and not the other (or by the caster in front in one
//! and the surface behind it in the other); where both see the same surface they store the same
//! depth along the texel's ray.

use candela_engine::backend::BackendKind;
use candela_engine::frame::PassId;
use candela_engine::shadow::{DepthMap, ShadowMaps};
use candela_tests::gpu::{on_every_adapter, use_gpu};
use candela_tests::{engine, repo_root};

/// Every map of the scene after one frame, lights and cameras in a fixed order.
fn maps_of(e: &mut candela_engine::Engine) -> Vec<DepthMap> {
    let camera = e.cameras()[0];
    let lights = e.world().resource::<candela_engine::light::SceneLights>().clone();
    let maps = e.world().resource::<ShadowMaps>();
    let entities = lights.punctual.iter().map(|p| p.entity).chain(lights.emitters.iter().map(|e| e.entity));
    entities.filter_map(|l| maps.get(l, camera)).flat_map(|s| s.layout.maps().cloned().collect::<Vec<_>>()).collect()
}

#[test]
fn gpu_shadow_maps_match_the_cpu_ones() {
    on_every_adapter("shadow maps", |gpu| {
        for scene in ["scenes/shadows_spot.ron", "scenes/shadows_point.ron", "scenes/hard/scaled_shadows.ron"] {
            let path = repo_root().join(scene);
            let mut cpu = engine(&path);
            cpu.run_frame();
            let mut on_gpu = engine(&path);
            use_gpu(&mut on_gpu, gpu);
            let report = on_gpu.run_frame();
            assert!(report.errors.is_empty(), "{:?}", report.errors);
            assert_eq!(report.pass(PassId::Shadow).and_then(|p| p.backend), Some(BackendKind::Wgpu));
            let (a, b) = (maps_of(&mut cpu), maps_of(&mut on_gpu));
            assert_eq!(a.len(), b.len(), "{scene}: the same maps");
            let (mut texels, mut coverage_differs, mut worst) = (0usize, 0usize, 0f32);
            for (m, n) in a.iter().zip(&b) {
                assert_eq!(m.view, n.view, "{scene}: the same views");
                assert!(n.device().is_some(), "{scene}: the GPU's maps stay on the device");
                // The nearest depth is reduced on the device from the same words: exactly the
                // texels' minimum.
                let least = n.depths().iter().copied().fold(f32::INFINITY, f32::min);
                assert_eq!(n.nearest().to_bits(), least.to_bits(), "{scene}: the device's nearest depth");
                for (d, e) in m.depths().iter().zip(n.depths()) {
                    texels += 1;
                    match (d.is_finite(), e.is_finite()) {
                        // More than 0.1% apart: a silhouette texel one rasterizer gives to the
                        // caster in front and the other to the surface behind it.
                        (true, true) if (d - e).abs() > 1e-3 * d => coverage_differs += 1,
                        (true, true) => worst = worst.max((d - e).abs() / d),
                        (false, false) => {}
                        _ => coverage_differs += 1,
                    }
                }
            }
            let share = coverage_differs as f64 / texels as f64;
            println!(
                "  {scene}: {} maps, coverage differs at {share:.2e} of texels, depth within {worst:.1e}",
                a.len()
            );
            // Silhouette texels only: well under 1% of a map.
            assert!(share < 2e-3, "{scene}: coverage differs at {share} of the texels");
            // Both store the caster plane met along the texel's ray, from the same f32
            // vertices; the CPU places them with the composed view·world matrix, the GPU world
            // then view, which rounds differently: measured 1.4e-5 of the depth, bound 5e-5
            // (0.5 mm at 10 m, far under the bias of a texel).
            assert!(worst < 5e-5, "{scene}: depths differ by {worst} (relative)");
        }
    });
}

#[test]
fn unchanged_shadow_maps_stay_on_the_device_between_frames() {
    on_every_adapter("shadow table reuse", |gpu| {
        let mut e = engine(&repo_root().join("scenes/shadows_spot.ron"));
        use_gpu(&mut e, gpu);
        let count = |r: &candela_engine::frame::FrameReport, key: &str| {
            r.pass(PassId::Raster).and_then(|p| p.counts.get(key).copied()).unwrap_or(0)
        };
        let first = e.run_frame();
        let second = e.run_frame();
        assert_eq!(count(&first, "shadow_tables_reused"), 0);
        assert!(count(&first, "shadow_depth_bytes_copied_on_device") > 0, "{first:?}");
        // The static scene's maps are reused by the shadow pass, so the raster pass copies
        // nothing of them again: the second frame's bytes are the lights and transforms only
        // (928 bytes measured).
        assert_eq!(count(&second, "shadow_tables_reused"), 1);
        assert_eq!(count(&second, "shadow_depth_bytes_copied_on_device"), 0, "{second:?}");
        assert!(count(&second, "bytes_uploaded") < 2048, "{second:?}");
    });
}

#[test]
fn shadow_maps_the_gpu_renders_never_cross_the_host() {
    on_every_adapter("device-resident shadow maps", |gpu| {
        let mut e = engine(&repo_root().join("scenes/shadows_spot.ron"));
        use_gpu(&mut e, gpu);
        // Every frame renders its maps anew, as under a moving caster.
        e.world_mut().resource_mut::<ShadowMaps>().reuse = false;
        for frame in 0..3 {
            let report = e.run_frame();
            assert!(report.errors.is_empty(), "{:?}", report.errors);
            let raster = report.pass(PassId::Raster).expect("the raster pass ran");
            let count = |key: &str| raster.counts.get(key).copied().unwrap_or(0);
            assert_eq!(count("shadow_depth_bytes_uploaded"), 0, "frame {frame}: {raster:?}");
            // The 2048² spot map and its nearest depth, at least, copied on the device.
            assert!(count("shadow_depth_bytes_copied_on_device") >= 4 * (2048 * 2048 + 1), "frame {frame}: {raster:?}");
        }
        let maps = maps_of(&mut e);
        assert!(!maps.is_empty());
        for map in &maps {
            let on_device = map.device().expect("rendered on the device");
            assert!(!on_device.was_read_back(), "no pass read a map back");
        }
    });
}
