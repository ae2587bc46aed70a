//! Shading frequencies and the documented scene format.

use std::collections::HashSet;

use candela_tests::{engine_from_ron, render};

fn sphere_with(shading: &str) -> candela_engine::image::Film {
    let mut e = engine_from_ron(&format!(
        r#"Scene(
            materials: {{ "m": BlinnPhong(diffuse: (0.2, 0.3, 0.8), specular: 0.5, shininess: 30, shading: {shading}) }},
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 0, 3), target: (0, 0, 0)),
                 camera: (projection: Perspective(fov: Vertical(45), near: 0.1, far: 10), width: 64, height: 64)),
                (name: "ball", mesh: Sphere(radius: 1, subdivisions: 1), material: "m"),
                (name: "lamp", transform: Trs(translation: (1.5, 1.5, 3)), light: Point(intensity: 10)),
            ],
        )"#
    ))
    .unwrap();
    render(&mut e)
}

fn distinct(film: &candela_engine::image::Film) -> usize {
    film.pixels()
        .iter()
        .filter(|p| p.max_element() > 0.0)
        .map(|p| p.to_array().map(f32::to_bits))
        .collect::<HashSet<_>>()
        .len()
}

#[test]
fn flat_shading_gives_one_colour_per_triangle_gouraud_and_phong_vary_smoothly() {
    // Subdivisions 1: 8 segments × 4 rings = 48 triangles, at most ~half of them facing us.
    let flat = sphere_with("Flat");
    let gouraud = sphere_with("Gouraud");
    let phong = sphere_with("Phong");
    assert!(distinct(&flat) <= 48, "flat: {} colours", distinct(&flat));
    assert!(distinct(&gouraud) > 500, "gouraud: {} colours", distinct(&gouraud));
    assert!(distinct(&phong) > 500, "phong: {} colours", distinct(&phong));
    // Per-pixel lighting of a coarse sphere finds a sharper, brighter highlight than
    // interpolated vertex colours.
    let peak = |f: &candela_engine::image::Film| f.pixels().iter().map(|p| p.z).fold(0.0, f32::max);
    assert!(peak(&phong) > peak(&gouraud), "phong {} vs gouraud {}", peak(&phong), peak(&gouraud));
}

#[test]
fn the_annotated_example_in_scenes_readme_loads_and_renders() {
    let readme = std::fs::read_to_string(candela_tests::scene("README.md")).unwrap();
    let start = readme.find("```ron\n").expect("a ron block") + "```ron\n".len();
    let end = start + readme[start..].find("```").unwrap();
    // The example's textures, where its paths say, beside the scene file.
    let dir = candela_tests::temp_dir("readme");
    std::fs::create_dir_all(dir.join("textures")).unwrap();
    for entry in std::fs::read_dir(candela_tests::scene("textures")).unwrap() {
        let file = entry.unwrap().path();
        std::fs::copy(&file, dir.join("textures").join(file.file_name().unwrap())).unwrap();
    }
    let path = dir.join("example.ron");
    std::fs::write(&path, &readme[start..end]).unwrap();
    let mut e = candela_tests::engine(&path);
    let film = render(&mut e);
    assert!(film.all_finite() && film.mean().max_element() > 0.0);
}
