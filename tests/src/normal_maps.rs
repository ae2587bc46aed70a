//! Normal and bump maps, the same test body on each backend: a flat floor with a constant normal
//! map shades as the same floor whose vertex normals are the direction the map gives, raster and
//! traced (direct light from a sun: a pixel depends on its own normal alone), for a map
//! leaning along the tangent (red), along the bitangent (green: up the image), and on a copy
//! whose uvs are mirrored (the lean turns with the image); a bump map of a height ramp shades as
//! the floor tilted by the slope `math::bumped_normal` predicts; and a map that points under the
//! surface lights no more than a white floor can reflect (a furnace).

use std::path::{Path, PathBuf};

use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::Film;
use candela_engine::mesh::Mesh;
use glam::{Vec2, Vec3};

use crate::{On, engine, temp_dir};

const SIDE: u32 = 24;

/// A 1×1 float (EXR) normal map holding the tangent-space direction `m` (encoded (m + 1)/2).
fn normal_map(dir: &Path, name: &str, m: Vec3) -> String {
    let t = (m.normalize() + Vec3::ONE) * 0.5;
    let file = format!("{name}.exr");
    image::Rgb32FImage::from_raw(1, 1, t.to_array().to_vec()).unwrap().save(dir.join(&file)).unwrap();
    file
}

/// A 16×1 (`along_v`: 1×16) float height map whose texel i holds i.
fn height_ramp(dir: &Path, name: &str, along_v: bool) -> String {
    let file = format!("{name}.exr");
    let texels: Vec<f32> = (0..16).flat_map(|i| [i as f32, 0.0, 0.0]).collect();
    let (w, h) = if along_v { (1, 16) } else { (16, 1) };
    image::Rgb32FImage::from_raw(w, h, texels).unwrap().save(dir.join(&file)).unwrap();
    file
}

/// A normal map's material field.
fn normal_field(file: &str) -> String {
    format!(r#", normal: Texture(file: "{file}", filter: Nearest)"#)
}

/// A floor (the quad laid flat, its local +x along world +x, +y along −z) under a sun, seen from
/// above; `map` its material's normal- or bump-map field (or nothing); a furnace instead of the
/// sun when `furnace`.
fn scene(dir: &Path, name: &str, map: Option<&str>, furnace: bool) -> PathBuf {
    let normal = map.unwrap_or_default();
    let light = if furnace {
        r#"(name: "sky", light: Environment(radiance: 1))"#
    } else {
        r#"(name: "sun", transform: LookAt(eye: (1, 2, 0.5), target: (0, 0, 0)), light: Directional(irradiance: 3))"#
    };
    let ron = format!(
        r#"Scene(
    materials: {{ "floor": Diffuse(albedo: {}{normal}) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(50), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 2), mesh: Quad, material: "floor"),
        {light},
    ],
)"#,
        if furnace { "1" } else { "0.8" }
    );
    crate::write_scene(dir, name, &ron)
}

/// Replaces the floor's quad with one whose uvs are mirrored in u (when `mirrored`) and whose
/// vertex normals are `normal` (local; the quad's own +z when `None`).
fn reshape_floor(e: &mut Engine, mirrored: bool, normal: Option<Vec3>) {
    let mut meshes = e.world_mut().resource_mut::<Assets<Mesh>>();
    let handle = meshes.iter().map(|(h, _)| h).next().expect("the floor's quad");
    let quad = candela_engine::mesh::quad();
    let uvs = quad.uvs().iter().map(|uv| if mirrored { Vec2::new(1.0 - uv.x, uv.y) } else { *uv }).collect();
    let normals = vec![normal.map_or(Vec3::Z, Vec3::normalize); 4];
    *meshes.get_mut(handle) =
        Mesh::new(quad.positions().to_vec(), Some(normals), Some(uvs), quad.triangles().to_vec()).unwrap();
}

/// The raster and the direct-lit traced (4 spp) films of `path` on `on`, its floor reshaped.
fn films(on: &On, path: &Path, mirrored: bool, normal: Option<Vec3>) -> (Film, Film) {
    let mut e = on.place(engine(path));
    reshape_floor(&mut e, mirrored, normal);
    let raster = crate::raster_frame(on, &mut e);
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    (raster, on.trace(&mut e, SIDE, SIDE, direct).mean())
}

/// The largest difference between two films relative to the brighter pixel (floored at 1e-3).
pub fn worst_relative(a: &Film, b: &Film) -> f32 {
    a.pixels()
        .iter()
        .zip(b.pixels())
        .map(|(x, y)| ((*x - *y).abs() / x.max(*y).max(Vec3::splat(1e-3))).max_element())
        .fold(0.0, f32::max)
}

pub fn a_constant_normal_map_shades_as_the_normal_it_gives(on: &On) {
    let dir = temp_dir("normal-maps");
    // (what, the map's direction, mirrored uvs, the vertex normal it must equal, in the quad's
    // frame: tangent +x, bitangent +y up the image; mirrored, the tangent is −x).
    let cases = [
        ("red lean", Vec3::new(0.6, 0.0, 0.8), false, Vec3::new(0.6, 0.0, 0.8)),
        ("green lean", Vec3::new(0.0, 0.6, 0.8), false, Vec3::new(0.0, 0.6, 0.8)),
        ("red lean, mirrored uvs", Vec3::new(0.6, 0.0, 0.8), true, Vec3::new(-0.6, 0.0, 0.8)),
    ];
    let flat = scene(&dir, "flat", None, false);
    let (flat_raster, _) = films(on, &flat, false, None);
    for (i, (what, m, mirrored, normal)) in cases.into_iter().enumerate() {
        let map = normal_map(&dir, &format!("map{i}"), m);
        let mapped = films(on, &scene(&dir, &format!("mapped{i}"), Some(&normal_field(&map)), false), mirrored, None);
        let tilted = films(on, &flat, mirrored, Some(normal));
        // The map's f32 texel (m + 1)/2 decodes to m within 2 ULP, and the frame is rebuilt
        // from the tangent: measured at most 3.6e-7 relative on the CPU, lavapipe and llvmpipe GL.
        for (pass, a, b) in [("raster", &mapped.0, &tilted.0), ("trace", &mapped.1, &tilted.1)] {
            let worst = worst_relative(a, b);
            println!("{what} ({pass}): {worst:.1e} relative to the tilted normal");
            assert!(worst <= 1e-5, "{what} ({pass}): {worst} relative to the tilted normal");
        }
        // The negative control: the lean shows. Measured 0.091 (red lean), 0.35 (green), 0.50
        // (mirrored) relative to the flat floor; an ignored map gives exactly 0, so 0.05, about
        // half the smallest, separates them.
        let shown = worst_relative(&mapped.0, &flat_raster);
        println!("{what}: the map changed the floor by {shown:.3}");
        assert!(shown > 0.05, "{what}: the map changed the floor by only {shown}");
    }
}

/// A height ramp h = 16t − ½ across the texture (texel i holds i; bilinear, read through
/// t = ¼ + ½·uv so the one-texel differences stay inside the ramp) rises by 8 per unit of u or v.
/// The floor spans 4 world units per unit uv, u along local +x and v along local −y, so a bump
/// scale of 0.3 is a slope of 8·0.3/4 = 0.6 along +x (the u ramp), −y (the v ramp), or −x (the u
/// ramp on mirrored uvs), and the bumped normal is the floor's tilted away from the rise:
/// (−0.6, 0, 1), (0, 0.6, 1), (0.6, 0, 1).
pub fn a_height_ramp_bumps_as_the_slope_it_gives(on: &On) {
    let dir = temp_dir("bump-maps");
    let cases = [
        ("u ramp", false, false, Vec3::new(-0.6, 0.0, 1.0)),
        ("v ramp", true, false, Vec3::new(0.0, 0.6, 1.0)),
        ("u ramp, mirrored uvs", false, true, Vec3::new(0.6, 0.0, 1.0)),
    ];
    let flat = scene(&dir, "flat", None, false);
    for (i, (what, along_v, mirrored, normal)) in cases.into_iter().enumerate() {
        let ramp = height_ramp(&dir, &format!("ramp{i}"), along_v);
        let field = format!(
            r#", bump: Texture(file: "{ramp}", factor: 0.3, filter: Bilinear, transform: (offset: (0.25, 0.25), scale: (0.5, 0.5)))"#
        );
        let bumped = films(on, &scene(&dir, &format!("bumped{i}"), Some(&field), false), mirrored, None);
        let tilted = films(on, &flat, mirrored, Some(normal));
        for (pass, a, b) in [("raster", &bumped.0, &tilted.0), ("trace", &bumped.1, &tilted.1)] {
            let worst = worst_relative(a, b);
            println!("{what} ({pass}): {worst:.1e} relative to the tilted normal");
            // The ramp's bilinear texels and one-texel differences are exact to a few ULP:
            // measured at most 8.2e-7 on the CPU, 2.3e-6 on wgpu (whose raster takes the
            // gradient from screen derivatives).
            assert!(worst <= 1e-5, "{what} ({pass}): {worst} relative to the tilted normal");
        }
    }
}

/// A white floor in a furnace with a map pointing 27° under its surface: the shading normal is
/// kept just above the horizon (`math::mapped_normal`) and the integrators refuse directions
/// the two normals disagree on, so every pixel reflects at most the furnace's 1 (measured 0.26 on
/// average: at most half of the hemisphere is above both normals, and pixels whose view is
/// below the shading normal reflect nothing).
pub fn a_normal_map_under_the_surface_leaks_no_light(on: &On) {
    let dir = temp_dir("normal-map-furnace");
    let map = normal_map(&dir, "under", Vec3::new(1.0, 0.0, -0.5));
    let mut e = on.place(engine(&scene(&dir, "under", Some(&normal_field(&map)), true)));
    let film = on.trace(&mut e, SIDE, SIDE, TraceOptions { spp: 64, ..TraceOptions::default() });
    let (mean, variance) = (film.mean(), film.variance());
    let worst = mean
        .pixels()
        .iter()
        .zip(variance.pixels())
        .map(|(m, v)| (m.x - 3.0 * v.x.sqrt(), m.x))
        .fold((f32::MIN, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    assert!(mean.all_finite(), "a pixel is not finite");
    assert!(worst.0 <= 1.0, "a pixel reflects {} (3σ below: {}) of the furnace's 1", worst.1, worst.0);
    println!("normal map under the surface: pixels {:.3} on average", mean.mean().x);
}
