//! What the Khronos sample models' READMEs promise a correct renderer shows, checked on the
//! frame (or, for OrientationTest, on the placements the frame is drawn with), each with a
//! negative control: the mistake the README describes, made on purpose, fails the check.
//! Wrap modes and double-sidedness (TextureSettingsTest), the uv origin (TextureCoordinateTest),
//! node rotations as quaternions and matrices (OrientationTest), and normal maps against the
//! geometry they were baked from, with generated (NormalTangentTest) and supplied
//! (NormalTangentMirrorTest) tangents.

use std::path::Path;

use bevy_ecs::entity::Entity;
use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::{GlobalTransform, Mesh3d, Name, Transform};
use candela_engine::image::{Film, compare};
use candela_engine::material::{Diffuse, Material, Surface, TextureSlot, set_texture_filter};
use candela_engine::mesh::Mesh;
use candela_engine::texture::{Texture, TextureFilter, TextureSource, Wrap, WrapMode};
use glam::{DVec3, Vec3, Vec4};

use crate::gltf::{TexelProbe, model, texels_at_uvs};
use crate::{On, engine, raster_frame, temp_dir, write_scene};

/// A sun shining down −z with irradiance π, without shadows: a white Lambertian facing it has
/// radiance 1.
const FRONT_SUN: &str = r#"(name: "sun", transform: LookAt(eye: (0, 0, 1), target: (0, 0, 0)),
         light: Directional(irradiance: 3.14159265, shadows: false)),"#;

/// A scene placing `file` under an orthographic camera at `eye` looking down −z with
/// `view_height` metres in view (`pixels`, no tone mapping), lit by `lights` (RON entities).
fn front_view(file: &Path, eye: (f64, f64), view_height: f64, pixels: (u32, u32), lights: &str) -> Engine {
    let (x, y) = eye;
    let ron = format!(
        r#"Scene(
    materials: {{}},
    entities: [
        (name: "camera", transform: LookAt(eye: ({x}, {y}, 10), target: ({x}, {y}, 0)),
         camera: (projection: Orthographic(height: {view_height}, near: 0.1, far: 20), width: {}, height: {}, tonemap: None)),
        (name: "model", gltf: (file: {file:?})),
        {lights}
    ],
)"#,
        pixels.0, pixels.1
    );
    let dir = temp_dir("gltf-samples");
    engine(&write_scene(&dir, "front", &ron))
}

/// Every material made a white Lambertian that keeps its textures, filtered Nearest: a pixel
/// then shows its texel's colour times the light.
fn whiten(e: &mut Engine) {
    let mut materials = e.world_mut().resource_mut::<Assets<Material>>();
    let handles: Vec<_> = materials.iter().map(|(h, _)| h).collect();
    for h in handles {
        materials.get_mut(h).surface = Surface::Diffuse(Diffuse { albedo: Vec3::ONE });
    }
    set_texture_filter(&mut materials, TextureFilter::Nearest);
}

/// The pixels where red dominates: the README's failure marks (red crosses and red blocks)
/// against its passes (green), its labels (grey) and its background (blue). Linear radiance:
/// the crosses' sRGB (218, 41, 0) is (0.70, 0.022, 0) — red over 4× green and blue —, while
/// the blue background's red is a seventh of its blue.
fn red_pixels(film: &Film) -> usize {
    film.pixels().iter().filter(|p| p.x > 0.05 && p.x > 4.0 * p.y.max(p.z)).count()
}

/// A change made to the materials before the frame.
type MaterialChange<'a> = &'a dyn Fn(&mut Assets<Material>);

/// TextureSettingsTest: seen from the front, every "Test" cell shows its green check (or the
/// clamp tests' solid green) as the "Sample pass" column does, and no red mark anywhere (the
/// README: every failure is red). Negative controls, each the README's failure: all samplers
/// repeating (the clamp cells show a cross), all clamping (the repeat and mirror cells turn
/// red), all mirroring (the repeat cells show a cross), and the double-sided flag ignored —
/// every material one-sided (the double-sided cell shows a cross). Each must show at least 50
/// red pixels at 30 pixels per metre (measured 555, 2 916, 550 and 108).
pub fn texture_settings_test_shows_its_sample_passes(on: &On) {
    let test = "texture_settings_test_shows_its_sample_passes";
    let Some(path) = model(test, "TextureSettingsTest/glTF/TextureSettingsTest.gltf") else { return };
    let view = |change: MaterialChange| {
        let mut e = front_view(&path, (0.0, -0.6), 10.6, (318, 318), FRONT_SUN);
        change(&mut e.world_mut().resource_mut::<Assets<Material>>());
        red_pixels(&raster_frame(on, &mut e))
    };
    let red = view(&|_| {});
    println!("TextureSettingsTest: {red} red pixels");
    assert_eq!(red, 0, "TextureSettingsTest shows {red} red pixels");
    let wrap_all = |mode: WrapMode| {
        move |materials: &mut Assets<Material>| {
            let handles: Vec<_> = materials.iter().map(|(h, _)| h).collect();
            for h in handles {
                for t in materials.get_mut(h).textures.iter_mut() {
                    t.sampler.wrap = Wrap::both(mode);
                }
            }
        }
    };
    let one_sided = |materials: &mut Assets<Material>| {
        let handles: Vec<_> = materials.iter().map(|(h, _)| h).collect();
        for h in handles {
            materials.get_mut(h).two_sided = false;
        }
    };
    let controls: [(&str, MaterialChange); 4] = [
        ("all repeating", &wrap_all(WrapMode::Repeat)),
        ("all clamping", &wrap_all(WrapMode::Clamp)),
        ("all mirroring", &wrap_all(WrapMode::MirroredRepeat)),
        ("double-sided ignored", &one_sided),
    ];
    for (name, change) in controls {
        let red = view(change);
        println!("TextureSettingsTest, {name}: {red} red pixels");
        assert!(red >= 100, "{name}: only {red} red pixels");
    }
}

/// TextureCoordinateTest: uv (0, 0) is the image's top-left corner. Its four quads, seen from
/// the front, white Lambertians filtered Nearest: each pixel on a quad shows the texel the
/// file's uvs put there (read from the file by hand: the quad spanning [x0, x0 + 1] ×
/// [y0, y0 + 1] has u = u0 + 0.4(x − x0), v = v0 + 0.4(y0 + 1 − y), with (x0, y0, u0, v0) below),
/// decoded independently from the PNG, the image's top rows on the top quads. The negative
/// control: the same pixels against the texels of uv origin bottom-left (v ↦ 1 − v) disagree
/// on 100 or more (measured 216 of 6 480: the labels and corner checkers; the template is
/// white besides).
pub fn texture_coordinate_test_has_its_uv_origin_top_left(on: &On) {
    let test = "texture_coordinate_test_has_its_uv_origin_top_left";
    let Some(path) = model(test, "TextureCoordinateTest/glTF/TextureCoordinateTest.gltf") else { return };
    let png = image::open(path.with_file_name("TextureCoordinateTemplate.png")).unwrap().into_rgba8();
    const SIDE: u32 = 120;
    const VIEW: f32 = 2.4;
    let mut e = front_view(&path, (0.0, 0.0), VIEW as f64, (SIDE, SIDE), FRONT_SUN);
    whiten(&mut e);
    let film = raster_frame(on, &mut e);
    // TopLeft, TopRight, BottomLeft, BottomRight: (x0, y0, u0, v0).
    let quads = [(-1.2, 0.2, 0.0, 0.0), (0.2, 0.2, 0.6, 0.0), (-1.2, -1.2, 0.0, 0.6), (0.2, -1.2, 0.6, 0.6)];
    let uv_at = |px: u32, py: u32| {
        let x = VIEW * ((px as f32 + 0.5) / SIDE as f32 - 0.5);
        let y = VIEW * (0.5 - (py as f32 + 0.5) / SIDE as f32);
        // A hundredth of a metre (a fifth of a pixel) inside each quad's edges.
        let inside = |t: f32, t0: f32| t > t0 + 0.01 && t < t0 + 0.99;
        quads
            .iter()
            .find(|q| inside(x, q.0) && inside(y, q.1))
            .map(|&(x0, y0, u0, v0)| (u0 + 0.4 * (x - x0), v0 + 0.4 * (y0 + 1.0 - y)))
    };
    let TexelProbe { probed, mismatched, worst } = texels_at_uvs(on, &film, &png, uv_at);
    println!("TextureCoordinateTest: {probed} pixels probed, worst relative error {worst:.2e}");
    assert_eq!(mismatched, 0, "{mismatched} of {probed} pixels show another texel; worst relative error {worst}");
    // The four quads' insides, less their margins and the texel edges: over half their pixels.
    assert!(probed * 6 > SIDE * SIDE, "only {probed} pixels probed");
    let bottom_left_origin = |px, py| uv_at(px, py).map(|(u, v)| (u, 1.0 - v));
    let flipped = texels_at_uvs(on, &film, &png, bottom_left_origin).mismatched;
    println!("TextureCoordinateTest: {flipped} of {probed} pixels differ from a bottom-left uv origin's texels");
    assert!(flipped >= 100, "a bottom-left uv origin is not told apart: {flipped} of {probed}");
}

/// The placement the frame is drawn with, of the entity named `name`.
fn global(e: &mut Engine, name: &str) -> (Entity, GlobalTransform) {
    let world = e.world_mut();
    let mut q = world.query::<(Entity, &Name, &GlobalTransform)>();
    let found: Vec<_> = q.iter(world).filter(|(_, n, _)| n.as_str() == name).map(|(e, _, g)| (e, *g)).collect();
    assert_eq!(found.len(), 1, "one entity named {name}");
    found[0]
}

/// The vertex positions of `entity`'s mesh, in its own frame.
fn positions(e: &Engine, entity: Entity) -> Vec<DVec3> {
    let mesh = e.world().get::<Mesh3d>(entity).expect("a mesh").0;
    e.world().resource::<Assets<Mesh>>().get(mesh).positions().iter().map(|p| p.as_dvec3()).collect()
}

fn mean(points: &[DVec3]) -> DVec3 {
    points.iter().sum::<DVec3>() / points.len() as f64
}

/// OrientationTest: each arrow points at the target of its colour. Each arrow mesh points from
/// its origin towards its head (its vertices past 2.5 m of its 3 m); the targets' positions
/// are baked into their vertices. For every arrow — X, Y and Z rotations given as quaternions
/// (…1) and as matrices (…2) — the direction from the arrow's origin to its target's centroid
/// is within 2° of the arrow's world axis (measured at most 0.60°: the targets are not
/// centred on the axis exactly). The negative control, the README's failure: each rotation
/// transposed points 8° or more away (twice the smallest rotation in the file, 5°, less 2°;
/// measured 10.0° to 139.8°).
pub fn orientation_test_arrows_point_at_their_targets(on: &On) {
    let test = "orientation_test_arrows_point_at_their_targets";
    let Some(path) = model(test, "OrientationTest/glTF/OrientationTest.gltf") else { return };
    let mut e = engine(&path);
    raster_frame(on, &mut e); // Propagates the placements.
    let mut worst = 0.0f64;
    let mut best_transposed = 180.0f64;
    for axis in ["X", "Y", "Z"] {
        for k in [1, 2] {
            let (arrow_entity, arrow) = global(&mut e, &format!("Arrow{axis}{k}"));
            let (target, placed) = global(&mut e, &format!("Target{axis}{k}"));
            let centroid =
                mean(&positions(&e, target).iter().map(|p| placed.0.transform_point3(*p)).collect::<Vec<_>>());
            // The arrow's axis in its own frame: towards its head, the vertices past 2.5 m of
            // the 3 m arrow.
            let head: Vec<DVec3> = positions(&e, arrow_entity).into_iter().filter(|p| p.length() > 2.5).collect();
            let local_axis = mean(&head).normalize();
            let to_target = (centroid - arrow.0.translation).normalize();
            let angle = |dir: DVec3| dir.normalize().dot(to_target).clamp(-1.0, 1.0).acos().to_degrees();
            let pointing = angle(arrow.0.matrix3 * local_axis);
            let transposed = angle(arrow.0.matrix3.transpose() * local_axis);
            println!("OrientationTest: Arrow{axis}{k} {pointing:.2}° off its target, transposed {transposed:.1}°");
            assert!(pointing <= 2.0, "Arrow{axis}{k} points {pointing}° away from its target");
            worst = worst.max(pointing);
            best_transposed = best_transposed.min(transposed);
        }
    }
    assert!(best_transposed >= 8.0, "a transposed rotation points only {best_transposed}° away");
    println!("OrientationTest: worst {worst:.2}°, transposed at least {best_transposed:.1}°");
}

/// A NormalTangent test file's cells: 0.3 m squares (their lower-left corners, read from the
/// file's vertices), each row a geometry cell followed by its normal-mapped copies.
struct Cells {
    file: &'static str,
    /// Per set of columns, the columns' left edges; the first is the geometry.
    columns: &'static [&'static [f64]],
}

const ROWS: [f64; 5] = [-0.95, -0.55, -0.15, 0.25, 0.65];
const CELL: f64 = 0.3;

/// NormalTangentTest (tangents generated by MikkTSpace) and NormalTangentMirrorTest (tangents
/// supplied, mirrored in u and in v): each normal-mapped cell shades like the geometry cell it
/// was baked from. Each cell is framed alone by the orthographic camera (48×48 pixels over its
/// 0.3 m), under two suns without shadows (from the upper right and the lower left, so each
/// component of the normal shows; none from the front, whose mirror image in the smooth metal
/// cells' flat parts would outshine all else); the mean FLIP of a normal-mapped cell against
/// its geometry cell is at most 0.04 (measured 0.0211 and 0.0223: the normal map's filtering
/// and 8-bit quantisation, and the geometry's facets). The negative controls, the READMEs'
/// failures, give at least twice as much: the normal map's green channel flipped (measured
/// 0.0873 and 0.0755), and in the mirror test the tangents' handedness dropped (0.0581).
pub fn normal_tangent_tests_match_their_geometry(on: &On) {
    let test = "normal_tangent_tests_match_their_geometry";
    let generated = Cells {
        file: "NormalTangentTest/glTF/NormalTangentTest.gltf",
        columns: &[&[-1.11, -0.79], &[-0.31, 0.01], &[0.49, 0.81]],
    };
    let supplied = Cells {
        file: "NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf",
        columns: &[&[-1.4246, -1.1046, -0.7793, -0.4412], &[0.1499, 0.4699, 0.7908, 1.1136]],
    };
    for (cells, has_tangents) in [(generated, false), (supplied, true)] {
        let Some(path) = model(test, cells.file) else { return };
        let matched = cell_difference(on, &path, &cells, Mistake::None);
        let flipped = cell_difference(on, &path, &cells, Mistake::GreenFlipped);
        println!("{}: mean FLIP {matched:.4}, green flipped {flipped:.4}", cells.file);
        assert!(matched <= 0.04, "{}: the normal-mapped cells' mean FLIP is {matched}", cells.file);
        assert!(flipped >= 2.0 * matched, "{}: a flipped green channel gives only {flipped}", cells.file);
        if has_tangents {
            let ignored = cell_difference(on, &path, &cells, Mistake::HandednessIgnored);
            println!("{}: tangent handedness ignored {ignored:.4}", cells.file);
            assert!(ignored >= 2.0 * matched, "{}: ignoring the handedness gives only {ignored}", cells.file);
        }
    }
}

/// A normal-mapping mistake made on purpose.
#[derive(Clone, Copy, PartialEq)]
enum Mistake {
    None,
    /// The normal map's green channel read as 1 − green (the left-handed convention).
    GreenFlipped,
    /// The tangents' handedness (w) dropped: the bitangent taken as n × t everywhere, so the
    /// mirrored cells' is upside down. (The file's tangents are MikkTSpace's: replaced by
    /// MikkTSpace's own, which take the handedness from the uvs, the mean FLIP is the same
    /// 0.0223, so that is no mistake to catch here.)
    HandednessIgnored,
}

/// The mean FLIP of every normal-mapped cell of `cells` against its geometry cell (displayed
/// as the default camera does, ACES), with `mistake` made.
fn cell_difference(on: &On, path: &Path, cells: &Cells, mistake: Mistake) -> f64 {
    const SIDE: u32 = 48;
    let suns = r#"(name: "upper right", transform: LookAt(eye: (1, 1, 1), target: (0, 0, 0)),
         light: Directional(irradiance: 2, shadows: false)),
        (name: "lower left", transform: LookAt(eye: (-1, -1, 0.7), target: (0, 0, 0)),
         light: Directional(irradiance: 1, shadows: false)),"#;
    let mut e = front_view(path, (0.0, 0.0), CELL, (SIDE, SIDE), suns);
    match mistake {
        Mistake::None => {}
        Mistake::GreenFlipped => flip_normal_maps_green(&mut e),
        Mistake::HandednessIgnored => drop_handedness(&mut e),
    }
    let camera = e.cameras()[0];
    let mut frame_of = |x0: f64, y0: f64| {
        let (x, y) = (x0 + CELL / 2.0, y0 + CELL / 2.0);
        let eye = Transform::try_look_at(DVec3::new(x, y, 10.0), DVec3::new(x, y, 0.0), Vec3::Y).unwrap();
        *e.world_mut().get_mut::<Transform>(camera).unwrap() = eye;
        raster_frame(on, &mut e)
    };
    let (mut flip, mut pairs) = (0.0, 0);
    for &y0 in &ROWS {
        for set in cells.columns {
            let geometry = frame_of(set[0], y0);
            for &x0 in &set[1..] {
                let mapped = frame_of(x0, y0);
                flip += compare(&geometry, &mapped).flip_mean as f64;
                pairs += 1;
            }
        }
    }
    flip / pairs as f64
}

/// Every mesh's tangents made right-handed (w = 1).
fn drop_handedness(e: &mut Engine) {
    let mut meshes = e.world_mut().resource_mut::<Assets<Mesh>>();
    let handles: Vec<_> = meshes.iter().map(|(h, _)| h).collect();
    for h in handles {
        let m = meshes.get(h);
        let tangents = m.tangents().iter().map(|t| t.truncate().extend(1.0)).collect();
        let replaced = m.clone().with_tangents(tangents).unwrap();
        *meshes.get_mut(h) = replaced;
    }
}

/// Every normal map's green channel made 1 − green (the left-handed convention glTF is not).
fn flip_normal_maps_green(e: &mut Engine) {
    let maps: Vec<_> = e
        .world()
        .resource::<Assets<Material>>()
        .iter()
        .filter_map(|(_, m)| match m.textures.get(TextureSlot::Normal)?.source {
            TextureSource::Image(t) => Some(t),
            TextureSource::Solid(_) => None,
        })
        .collect();
    assert!(!maps.is_empty(), "the file has a normal map");
    let mut textures = e.world_mut().resource_mut::<Assets<Texture>>();
    for t in maps {
        let map = textures.get(t);
        let (w, h) = (map.width(), map.height());
        let texels: Vec<Vec4> =
            (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| map.texel(0, x, y)).collect();
        let flipped = texels.into_iter().map(|c| Vec4::new(c.x, 1.0 - c.y, c.z, c.w)).collect();
        *textures.get_mut(t) = Texture::from_rgba_f32(w, h, flipped).unwrap();
    }
}
