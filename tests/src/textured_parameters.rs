//! Every scalar parameter from a texture, the same test body on each backend: a floor whose
//! parameter comes from a two-texel texture (left half one value, right half another) renders
//! each half bit for bit as the floor with that value as a constant does, raster and traced
//! (direct lighting: a pixel then depends on its own hits alone). The texture holds other
//! values in its other channels, so a parameter that read the wrong channel, or was not
//! resolved at all, would match neither constant.

use std::path::{Path, PathBuf};

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::{Film, write_rgb8_png};

use crate::emission_textures::raster;
use crate::{On, engine, temp_dir};

/// Pixels across; the halves meet at the middle column, and `BAND` columns either side of it
/// are left out (a pixel's samples and footprint may reach across).
const SIDE: u32 = 32;
const BAND: u32 = 3;

/// (what, the floor's material with `{p}` where the parameter goes, the parameter from the
/// texture, its two values as constants). Texel codes: left (R 0, G 255, B 51), right (R 255,
/// G 51, B 255), read as linear: 0, 1, 0.2 exactly in f32 (51/255 rounds to 0.2's f32, and
/// 64 × it to 12.8's).
const CASES: [(&str, &str, &str, [&str; 2]); 5] = [
    (
        "Pbr roughness (G)",
        "Pbr(base_color: 0.8, metallic: 0.5, roughness: {p})",
        "Texture(file: \"two.png\", channel: G, filter: Nearest)",
        ["1", "0.2"],
    ),
    (
        "Pbr metallic (B)",
        "Pbr(base_color: (0.9, 0.6, 0.3), metallic: {p}, roughness: 0.4)",
        "Texture(file: \"two.png\", channel: B, filter: Nearest)",
        ["0.2", "1"],
    ),
    (
        "BlinnPhong shininess (G × 64)",
        "BlinnPhong(diffuse: 0.3, specular: 0.6, shininess: {p})",
        "Texture(file: \"two.png\", channel: G, factor: 64, filter: Nearest)",
        ["64", "12.8"],
    ),
    (
        "Conductor roughness (G)",
        "Conductor(eta: (0.2, 0.9, 1.1), k: (3.9, 2.4, 2.2), roughness: {p})",
        "Texture(file: \"two.png\", channel: G, filter: Nearest)",
        ["1", "0.2"],
    ),
    (
        "Dielectric roughness (G)",
        "Dielectric(ior: 1.5, roughness: {p})",
        "Texture(file: \"two.png\", channel: G, filter: Nearest)",
        ["1", "0.2"],
    ),
];

/// The floor (a 6 m square) under a point light, seen from straight above.
fn scene(dir: &Path, name: &str, material: &str) -> PathBuf {
    let ron = format!(
        r#"Scene(
    materials: {{ "floor": {material} }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 3), mesh: Quad, material: "floor"),
        (name: "lamp", transform: Trs(translation: (0.4, 1.2, 0.3)), light: Point(intensity: 4)),
    ],
)"#
    );
    crate::write_scene(dir, name, &ron)
}

/// Which of `constants` equals `film` bit for bit on columns `columns`, if one does.
fn matching(film: &Film, constants: &[Film; 2], columns: std::ops::Range<u32>) -> Option<usize> {
    let same = |c: &Film| (0..SIDE).all(|y| columns.clone().all(|x| film.get(x, y) == c.get(x, y)));
    constants.iter().position(same)
}

pub fn every_scalar_parameter_reads_its_texture(on: &On) {
    let dir = temp_dir("textured-parameters");
    write_rgb8_png(&[0, 255, 51, 255, 51, 255], 2, 1, &dir.join("two.png")).unwrap();
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    for (i, (what, material, texture, values)) in CASES.iter().enumerate() {
        let path = |tag: &str, p: &str| scene(&dir, &format!("{i}-{tag}"), &material.replace("{p}", p));
        let textured = path("textured", texture);
        let constants = [path("a", values[0]), path("b", values[1])];
        let traced = |p: &Path| {
            let mut e = on.place(engine(p));
            on.trace(&mut e, SIDE, SIDE, direct).mean()
        };
        for (pass, render) in [("raster", &(|p: &Path| raster(on, p)) as &dyn Fn(&Path) -> Film), ("trace", &traced)] {
            let film = render(&textured);
            let constant = [render(&constants[0]), render(&constants[1])];
            assert!(constant[0].pixels() != constant[1].pixels(), "{what} ({pass}): the two values look alike");
            let left = matching(&film, &constant, 0..SIDE / 2 - BAND);
            let right = matching(&film, &constant, SIDE / 2 + BAND..SIDE);
            assert!(
                matches!((left, right), (Some(l), Some(r)) if l != r),
                "{what} ({pass}): the halves match constants {left:?} and {right:?}"
            );
        }
    }
}
