//! Textures under flat shading, the same test body on each rasterizer: a flat-shaded triangle
//! reads its textures once, at its centroid, where it is lit (a point lookup). The floor quad's
//! two triangles meet on its diagonal; with a texture black on its left half and white on its
//! right, the lower-right triangle (centroid at u = ⅔) is lit white all over, the left half of
//! the floor included, and the upper-left one (u = ⅓) black; a Phong-shaded floor shows the
//! halves instead.

use std::path::{Path, PathBuf};

use candela_engine::image::{Film, write_rgb8_png};

use crate::emission_textures::raster;
use crate::{On, temp_dir};

const SIDE: u32 = 32;

/// The floor (the quad laid flat, filling the view) under a sun, with `shading`.
fn scene(dir: &Path, name: &str, albedo: &str, shading: &str) -> PathBuf {
    let ron = format!(
        r#"Scene(
    materials: {{ "floor": Diffuse(albedo: {albedo}, shading: {shading}) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 1, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 0.5), mesh: Quad, material: "floor"),
        (name: "sun", transform: LookAt(eye: (1, 2, 0.5), target: (0, 0, 0)), light: Directional(irradiance: 3)),
    ],
)"#
    );
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, ron).unwrap();
    path
}

/// Pixel (x, y) of `film` equals `of`'s.
fn same(film: &Film, of: &Film, x: u32, y: u32) -> bool {
    film.get(x, y) == of.get(x, y)
}

pub fn flat_shading_reads_textures_at_the_centroid(on: &On) {
    let dir = temp_dir("flat-textures");
    write_rgb8_png(&[0, 0, 0, 255, 255, 255], 2, 1, &dir.join("half.png")).unwrap();
    let texture = r#"Texture(file: "half.png", filter: Nearest)"#;
    let flat = raster(on, &scene(&dir, "flat", texture, "Flat"));
    let phong = raster(on, &scene(&dir, "phong", texture, "Phong"));
    let [white, black] = ["1", "0"].map(|a| raster(on, &scene(&dir, &format!("flat-{a}"), a, "Flat")));
    // Sample points well inside each triangle and each half: the view spans ±0.577 m, the
    // floor ±0.5 m, so pixel columns 4…27 see it; image up is −z (the quad's +y, v's −).
    // Lower-right triangle, left half (x < 0): white under flat shading, black under Phong.
    let (lower_right_left_half, upper_left_right_half) = ((12, 24), (20, 8));
    let (x, y) = lower_right_left_half;
    assert!(same(&flat, &white, x, y), "flat ({x}, {y}): {} against white {}", flat.get(x, y), white.get(x, y));
    assert!(phong.get(x, y) == glam::Vec3::ZERO, "phong ({x}, {y}): {}", phong.get(x, y));
    let (x, y) = upper_left_right_half;
    assert!(same(&flat, &black, x, y), "flat ({x}, {y}): {} against black {}", flat.get(x, y), black.get(x, y));
    // The white half lit by the sun: measured 0.83 on the CPU; 0.1 is an eighth of it, far
    // above the black half's exact 0.
    println!("phong white half: {}", phong.get(x, y).x);
    assert!(phong.get(x, y).x > 0.1, "phong ({x}, {y}): {}", phong.get(x, y));
}
