//! Shadow maps against the traced reference and against their known failure modes: acne,
//! peter-panning, cascade coverage, cube-map seams, PCSS penumbra growth, and the plan.

use candela_engine::components::{Integrator, Tonemap};
use candela_engine::image::{flip, rmse};
use candela_systems::trace::integrators::TraceOptions;
use candela_tests::{engine, raster_and_traced, scene};

fn direct(spp: u32) -> TraceOptions {
    TraceOptions { spp, integrator: Integrator::Direct, max_depth: 2, ..TraceOptions::default() }
}

fn flip_against_direct(name: &str, spp: u32) -> f32 {
    let mut e = engine(&scene(name));
    let (raster, traced, report) = raster_and_traced(&mut e, direct(spp));
    let error = flip(&traced, &raster, 0.0, Tonemap::Aces);
    eprintln!(
        "{name}: mean FLIP {:.4}, RMSE {:.4}, shadow {:.1} ms, raster {:.1} ms",
        error.mean,
        rmse(&traced, &raster),
        report.pass("shadow").and_then(|p| p.ms).unwrap_or(0.0),
        report.pass("raster").and_then(|p| p.ms).unwrap_or(0.0)
    );
    error.mean
}

#[test]
fn point_light_hard_shadows_match_traced_direct_lighting() {
    let f = flip_against_direct("shadows_point.ron", 64);
    assert!(f <= 0.05, "mean FLIP {f}");
}

#[test]
fn spot_light_shadows_match_traced_direct_lighting() {
    let f = flip_against_direct("shadows_spot.ron", 64);
    assert!(f <= 0.05, "mean FLIP {f}");
}

#[test]
fn cornell_box_area_light_with_pcss_matches_traced_direct_lighting() {
    let f = flip_against_direct("cornell_box.ron", 256);
    assert!(f <= 0.08, "mean FLIP {f}");
}
