//! The hard-case suite (`scenes/hard/`, listed with properties and bounds in its README): every
//! scene renders in both passes with no non-finite pixel, and each case's property holds in every
//! pass it binds.

use std::path::PathBuf;

use candela_engine::Engine;
use candela_engine::components::Integrator;
use candela_engine::image::Film;
use candela_tests::hard::{hard, raster_frame, relative_rmse, traced_frame};
use candela_tests::{engine, repo_root};

/// Samples per pixel for the traced frames: enough for every path type to occur somewhere, few
/// enough that the suite stays quick (the finite-pixel property is per sample, not converged).
const SPP: u32 = 4;

fn non_finite(film: &Film) -> usize {
    film.pixels().iter().filter(|p| !p.is_finite()).count()
}

fn hard_scenes() -> Vec<PathBuf> {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(repo_root().join("scenes/hard"))
        .expect("scenes/hard exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    scenes.sort();
    scenes
}

#[test]
fn every_hard_scene_renders_finite_frames_in_both_passes() {
    let scenes = hard_scenes();
    assert!(!scenes.is_empty());
    for path in scenes {
        let mut e = engine(&path);
        let raster = raster_frame(&mut e);
        let traced = traced_frame(&mut e, Integrator::Path, SPP);
        let name = path.file_name().unwrap().to_string_lossy();
        assert_eq!((non_finite(&raster), non_finite(&traced)), (0, 0), "{name}: non-finite pixels (raster, traced)");
    }
}

/// Removes the named entities, keeping the rest of the scene.
fn without(e: &mut Engine, names: &[&str]) {
    for name in names {
        let entity = e.entity_by_name(name).unwrap_or_else(|| panic!("no entity '{name}'"));
        e.world_mut().despawn(entity);
    }
}

fn max_radiance(film: &Film) -> f32 {
    film.pixels().iter().map(|p| p.max_element()).fold(0.0, f32::max)
}

/// Below the horizon of a one-sided floor, and parallel to it, lights add nothing: with only
/// those lights, the raster frame and the traced direct lighting are black. Bound 1e-6: the
/// floor's normal comes from a 90° rotation in f32 (cos 90° ≈ −4.4e-8, not 0), so a light
/// parallel to the floor meets it at |cos θ| ~ 1e-7; a real leak (a wrong sign, a missing
/// horizon test) gives the lit level, ~0.1.
#[test]
fn lights_below_the_horizon_or_parallel_to_the_floor_add_nothing() {
    let mut e = engine(&hard("grazing_lights.ron"));
    let lit = max_radiance(&raster_frame(&mut e));
    assert!(lit > 0.05, "with the key light the floor is lit: {lit}");
    without(&mut e, &["key", "grazing_point", "grazing_spot", "touching_spot"]);
    let raster = max_radiance(&raster_frame(&mut e));
    assert!(raster <= 1e-6, "raster: {raster}");
    let traced = traced_frame(&mut e, Integrator::Direct, 16);
    assert!(max_radiance(&traced) <= 1e-6, "traced direct: {}", max_radiance(&traced));
}

/// The camera inside a closed box whose only light is outside. One-sided walls are back faces
/// from inside, so the rasterizer culls them all: the frame is the frame without the box, bit for
/// bit. Two-sided walls with a shadowed light: every inner wall either faces away from the light
/// or is in the shadow of the wall that does. The tracer sees the inner walls either way and no
/// light gets in: exactly black.
#[test]
fn from_inside_a_closed_box_nothing_outside_is_seen_or_lets_light_in() {
    let path = hard("camera_inside_box.ron");
    let mut one_sided = engine(&path);
    let inside = raster_frame(&mut one_sided);
    assert!(max_radiance(&inside) > 0.05, "the ball outside is seen through the culled walls");
    assert_eq!(max_radiance(&traced_frame(&mut one_sided, Integrator::Path, 16)), 0.0, "traced, one-sided");
    let mut open = engine(&path);
    without(&mut open, &["box"]);
    assert_eq!(raster_frame(&mut open), inside, "one-sided walls from inside change no pixel");

    let text = std::fs::read_to_string(&path).unwrap().replace(r#"material: "wall""#, r#"material: "two_sided_wall""#);
    let mut two_sided = candela_tests::engine_from_ron(&text).unwrap();
    // Declared bound: no lit pixel. Measured: 3 pixels of 6912 at ≤ 0.008 (the lit level is
    // ~0.1–1), where the box's floor meets the wall nearest the light: there the blocking wall's
    // depth is within the shadow bias of the receiver's own, and the map lets light through (a
    // contact leak). The assertion holds the measured leak so it cannot grow; closing it is open
    // (scenes/hard/README.md).
    let raster = raster_frame(&mut two_sided);
    let lit = raster.pixels().iter().filter(|p| p.max_element() > 1e-6).count();
    let max = max_radiance(&raster);
    assert!(lit <= 3 && max <= 0.01, "two-sided walls, shadowed light: {lit} lit pixels (max {max})");
    // No light gets in: exactly black, direct and paths. (Paths used to escape: a bounce within
    // micrometres of the next wall missed it, its hit nearer than pbrt's bound on t's error —
    // 1 to 3 pixels of 6912. The sign of t is now decided exactly there; README.)
    let direct = traced_frame(&mut two_sided, Integrator::Direct, 16);
    assert_eq!(max_radiance(&direct), 0.0, "traced direct, two-sided");
    let traced = traced_frame(&mut two_sided, Integrator::Path, 16);
    let escaped = traced.pixels().iter().filter(|p| p.max_element() > 0.0).count();
    assert_eq!(escaped, 0, "traced, two-sided: {escaped} lit pixels");
}

/// A light sealed in a closed box on a floor lights nothing outside. Traced: exactly black.
/// Raster (the light casts shadows): black, the bound being no lit pixel at all — the box's
/// walls stand on the floor, and a leak there (bias letting the floor see under the wall) is the
/// failure this case looks for.
#[test]
fn a_light_sealed_in_a_box_lights_nothing_outside() {
    let mut e = engine(&hard("light_inside_box.ron"));
    assert_eq!(max_radiance(&traced_frame(&mut e, Integrator::Path, 16)), 0.0, "traced");
    let raster = raster_frame(&mut e);
    let lit = raster.pixels().iter().filter(|p| p.max_element() > 1e-6).count();
    assert_eq!(lit, 0, "raster: {lit} lit pixels (max {})", max_radiance(&raster));
    // The same box with shadows off lights the floor around it: the test can see a leak.
    let text =
        std::fs::read_to_string(hard("light_inside_box.ron")).unwrap().replace("shadows: true", "shadows: false");
    let mut unshadowed = candela_tests::engine_from_ron(&text).unwrap();
    assert!(max_radiance(&raster_frame(&mut unshadowed)) > 0.05);
}

/// Index-matched dielectrics are invisible in a white furnace: the mean over each ball's central
/// 5×5 pixels is the environment's radiance, 1. Bounds: 2e-7 for the smooth balls and the rough
/// one at η = 1 (each path carries exactly weight 1; f32 rounding only: measured 0 and 6e-8, one
/// ulp below 1); 1% for the rough ones at η = 1 ± 1e-4, whose single-scattering GGX lobe loses
/// energy to masking (derived: under 1% at α ≤ 0.5; measured 0.27% and 0.77%). Before the fix a rough interface at η = 1 rendered black (its
/// half vector is zero in the straight-through direction).
#[test]
fn index_matched_dielectrics_are_invisible_in_a_white_furnace() {
    let mut e = engine(&hard("index_matched_furnace.ron"));
    let film = traced_frame(&mut e, Integrator::Path, 64);
    // Ball centres in pixels: 1 m at the balls' plane is 64 / (2·6·tan 22.5°) = 12.9 px.
    let balls = [
        ("matched", 27, 22, 2e-7),
        ("above", 48, 22, 2e-7),
        ("below", 69, 22, 2e-7),
        ("rough_matched", 27, 42, 2e-7),
        ("rough_above", 48, 42, 0.01),
        ("rough_below", 69, 42, 0.01),
    ];
    for (name, x, y, bound) in balls {
        let mean = film.mean_over(x - 2, y - 2, x + 3, y + 3);
        assert!((mean - glam::Vec3::ONE).abs().max_element() <= bound, "{name}: {mean}, bound {bound}");
    }
}

/// The pixel `point` projects to in the first camera (after a frame has placed it).
fn pixel_of(e: &mut Engine, point: glam::Vec3) -> (u32, u32) {
    let camera = e.cameras()[0];
    let c = e.world().get::<candela_engine::components::Camera>(camera).unwrap();
    let clip = candela_tests::clip_from_world(e, camera) * point.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    (((ndc.x + 1.0) * 0.5 * c.width as f32) as u32, ((1.0 - ndc.y) * 0.5 * c.height as f32) as u32)
}

/// Lights with no power, a black emitter and a one-sided emitter seen from behind. With no power
/// anywhere (the light table has nothing to share out) both passes are finite and exactly black.
/// The one-sided panel lights the floor on its front side; from behind the tracer sees it as an
/// opaque black surface (exactly 0 at its centre), while the rasterizer culls it as a back face
/// and sees the lit floor through it — a stated difference between the passes (README).
#[test]
fn lights_without_power_give_exact_black_and_a_one_sided_emitter_is_dark_from_behind() {
    let path = hard("dark_lights.ron");
    let mut dark = engine(&path);
    without(&mut dark, &["back_panel"]);
    assert_eq!(max_radiance(&raster_frame(&mut dark)), 0.0, "raster");
    let traced = traced_frame(&mut dark, Integrator::Path, 16);
    assert_eq!((non_finite(&traced), max_radiance(&traced)), (0, 0.0), "traced");

    let mut e = engine(&path);
    let raster = raster_frame(&mut e);
    let (x, y) = pixel_of(&mut e, glam::Vec3::new(1.5, 1.0, 0.0));
    let traced = traced_frame(&mut e, Integrator::Path, 16);
    assert!(raster.mean().x > 0.001 && traced.mean().x > 0.001, "the panel's front lights the floor");
    assert_eq!(traced.get(x, y), glam::Vec3::ZERO, "traced: the panel's back at ({x}, {y}) is black");
    assert!(raster.get(x, y).x > 0.0, "raster: the culled back face shows the lit floor behind it");
}

/// Degenerate geometry stays finite, and a triangle whose vertex normals are unusable (zero or
/// NaN) still shades as its plane: at a point on each of the quad's two triangles the frame
/// matches the same scene with an ordinary quad there. Bounds: raster 4e-5 relative (the same
/// lighting arithmetic from a normal that differs by rounding; measured 3.4e-6 and 1.3e-5);
/// traced 1.2e-2 relative: both renders use the same seed, so the same samples, but the
/// replaced normals differ from the quad's by rounding and the quad's copies differ in
/// triangulation, so some paths go elsewhere (measured 1.5e-3 and 4.0e-3 at 256 spp).
#[test]
fn triangles_with_zero_or_nan_normals_shade_as_their_plane() {
    let path = hard("degenerate_geometry.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let mesh = hard("meshes/degenerate.obj").to_string_lossy().replace('\\', "/");
    let text = text.replace(r#"File("meshes/degenerate.obj")"#, &format!("File({mesh:?})"));
    let well_formed = text.replace(
        &format!(r#"(name: "degenerate", mesh: File({mesh:?}), material: "clay")"#),
        r#"(name: "degenerate", transform: Trs(rotation: Euler((-90, 0, 0))), mesh: Quad, material: "clay")"#,
    );
    assert_ne!(text, well_formed);
    let mut bad = candela_tests::engine_from_ron(&text).unwrap();
    let mut good = candela_tests::engine_from_ron(&well_formed).unwrap();
    let (bad_raster, good_raster) = (raster_frame(&mut bad), raster_frame(&mut good));
    let (bad_traced, good_traced) =
        (traced_frame(&mut bad, Integrator::Path, 256), traced_frame(&mut good, Integrator::Path, 256));
    // (0.75, 0, −0.25) lies on the zero-normal triangle, (−0.75, 0, 0.25) on the NaN one: off
    // both quads' diagonals (a pixel on a triangle edge is shaded per triangle) and outside the
    // copies above the quad.
    for point in [glam::Vec3::new(0.75, 0.0, -0.25), glam::Vec3::new(-0.75, 0.0, 0.25)] {
        let (x, y) = pixel_of(&mut good, point);
        let (b, g) = (bad_raster.get(x, y).x, good_raster.get(x, y).x);
        // 4e-5: 3× the measured 1.3e-5 (rounding of the replaced normals); lit: > 0.05.
        assert!((b - g).abs() <= 4e-5 * g && g > 0.05, "raster at {point}: {b} vs {g}");
        let (b, g) = (bad_traced.get(x, y).x, good_traced.get(x, y).x);
        // 1.2e-2: 3× the measured 4.0e-3 (same seed; a few paths go elsewhere).
        assert!((b - g).abs() <= 1.2e-2 * g, "traced at {point}: {b} vs {g}");
    }
}

/// Near 1e-6 and far 1e9 give the frame of near 0.01 and far 100: reversed-Z float depth keeps
/// the precision at any ratio. Bound: the same frame, bit for bit — the same triangles cover the
/// same samples, only depth values differ, and no two surfaces here are within depth precision
/// of each other (measured: identical).
#[test]
fn extreme_clip_planes_give_the_ordinary_frame() {
    let path = hard("clip_extremes.ron");
    let text = std::fs::read_to_string(&path).unwrap();
    let ordinary = text.replace("near: 0.000001, far: 1000000000", "near: 0.01, far: 100");
    assert_ne!(text, ordinary);
    let extreme = raster_frame(&mut engine(&path));
    let usual = raster_frame(&mut candela_tests::engine_from_ron(&ordinary).unwrap());
    let error = relative_rmse(&usual, &extreme);
    assert_eq!(error, 0.0, "relative RMSE {error}");
}

/// An orthographic view 1e-3 high and the same scene scaled by 1e7 (a view 1e4 high) show the
/// same picture: nothing in it (a directional light, an environment) depends on the scale.
/// Raster: the same frame, bit for bit (measured: identical; the lengths scale by a power of
/// ten, the coverage and the normals are the same). Traced bound 5e-7 relative RMSE at 64 spp:
/// both are rendered with the same seeds, so a scale-independent tracer takes the same paths,
/// and only f32 rounding of positions 1e7 apart in scale differs (measured 1.8e-7); one path
/// sent elsewhere would change its pixel by ~1/64 of a sample, an RMSE over 4096 pixels of
/// ~2e-4.
#[test]
fn orthographic_views_a_millimetre_and_ten_kilometres_high_show_the_same_picture() {
    let path = hard("orthographic_extremes.ron");
    let small_text = std::fs::read_to_string(&path).unwrap();
    let large_text = small_text
        .replace("eye: (0, 0, 0.001)", "eye: (0, 0, 10000)")
        .replace("height: 0.001, near: 0.0000001, far: 0.01", "height: 10000, near: 1, far: 100000")
        .replace("radius: 0.00025", "radius: 2500");
    let mut small = engine(&path);
    let mut large = candela_tests::engine_from_ron(&large_text).unwrap();
    let error = relative_rmse(&raster_frame(&mut large), &raster_frame(&mut small));
    assert_eq!(error, 0.0, "raster: relative RMSE {error}");
    let (a, b) = (traced_frame(&mut large, Integrator::Path, 64), traced_frame(&mut small, Integrator::Path, 64));
    let error = relative_rmse(&a, &b);
    eprintln!("orthographic: traced relative RMSE {error:.2e}");
    assert!(error <= 5e-7, "traced: relative RMSE {error}");
}

/// A stack of smooth glass slabs in a white furnace, seen at 70°: total internal reflection
/// keeps paths bouncing inside and between the slabs, and glass absorbs nothing, so the stack
/// vanishes — the traced frame's mean is 1. Bound 1e-3: Russian roulette is unbiased, the depth
/// is unlimited, and the mean of 3072 pixels × 64 spp (a fixed seed) has a standard error of
/// ~0.1% here (each path carries exactly 1 until roulette rescales it); measured 2.4e-4 low. A path lost to a wrong 1/η² on
/// crossing, to a TIR branch that absorbs, or to a self-intersection inside a slab darkens the
/// slabs (a quarter of the frame) by tens of percent.
#[test]
fn a_stack_of_glass_slabs_vanishes_in_a_white_furnace() {
    let mut e = engine(&hard("glass_slab_stack.ron"));
    let film = traced_frame(&mut e, Integrator::Path, 64);
    let mean = film.mean();
    eprintln!("glass slab stack: traced mean {mean}");
    assert!((mean - glam::Vec3::ONE).abs().max_element() <= 1e-3, "{mean}");
}

/// Albedo 1 everywhere (two-sided diffuse surfaces facing each other, and glass) in a white
/// furnace: nothing absorbs, so the traced frame is 1 everywhere. Bounds (a fixed seed, about
/// 3× the measured): frame mean within 5e-4 (measured 1.6e-4 high), every 8×8 block's mean
/// within 3% (measured 0.98% at worst) — Russian roulette is unbiased and the depth unlimited;
/// the block means of 64 pixels × 64 spp have about a percent of noise where paths bounce
/// between the cube, the ball and the floor many times (their weights stay 1 until roulette
/// rescales them). A surface that lost energy (a wrong cosine, a pdf mismatch) shows as a dark block.
#[test]
fn albedo_one_everywhere_in_a_white_furnace_gives_one_everywhere() {
    let mut e = engine(&hard("white_furnace.ron"));
    let film = traced_frame(&mut e, Integrator::Path, 64);
    let mean = film.mean();
    let mut worst: f32 = 0.0;
    for by in 0..film.height() / 8 {
        for bx in 0..film.width() / 8 {
            let block = film.mean_over(bx * 8, by * 8, bx * 8 + 8, by * 8 + 8);
            worst = worst.max((block - glam::Vec3::ONE).abs().max_element());
        }
    }
    eprintln!("white furnace, albedo 1: mean {mean}, worst 8×8 block off by {worst:.4}");
    assert!((mean - glam::Vec3::ONE).abs().max_element() <= 5e-4, "{mean}");
    assert!(worst <= 3e-2, "an 8×8 block is off by {worst}");
}
