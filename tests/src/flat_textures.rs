//! Textures under the vertex- and face-lit shading frequencies, the same test bodies on each
//! rasterizer. A flat-shaded triangle reads its textures once, at its centroid, where it is lit
//! (a point lookup): the floor quad's two triangles meet on its diagonal; with a texture black
//! on its left half and white on its right, the lower-right triangle (centroid at u = ⅔) is lit
//! white all over, the left half of the floor included, and the upper-left one (u = ⅓) black; a
//! Phong-shaded floor shows the halves instead. A Gouraud-shaded vertex reads its textures at its
//! own uv (a point lookup) and the lit colours are interpolated: a floor textured with four
//! texels, one at each corner, shades as the untextured floor whose vertex colours are those
//! texels; a Phong-shaded floor shows the four texels as quadrants instead.

use std::path::{Path, PathBuf};

use candela_engine::image::{Film, write_rgb8_png};
use glam::Vec4;

use crate::emission_textures::raster;
use crate::normal_maps::worst_relative;
use crate::vertex_colors::color_floor;
use crate::{On, engine, temp_dir};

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
    crate::write_scene(dir, name, &ron)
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
    // The white half lit by the sun: measured 0.83 on the CPU; the bound 0.1 is an eighth of
    // it, far above the black half's exact 0 (what reading the wrong texel gives).
    println!("phong white half: {}", phong.get(x, y).x);
    assert!(phong.get(x, y).x > 0.1, "phong ({x}, {y}): {}", phong.get(x, y));
}

/// The four texels (linear greys, a float image): (0, 0) 0.2, (1, 0) 0.4, (0, 1) 0.6, (1, 1) 0.8.
const TEXELS: [f32; 4] = [0.2, 0.4, 0.6, 0.8];

pub fn gouraud_shading_reads_textures_at_the_vertices(on: &On) {
    let dir = temp_dir("gouraud-textures");
    let texels: Vec<f32> = TEXELS.iter().flat_map(|&t| [t; 3]).collect();
    image::Rgb32FImage::from_raw(2, 2, texels).unwrap().save(dir.join("corners.exr")).unwrap();
    // Clamped, so a corner's uv (0 or 1) reads its own corner texel.
    let texture = r#"Texture(file: "corners.exr", filter: Nearest, wrap: (u: Clamp, v: Clamp))"#;
    let gouraud = raster(on, &scene(&dir, "gouraud", texture, "Gouraud"));
    let phong = raster(on, &scene(&dir, "phong", texture, "Phong"));
    // The quad's corners and their uvs (`mesh::quad`): (−1, −1) at (0, 1), (1, −1) at (1, 1),
    // (1, 1) at (1, 0), (−1, 1) at (0, 0): texels (0, 1), (1, 1), (1, 0), (0, 0).
    let corners = [TEXELS[2], TEXELS[3], TEXELS[1], TEXELS[0]].map(|t| Vec4::new(t, t, t, 1.0));
    let colored = {
        let mut e = on.place(engine(&scene(&dir, "colored", "1", "Gouraud")));
        color_floor(&mut e, corners);
        crate::raster_frame(on, &mut e)
    };
    // The same vertex colours, lit the same way and interpolated the same way: measured equal to
    // the bit on the CPU, lavapipe and llvmpipe GL; 1e-6 relative allows a backend's rounding.
    let worst = worst_relative(&gouraud, &colored);
    println!("gouraud with textures against vertex colours: {worst:.1e} relative");
    assert!(worst <= 1e-6, "gouraud with textures differs from the vertex colours by {worst}");
    // The negative control: Phong reads the texels per pixel, a quadrant each (measured 0.59
    // relative to the interpolated floor on all three; a tenth of that separates them).
    let shown = worst_relative(&phong, &gouraud);
    println!("phong against gouraud: {shown:.3}");
    assert!(shown > 0.05, "phong shading shows no quadrants: {shown}");
}
