//! `filter.wgsl` against `LightShadow::visibility`: the shadow maps of real scenes (spot, cube,
//! cascades, area lights), every filter, 16k random lookups each, on every adapter.

use std::sync::Arc;

use candela_engine::components::ShadowFilter;
use candela_engine::gpu_bytes::GpuBytes;
use candela_engine::shadow::gpu::ShadowTables;
use candela_engine::shadow::{LightShadow, ShadowMaps};
use candela_engine::wgsl::{SHADOW_FILTER, assemble};
use candela_tests::gpu::{f32s, on_every_adapter, run_compute};
use candela_tests::{engine, repo_root};
use glam::Vec3;

use super::random::Random;

const KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> shadow_lights: array<ShadowLight>;
@group(0) @binding(1) var<storage, read> shadow_maps: array<ShadowMap>;
@group(0) @binding(2) var<storage, read> shadow_depths: array<u32>;
@group(0) @binding(3) var<storage, read> shadow_pattern: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> queries: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> out: array<f32>;
const NO_SHADOW: u32 = 0xffffffffu;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= arrayLength(&out) {
        return;
    }
    out[i] = shadow_visibility(0u, queries[2u * i].xyz, queries[2u * i + 1u].xyz);
}
"#;

/// Every light's shadow maps in the scene after one CPU frame, for its first camera.
fn light_shadows(scene: &str) -> Vec<Arc<LightShadow>> {
    let mut e = engine(&repo_root().join(scene));
    e.run_frame();
    let camera = e.cameras()[0];
    let lights = e.world().resource::<candela_engine::light::SceneLights>().clone();
    let maps = e.world().resource::<ShadowMaps>();
    let entities = lights.punctual.iter().map(|p| p.entity).chain(lights.emitters.iter().map(|e| e.entity));
    entities.filter_map(|light| maps.get(light, camera)).collect()
}

/// The same maps under each filter.
fn with_every_filter(shadow: &LightShadow) -> Vec<LightShadow> {
    [ShadowFilter::Hard, ShadowFilter::Pcf { taps: 16, radius: 1.5 }, ShadowFilter::Pcss { light_size: None, taps: 16 }]
        .into_iter()
        .map(|filter| LightShadow::new(shadow.layout.clone(), filter, shadow.bias, shadow.light_size.max(0.05)))
        .collect()
}

#[test]
fn the_wgsl_filters_match_the_rust_ones() {
    let source = assemble(&[&SHADOW_FILTER], &[KERNEL]);
    let mut cases = Vec::new();
    for scene in ["scenes/shadows_spot.ron", "scenes/shadows_point.ron", "scenes/hard/scaled_shadows.ron"] {
        for shadow in light_shadows(scene) {
            cases.extend(with_every_filter(&shadow).into_iter().map(|s| (scene, Arc::new(s))));
        }
    }
    assert!(cases.len() >= 12, "spot, cube, cascades and area maps under three filters: {}", cases.len());
    on_every_adapter("shadow filters", |gpu| {
        for (scene, shadow) in &cases {
            let tables = ShadowTables::new(std::slice::from_ref(shadow), None);
            // Receivers around the scenes' objects: random points and normals in a box that
            // holds the floor and the casters.
            let mut random = Random::new(17);
            let n = 16_384;
            let mut queries = GpuBytes::new();
            let mut points = Vec::with_capacity(n);
            for _ in 0..n {
                let p = Vec3::new(random.range(-3.0, 3.0), random.range(0.0, 1.5), random.range(-3.0, 3.0));
                let ng = random.unit_vector();
                queries.f32s(&[p.x, p.y, p.z, 0.0, ng.x, ng.y, ng.z, 0.0]);
                points.push((p, ng));
            }
            let depths = tables.host_depths().expect("a CPU frame's maps are in host memory");
            let inputs = [&tables.lights.0[..], &tables.maps.0, &depths.0, &tables.pattern.0, &queries.0];
            let gpu_values = f32s(&run_compute(gpu, &source, &inputs, n as u32, 4 * n as u64));
            let mut differ = 0;
            let mut worst = 0.0f32;
            for (&(p, ng), g) in points.iter().zip(&gpu_values) {
                let cpu = shadow.visibility(p, ng);
                let d = (cpu - g).abs();
                worst = worst.max(d);
                if d > 1e-5 {
                    differ += 1;
                }
            }
            println!("  {scene} {:?}: {differ} of {n} lookups differ, worst {worst}", shadow.filter);
            // A tap whose receiver depth sits within rounding of the stored depth may flip:
            // at most 1 lookup in 1000.
            assert!(differ <= n / 1000, "{scene} {:?}: {differ} lookups differ (worst {worst})", shadow.filter);
        }
    });
}
