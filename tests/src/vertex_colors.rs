//! Vertex colours, the same test body on each backend: a white floor whose four vertices carry
//! one colour c renders as the floor with albedo c, raster and traced (direct), to the rounding
//! of interpolating c with weights that sum to 1 within a few ULP; a
//! floor red on its left vertices and blue on its right leans red on the left of the view and
//! blue on the right, mirror-symmetrically (raster and trace agree on it).

use std::path::{Path, PathBuf};

use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::components::Integrator;
use candela_engine::frame::{PassId, RenderMode, TraceOptions};
use candela_engine::image::Film;
use candela_engine::mesh::Mesh;
use glam::Vec4;

use crate::{On, engine, frame_on, temp_dir};

const SIDE: u32 = 24;

/// A Diffuse floor of albedo `albedo` under a sun, seen from above; its quad fills the view.
fn scene(dir: &Path, name: &str, albedo: &str) -> PathBuf {
    let ron = format!(
        r#"Scene(
    materials: {{ "floor": Diffuse(albedo: {albedo}) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 1, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 2), mesh: Quad, material: "floor"),
        (name: "sun", transform: LookAt(eye: (1, 2, 0.5), target: (0, 0, 0)), light: Directional(irradiance: 3)),
    ],
)"#
    );
    crate::write_scene(dir, name, &ron)
}

/// Gives the floor's quad the vertex colours `colors`.
pub fn color_floor(e: &mut Engine, colors: [Vec4; 4]) {
    let mut meshes = e.world_mut().resource_mut::<Assets<Mesh>>();
    let handle = meshes.iter().map(|(h, _)| h).next().expect("the floor's quad");
    *meshes.get_mut(handle) = candela_engine::mesh::quad().with_colors(colors.to_vec()).unwrap();
}

/// The raster and the direct-lit traced (4 spp) films of `path` on `on`, its floor coloured.
fn films(on: &On, path: &Path, colors: Option<[Vec4; 4]>) -> (Film, Film) {
    let mut e = on.place(engine(path));
    if let Some(c) = colors {
        color_floor(&mut e, c);
    }
    e.world_mut().insert_resource(RenderMode::default());
    frame_on(&mut e, on.backend(), &[PassId::Raster]);
    let camera = e.cameras()[0];
    let raster = e.frame(camera).expect("a film").clone();
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    (raster, on.trace(&mut e, SIDE, SIDE, direct).mean())
}

pub fn vertex_colors_multiply_the_base_color(on: &On) {
    let dir = temp_dir("vertex-colors");
    let c = Vec4::new(0.25, 0.5, 0.75, 1.0);
    let coloured = films(on, &scene(&dir, "white", "1"), Some([c; 4]));
    let constant = films(on, &scene(&dir, "constant", "(0.25, 0.5, 0.75)"), None);
    for (pass, a, b) in [("raster", &coloured.0, &constant.0), ("trace", &coloured.1, &constant.1)] {
        let worst = a
            .pixels()
            .iter()
            .zip(b.pixels())
            .map(|(x, y)| ((*x - *y).abs() / y.max(glam::Vec3::splat(1e-3))).max_element())
            .fold(0.0f32, f32::max);
        println!("uniform vertex colour ({pass}): {worst:.1e} relative to the albedo");
        assert!(worst <= 1e-5, "{pass}: a uniform vertex colour is {worst} from the albedo");
    }
    // The quad's vertices 0 and 3 are its left (−x), 1 and 2 its right.
    let (red, blue) = (Vec4::new(1.0, 0.0, 0.0, 1.0), Vec4::new(0.0, 0.0, 1.0, 1.0));
    let (raster, traced) = films(on, &scene(&dir, "gradient", "1"), Some([red, blue, blue, red]));
    for (pass, film) in [("raster", &raster), ("trace", &traced)] {
        let (left, right) = (film.mean_over(0, 0, 2, SIDE), film.mean_over(SIDE - 2, 0, SIDE, SIDE));
        // The view sees the middle 29% of the 4 m floor, so the edges hold mixtures: red leads on
        // the left and blue on the right by the same factor (the sun lights both alike).
        let (l, r) = (left.x / left.z, right.z / right.x);
        println!("gradient ({pass}): {l:.4} on the left, {r:.4} on the right");
        // 1.5: the red lead measured 1.72 on every renderer, about 1.5 × 1.15, a bound well below
        // it and far above the 1.0 of no gradient. 1%: the traced samples' jitter, measured 0.2%
        // (5× below); the raster's equal to 5 digits.
        assert!(l > 1.5 && (l - r).abs() < 1e-2 * l, "{pass}: left {left}, right {right}");
        let middle = film.mean_over(SIDE / 2 - 1, 0, SIDE / 2 + 1, SIDE);
        assert!(middle.x > 0.0 && middle.z > 0.0 && middle.y == 0.0, "{pass}: middle {middle}");
    }
    // Raster and trace shade the same colours: their image means agree (measured 0.01%).
    let (r, t) = (raster.mean(), traced.mean());
    println!("gradient: raster mean {r}, traced {t}");
    assert!(((r - t) / t).abs().max_element() < 0.01, "raster {r} against traced {t}");
}
