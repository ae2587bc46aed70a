//! Normal maps, the same test body on each backend: a flat floor with a constant normal map
//! shades as the same floor whose vertex normals are the direction the map gives, raster and
//! traced (direct light from a sun: a pixel depends on its own normal alone), for a map
//! leaning along the tangent (red), along the bitangent (green: up the image), and on a copy
//! whose uvs are mirrored (the lean turns with the image); and a map that points under the
//! surface lights no more than a white floor can reflect (a furnace).

use std::path::{Path, PathBuf};

use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::Film;
use candela_engine::mesh::Mesh;
use glam::{Vec2, Vec3};

use crate::{On, engine, frame_on, temp_dir};

const SIDE: u32 = 24;

/// A 1×1 float (EXR) normal map holding the tangent-space direction `m` (encoded (m + 1)/2).
fn normal_map(dir: &Path, name: &str, m: Vec3) -> String {
    let t = (m.normalize() + Vec3::ONE) * 0.5;
    let file = format!("{name}.exr");
    image::Rgb32FImage::from_raw(1, 1, t.to_array().to_vec()).unwrap().save(dir.join(&file)).unwrap();
    file
}

/// A floor (the quad laid flat, its local +x along world +x, +y along −z) under a sun, seen from
/// above; `normal` its material's normal-map field, if any; a furnace instead of the sun when
/// `furnace`.
fn scene(dir: &Path, name: &str, normal: Option<&str>, furnace: bool) -> PathBuf {
    let normal = normal.map_or(String::new(), |file| format!(r#", normal: Texture(file: "{file}", filter: Nearest)"#));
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
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, ron).unwrap();
    path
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
    let raster = {
        e.world_mut().insert_resource(candela_engine::frame::RenderMode::default());
        frame_on(&mut e, on.backend(), &[candela_engine::frame::PassId::Raster]);
        let camera = e.cameras()[0];
        e.frame(camera).expect("a film").clone()
    };
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    (raster, on.trace(&mut e, SIDE, SIDE, direct).mean())
}

/// The largest difference between two films relative to the brighter pixel (floored at 1e-3).
fn worst_relative(a: &Film, b: &Film) -> f32 {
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
        let mapped = films(on, &scene(&dir, &format!("mapped{i}"), Some(&map), false), mirrored, None);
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

/// A white floor in a furnace with a map pointing 27° under its surface: the shading normal is
/// kept just above the horizon (`math::mapped_normal`) and the integrators refuse directions
/// the two normals disagree on, so every pixel reflects at most the furnace's 1 (measured 0.26 on
/// average: at most half of the hemisphere is above both normals, and pixels whose view is
/// below the shading normal reflect nothing).
pub fn a_normal_map_under_the_surface_leaks_no_light(on: &On) {
    let dir = temp_dir("normal-map-furnace");
    let map = normal_map(&dir, "under", Vec3::new(1.0, 0.0, -0.5));
    let mut e = on.place(engine(&scene(&dir, "under", Some(&map), true)));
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
