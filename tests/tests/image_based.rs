//! Image-based lighting in the CPU rasterizer: the DFG table against #16's quadrature of the
//! published GGX formulas, white furnaces, and raster against traced on the environment scenes
//! (`candela_tests::image_based`; the wgpu twin runs the same bodies in `gpu/image_based.rs`).

use candela_engine::light::image_based::{DFG_SIZE, dfg, dfg_integral};
use candela_engine::material::microfacet::{Ggx, reflect};
use candela_engine::sampling::hammersley;
use candela_tests::image_based::reference_albedo;
use candela_tests::{On, image_based};
use glam::Vec3;

/// The table's integrals, A + B (F0 = 1) and B (Schlick's (1 − wo·h)⁵ part), at the table's own
/// nodes and between them, against the reference. Bounds near the measured: at the nodes 2e-3
/// absolute (1024 Hammersley points; measured 4.6e-4), and the interpolated table within 3e-3
/// (bilinear between 32 nodes; measured 9.5e-4). Negative control: dropping
/// the masking of wi (a weight of 1, as a lobe without Smith's G would give) must fail by far.
#[test]
fn dfg_table_matches_the_published_albedo() {
    let mut worst_node: f64 = 0.0;
    let mut worst_between: f64 = 0.0;
    for mu in [0.08, 0.25, 0.5, 0.75, 0.98] {
        for rho in [0.35, 0.5, 0.7, 0.85, 1.0] {
            let alpha = rho * rho;
            let albedo = reference_albedo(mu, alpha, |_| 1.0);
            let bias = reference_albedo(mu, alpha, |c| (1.0 - c).powi(5));
            let node = dfg_integral(mu as f32, rho as f32, 1024);
            let table = dfg(mu as f32, rho as f32);
            let off = |ab: glam::Vec2| ((ab.x + ab.y) as f64 - albedo).abs().max((ab.y as f64 - bias).abs());
            worst_node = worst_node.max(off(node));
            worst_between = worst_between.max(off(table));
            eprintln!(
                "μ {mu} ρ {rho}: albedo {albedo:.4} (table {:.4}), B {bias:.4} (table {:.4})",
                table.x + table.y,
                table.y
            );
        }
    }
    eprintln!("DFG: worst at the integrals {worst_node:.1e}, interpolated {worst_between:.1e} ({DFG_SIZE}² table)");
    assert!(worst_node <= 2e-3, "{worst_node}");
    assert!(worst_between <= 3e-3, "{worst_between}");

    // Control: the lobe without the masking of wi at ρ = 1, μ = 0.5.
    let ggx = Ggx { alpha_x: 1.0, alpha_y: 1.0 };
    let wo = Vec3::new(0.75f32.sqrt(), 0.0, 0.5);
    let unmasked = (0..1024)
        .filter_map(|i| ggx.sample_visible(wo, hammersley(i, 1024)))
        .filter(|&h| reflect(wo, h).z > 0.0)
        .count() as f64
        / 1024.0;
    let albedo = reference_albedo(0.5, 1.0, |_| 1.0);
    assert!((unmasked - albedo).abs() > 0.1, "the control must fail: {unmasked} vs {albedo}");
}

#[test]
fn white_furnaces_give_one_in_raster() {
    image_based::white_furnaces_give_one(&On::Cpu);
}

#[test]
fn image_based_lighting_answers_to_the_tracer() {
    image_based::image_based_lighting_answers_to_the_tracer(&On::Cpu);
}

#[test]
fn the_suns_shadow_falls_in_raster_as_traced() {
    image_based::the_suns_shadow_falls_in_raster_as_traced(&On::Cpu);
}
