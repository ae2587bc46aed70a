//! Textures end to end: the rasterizer reads each pixel's texel at the uv and the mip level of
//! its analytic footprint, and the filters of the notes' progression come ever closer to the
//! pixel integral of a grazing checkerboard (the `texture_filter` sweep on `textured.ron`).

use std::path::{Path, PathBuf};

use candela_engine::image::write_rgb8_png;
use candela_engine::sampling::{hash_key, unit_float};
use candela_engine::texture::{ColorSpace, Wrap, load_texture, trilinear};
use candela_systems::sweep::{SweepConfig, parse_knob, run_sweep};
use candela_tests::{engine, render, scene, temp_dir};
use glam::{Vec2, Vec3};

/// Texture side and view side: 64 pixels over a plane 16 m wide, 256 texels across.
const TEXELS: u32 = 256;
const PIXELS: u32 = 64;
/// The quad's half-width (its scale): [−1, 1]² × 8.
const HALF_WIDTH: f32 = 8.0;

/// A 256² RGB texture of random codes (every mip level different from the next, unlike a
/// checker, whose levels past the first are all grey).
fn noise_texture(dir: &Path) -> PathBuf {
    let data: Vec<u8> =
        (0..TEXELS * TEXELS * 3).map(|i| (unit_float(hash_key(5, i as u64, 0, 0)) * 256.0) as u8).collect();
    let path = dir.join("noise.png");
    write_rgb8_png(&data, TEXELS, TEXELS, &path).unwrap();
    path
}

/// A camera at the origin looking down −Z (90° vertical field) at the textured quad, facing it
/// at `distance`, lit by ambient radiance 1 alone so each pixel is the texture's value.
fn plane_scene(dir: &Path, distance: f32) -> PathBuf {
    let ron = format!(
        r#"Scene(
    settings: (ambient: 1),
    materials: {{ "noise": Diffuse(albedo: Texture(file: "noise.png", filter: Trilinear)) }},
    entities: [
        (name: "camera", camera: (projection: Perspective(fov: Vertical(90), near: 0.1, far: 100), width: {PIXELS}, height: {PIXELS}, tonemap: None)),
        (name: "plane", transform: Trs(translation: (0, 0, -{distance}), scale: {HALF_WIDTH}), mesh: Quad, material: "noise"),
    ],
)"#
    );
    let path = dir.join(format!("plane-{distance}.ron"));
    std::fs::write(&path, ron).unwrap();
    path
}

/// Where pixel (x, y)'s centre sees the plane, as the quad's uv (u along +x, v down), derived
/// from the pinhole: the view at distance d spans ±d (tan 45° = 1).
fn pixel_uv(x: u32, y: u32, distance: f32) -> Vec2 {
    let ndc = Vec2::new(2.0 * (x as f32 + 0.5) / PIXELS as f32 - 1.0, 1.0 - 2.0 * (y as f32 + 0.5) / PIXELS as f32);
    let local = ndc * distance / HALF_WIDTH;
    Vec2::new(0.5 * (local.x + 1.0), 0.5 * (1.0 - local.y))
}

/// The analytic level: one pixel spans 2d/64 m, the quad 16 m holds 256 texels, so a pixel
/// covers d/2 texels in both axes and λ = log₂(d/2).
fn analytic_level(distance: f32) -> f32 {
    (distance / 2.0).log2()
}

/// Largest difference between the frame and trilinear lookups at each pixel's analytic uv and
/// `level`.
fn worst_error(
    film: &candela_engine::image::Film,
    texture: &candela_engine::texture::Texture,
    distance: f32,
    level: f32,
) -> f32 {
    let mut worst = 0.0f32;
    for y in 0..PIXELS {
        for x in 0..PIXELS {
            let expected = trilinear(texture, Wrap::default(), pixel_uv(x, y, distance), level).truncate();
            let got: Vec3 = film.get(x, y);
            worst = worst.max((got - expected).abs().max_element());
        }
    }
    worst
}

/// Measured worst pixel errors: 0 at d = 2 and 4 (λ = 0, 1), 4.4e-4 to 8.6e-4 elsewhere — the
/// uv of vertices that clipping makes is snapped to the 1/256-pixel grid, which moves a lookup
/// on this noise by up to ~5e-3 of a texel. The bound 3e-3 is ~3.5× the largest; the negative
/// control, a level 0.05 off, errs by 8.8e-3 to 3.9e-2 (it must exceed twice the bound).
#[test]
fn the_mip_level_follows_a_planes_footprint_at_known_distances() {
    let dir = temp_dir("mip-level");
    let texture = load_texture(&noise_texture(&dir), ColorSpace::Srgb).unwrap();
    for distance in [2.0, 2.0 * std::f32::consts::SQRT_2, 4.0, 6.0, 7.9] {
        let mut e = engine(&plane_scene(&dir, distance));
        let film = render(&mut e);
        let level = analytic_level(distance);
        let error = worst_error(&film, &texture, distance, level);
        assert!(error < 3e-3, "distance {distance} (λ = {level}): worst pixel error {error}");
        let control = worst_error(&film, &texture, distance, level + 0.05);
        assert!(control > 6e-3, "distance {distance}: a level 0.05 off errs only {control}");
    }
}

/// RMSE (linear) of each filter against the traced pixel integral (point lookups on level 0)
/// of `textured.ron` at 160×120. Measured at 320×240 with a 1024-spp reference: nearest 0.109,
/// bilinear 0.099, trilinear 0.043, anisotropic 0.0117, ewa 0.0135 (1.15×: EWA's Gaussian is
/// not the pixel's box; see docs/textures.md).
#[test]
fn filters_order_by_error_against_the_pixel_integral() {
    let out = temp_dir("texture-sweep");
    let config = SweepConfig {
        scene: scene("textured.ron"),
        knobs: vec![parse_knob("texture_filter=nearest,bilinear,trilinear,anisotropic,ewa").unwrap()],
        reference: None,
        reference_spp: 256,
        reference_integrator: None,
        runs: 1,
        width: Some(160),
        height: Some(120),
        threads: 0,
        backend: None,
        out,
    };
    let result = run_sweep(&config, |_, _| {}).unwrap();
    let rmse: Vec<f32> = result.points.iter().map(|p| p.metrics.rmse).collect();
    let [nearest, bilinear, trilinear, anisotropic, ewa] = rmse[..] else { panic!("{rmse:?}") };
    assert!(nearest > bilinear && bilinear > trilinear && trilinear > anisotropic, "{rmse:?}");
    assert!(ewa <= 1.3 * anisotropic, "ewa {ewa} against anisotropic {anisotropic}");
}

/// Uv set 1 on the CPU raster and tracer (`uv_sets.rs` says how).
#[test]
fn uv_set_1_reads_the_meshes_second_set() {
    candela_tests::uv_sets::uv_set_1_reads_the_meshes_second_set(&candela_tests::On::Cpu);
}

/// Textured emission in the CPU tracer (`emission_textures.rs` says how).
#[test]
fn a_half_black_emission_texture_shines_as_the_white_half() {
    candela_tests::emission_textures::a_half_black_emission_texture_shines_as_the_white_half(&candela_tests::On::Cpu);
}

/// Textured emission in the CPU rasterizer (`emission_textures.rs` says how).
#[test]
fn a_grey_emission_texture_rasterizes_as_its_constant() {
    candela_tests::emission_textures::a_grey_emission_texture_rasterizes_as_its_constant(&candela_tests::On::Cpu);
}

/// Every scalar parameter and tint from a texture in the CPU rasterizer and tracer
/// (`textured_parameters.rs` says how).
#[test]
fn every_scalar_and_tint_parameter_reads_its_texture() {
    candela_tests::textured_parameters::every_scalar_and_tint_parameter_reads_its_texture(&candela_tests::On::Cpu);
}

/// Solid textures in the CPU rasterizer and tracer (`solid_textures.rs` says how).
#[test]
fn a_solid_checker_shows_the_objects_cells() {
    candela_tests::solid_textures::a_solid_checker_shows_the_objects_cells(&candela_tests::On::Cpu);
}

/// Alpha cut-outs in the CPU rasterizer, shadow maps and tracer (`cutouts.rs` says how).
#[test]
fn rays_and_shadows_pass_through_the_cut() {
    candela_tests::cutouts::rays_and_shadows_pass_through_the_cut(&candela_tests::On::Cpu);
}

#[test]
fn a_fully_cut_surface_casts_no_shadow() {
    candela_tests::cutouts::a_fully_cut_surface_casts_no_shadow(&candela_tests::On::Cpu);
}

#[test]
fn the_raster_and_traced_shadows_of_a_cut_out_agree() {
    candela_tests::cutouts::the_raster_and_traced_shadows_of_a_cut_out_agree(&candela_tests::On::Cpu);
}

/// Bump maps in the CPU rasterizer and tracer (`normal_maps.rs` says how).
#[test]
fn a_height_ramp_bumps_as_the_slope_it_gives() {
    candela_tests::normal_maps::a_height_ramp_bumps_as_the_slope_it_gives(&candela_tests::On::Cpu);
}

/// Normal maps in the CPU rasterizer and tracer (`normal_maps.rs` says how).
#[test]
fn a_constant_normal_map_shades_as_the_normal_it_gives() {
    candela_tests::normal_maps::a_constant_normal_map_shades_as_the_normal_it_gives(&candela_tests::On::Cpu);
}

#[test]
fn a_normal_map_under_the_surface_leaks_no_light() {
    candela_tests::normal_maps::a_normal_map_under_the_surface_leaks_no_light(&candela_tests::On::Cpu);
}

/// Occlusion maps on the CPU (`occlusion_maps.rs` says how).
#[test]
fn an_occlusion_map_darkens_the_raster_ambient_alone() {
    candela_tests::occlusion_maps::an_occlusion_map_darkens_the_raster_ambient_alone(&candela_tests::On::Cpu);
}

/// Vertex colours on the CPU (`vertex_colors.rs` says how).
#[test]
fn vertex_colors_multiply_the_base_color() {
    candela_tests::vertex_colors::vertex_colors_multiply_the_base_color(&candela_tests::On::Cpu);
}

/// Flat shading reads textures at the centroid, on the CPU (`flat_textures.rs` says how).
#[test]
fn flat_shading_reads_textures_at_the_centroid() {
    candela_tests::flat_textures::flat_shading_reads_textures_at_the_centroid(&candela_tests::On::Cpu);
}

/// Textures under Gouraud shading in the CPU rasterizer (`flat_textures.rs` says how).
#[test]
fn gouraud_shading_reads_textures_at_the_vertices() {
    candela_tests::flat_textures::gouraud_shading_reads_textures_at_the_vertices(&candela_tests::On::Cpu);
}
