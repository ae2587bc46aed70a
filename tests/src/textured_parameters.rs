//! Every scalar parameter and every tint from a texture, the same test body on each backend: a
//! floor whose parameter comes from a two-texel texture (left half one value, right half
//! another) renders each half bit for bit as the floor with that value as a constant does,
//! raster and traced (direct lighting: a pixel then depends on its own hits alone). The scalar
//! texture holds other values in its other channels, so a parameter that read the wrong
//! channel, or was not resolved at all, would match neither constant; the tint texture's two
//! colours differ from each other and from white (the texture ignored).
//!
//! A dielectric's tint colours its transmission, so its floor is lit from below and traced
//! only: the rasterizers draw a dielectric's reflection alone (`Surface::eval`), which no tint
//! changes.

use std::path::{Path, PathBuf};

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::{Film, write_rgb8_png};

use crate::emission_textures::raster;
use crate::{On, engine, temp_dir};

/// Pixels across; the halves meet at the middle column, and `BAND` columns either side of it
/// are left out (a pixel's samples and footprint may reach across).
/// A pass's frame of a scene file.
type FrameOf<'a> = &'a dyn Fn(&Path) -> Film;

const SIDE: u32 = 32;
const BAND: u32 = 3;

/// One parameter driven by a texture.
struct Case {
    what: &'static str,
    /// The floor's material, with `{p}` where the parameter goes.
    material: &'static str,
    /// The parameter from the texture.
    texture: &'static str,
    /// The texture's two values as constants, left then right.
    values: [&'static str; 2],
    /// The lamp below the floor (seen through it), and the floor traced only.
    lit_through: bool,
}

/// Scalar texel codes (`two.png`, linear data): left (R 0, G 255, B 51), right (R 255, G 51,
/// B 255), read as 0, 1, 0.2 exactly in f32 (51/255 rounds to 0.2's f32, and 64 × it to
/// 12.8's). Tint texel codes (`tint.png`, sRGB colour): left (255, 0, 255), right (0, 255,
/// 255), whose codes 0 and 255 decode to 0 and 1 exactly.
const CASES: [Case; 7] = [
    Case {
        what: "Pbr roughness (G)",
        material: "Pbr(base_color: 0.8, metallic: 0.5, roughness: {p})",
        texture: SCALAR_G,
        values: ["1", "0.2"],
        lit_through: false,
    },
    Case {
        what: "Pbr metallic (B)",
        material: "Pbr(base_color: (0.9, 0.6, 0.3), metallic: {p}, roughness: 0.4)",
        texture: "Texture(file: \"two.png\", channel: B, filter: Nearest)",
        values: ["0.2", "1"],
        lit_through: false,
    },
    Case {
        what: "BlinnPhong shininess (G × 64)",
        material: "BlinnPhong(diffuse: 0.3, specular: 0.6, shininess: {p})",
        texture: "Texture(file: \"two.png\", channel: G, factor: 64, filter: Nearest)",
        values: ["64", "12.8"],
        lit_through: false,
    },
    Case {
        what: "Conductor roughness (G)",
        material: "Conductor(eta: (0.2, 0.9, 1.1), k: (3.9, 2.4, 2.2), roughness: {p})",
        texture: SCALAR_G,
        values: ["1", "0.2"],
        lit_through: false,
    },
    Case {
        what: "Dielectric roughness (G)",
        material: "Dielectric(ior: 1.5, roughness: {p})",
        texture: SCALAR_G,
        values: ["1", "0.2"],
        lit_through: false,
    },
    Case {
        what: "Conductor tint (RGB)",
        material: "Conductor(eta: (0.2, 0.9, 1.1), k: (3.9, 2.4, 2.2), roughness: 0.5, tint: {p})",
        texture: TINT,
        values: TINTS,
        lit_through: false,
    },
    Case {
        what: "Dielectric tint (RGB, on the transmission)",
        material: "Dielectric(ior: 1.5, roughness: 0.5, tint: {p})",
        texture: TINT,
        values: TINTS,
        lit_through: true,
    },
];

const SCALAR_G: &str = "Texture(file: \"two.png\", channel: G, filter: Nearest)";
const TINT: &str = "Texture(file: \"tint.png\", filter: Nearest)";
const TINTS: [&str; 2] = ["(1, 0, 1)", "(0, 1, 1)"];

/// The floor (a 6 m square) under a point light (or over it, `below`), seen from straight
/// above.
fn scene(dir: &Path, name: &str, material: &str, below: bool) -> PathBuf {
    let lamp_y = if below { -1.2 } else { 1.2 };
    let ron = format!(
        r#"Scene(
    materials: {{ "floor": {material} }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 3), mesh: Quad, material: "floor"),
        (name: "lamp", transform: Trs(translation: (0.4, {lamp_y}, 0.3)), light: Point(intensity: 4)),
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

pub fn every_scalar_and_tint_parameter_reads_its_texture(on: &On) {
    let dir = temp_dir("textured-parameters");
    write_rgb8_png(&[0, 255, 51, 255, 51, 255], 2, 1, &dir.join("two.png")).unwrap();
    write_rgb8_png(&[255, 0, 255, 0, 255, 255], 2, 1, &dir.join("tint.png")).unwrap();
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    for (i, case) in CASES.iter().enumerate() {
        let what = case.what;
        let path =
            |tag: &str, p: &str| scene(&dir, &format!("{i}-{tag}"), &case.material.replace("{p}", p), case.lit_through);
        let textured = path("textured", case.texture);
        let constants = [path("a", case.values[0]), path("b", case.values[1])];
        let traced = |p: &Path| {
            let mut e = on.place(engine(p));
            on.trace(&mut e, SIDE, SIDE, direct).mean()
        };
        let rastered = |p: &Path| raster(on, p);
        let mut passes: Vec<(&str, FrameOf)> = vec![("trace", &traced)];
        if !case.lit_through {
            passes.push(("raster", &rastered));
        }
        for (pass, render) in passes {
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
