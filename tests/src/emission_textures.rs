//! Textured emission, the same test body on each backend: a ceiling panel whose emission texture
//! is black on its left half and white on its right lights a floor as the right half alone
//! does. The traced films of the two scenes are the same estimator (`stats`' block z-tests),
//! through light sampling (a sample's radiance read at its point), BSDF hits and MIS, and the
//! panel seen directly; the whole panel shining (the texture ignored) is rejected. The
//! rasterizer's area lights shine with each triangle's mean: a uniform grey texture lights and
//! looks as its constant does.

use std::path::{Path, PathBuf};

use candela_engine::frame::TraceOptions;
use candela_engine::image::{Film, write_rgb8_png};
use candela_engine::texture::ColorSpace;

use crate::stats::{FilmStats, SceneComparison, Verdict, smallest_detected_bias};
use crate::{On, engine, temp_dir};

/// The panel's radiance, the floor's albedo.
const RADIANCE: f32 = 6.0;

/// The scene with `panel` (entities or nothing) under a 2 m square ceiling at y = 1, facing
/// down, over a floor; the camera sees both. `texture.png` sits beside it.
fn scene(dir: &Path, name: &str, materials: &str, panel: &str) -> PathBuf {
    let ron = format!(
        r#"Scene(
    materials: {{
        "floor": Diffuse(albedo: 0.7),
        "dark": Diffuse(albedo: 0),
        {materials}
    }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 0.5, 2.5), target: (0, 0.45, 0)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: 48, height: 32, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 3), mesh: Quad, material: "floor"),
        {panel}
    ],
)"#
    );
    crate::write_scene(dir, name, &ron)
}

/// The textured panel, the right half alone, and the whole panel shining.
pub fn scenes() -> [PathBuf; 3] {
    let dir = temp_dir("emission-texture");
    // 2×1 texels, nearest: u < ½ black, u ≥ ½ white (sRGB 255 decodes to 1).
    write_rgb8_png(&[0, 0, 0, 255, 255, 255], 2, 1, &dir.join("half.png")).unwrap();
    let down = "rotation: Euler((90, 0, 0))";
    [
        scene(
            &dir,
            "textured",
            &format!(r#""panel": Emissive(radiance: Texture(file: "half.png", filter: Nearest, factor: {RADIANCE})),"#),
            &format!(
                r#"(name: "panel", transform: Trs(translation: (0, 1, 0), {down}), mesh: Quad, material: "panel"),"#
            ),
        ),
        scene(
            &dir,
            "halves",
            &format!(r#""panel": Emissive(radiance: {RADIANCE}),"#),
            &format!(
                r#"(name: "right", transform: Trs(translation: (0.5, 1, 0), {down}, scale: (0.5, 1, 1)), mesh: Quad, material: "panel"),
        (name: "left", transform: Trs(translation: (-0.5, 1, 0), {down}, scale: (0.5, 1, 1)), mesh: Quad, material: "dark"),"#
            ),
        ),
        scene(
            &dir,
            "whole",
            &format!(r#""panel": Emissive(radiance: {RADIANCE}),"#),
            &format!(
                r#"(name: "panel", transform: Trs(translation: (0, 1, 0), {down}), mesh: Quad, material: "panel"),"#
            ),
        ),
    ]
}

pub fn a_half_black_emission_texture_shines_as_the_white_half(on: &On) {
    let [textured, halves, whole] = scenes();
    let trace = |path: &Path, seed: u64| {
        let mut e = on.place(engine(path));
        FilmStats::of(&on.trace(&mut e, 48, 32, TraceOptions { spp: 64, seed, ..TraceOptions::default() }))
    };
    let (a, b, c) = (trace(&textured, 1), trace(&halves, 2), trace(&whole, 3));
    let same = Verdict::of(&[SceneComparison::new("textured against halves", &a, &b)]);
    assert!(same.rejected.is_none(), "{:?}", same.rejected);
    let control = Verdict::of(&[SceneComparison::new("textured against the whole panel", &a, &c)]);
    assert!(control.rejected.is_some(), "the texture made no difference: {control:?}");
    let power = smallest_detected_bias(&[("textured".into(), a, b)]);
    println!(
        "emission texture: smallest block p {:.3}; the whole panel rejected ({}); smallest bias detected {:.2}%",
        same.smallest_block_p,
        control.rejected.unwrap_or_default(),
        100.0 * power
    );
}

/// The raster frame of the scene at `path` on `on`.
pub fn raster(on: &On, path: &Path) -> Film {
    crate::raster_frame(on, &mut on.place(engine(path)))
}

/// The panel textured with one grey texel (sRGB code 188) against the panel given that texel's
/// value as a constant, and against the texture ignored.
pub fn a_grey_emission_texture_rasterizes_as_its_constant(on: &On) {
    let dir = temp_dir("emission-grey");
    write_rgb8_png(&[188; 3], 1, 1, &dir.join("grey.png")).unwrap();
    let grey = ColorSpace::Srgb.decode8(188);
    let panel = r#"(name: "panel", transform: Trs(translation: (0, 1, 0), rotation: Euler((90, 0, 0))), mesh: Quad, material: "panel"),"#;
    let textured = format!(r#""panel": Emissive(radiance: Texture(file: "grey.png", factor: {RADIANCE})),"#);
    let constant = format!(r#""panel": Emissive(radiance: {}),"#, RADIANCE * grey);
    let ignored = format!(r#""panel": Emissive(radiance: {RADIANCE}),"#);
    let [t, k, i] = [("grey", textured), ("constant", constant), ("ignored", ignored)]
        .map(|(name, material)| raster(on, &scene(&dir, name, &material, panel)));
    // The texel times the factor against their product written out: f32 rounding of the
    // product and of the decimal, a few ULP (measured 0 on every backend).
    let worst = t
        .pixels()
        .iter()
        .zip(k.pixels())
        .map(|(a, b)| ((*a - *b).abs() / b.max(glam::Vec3::splat(1e-3))).max_element())
        .fold(0.0f32, f32::max);
    assert!(worst <= 1e-5, "grey texture against its constant: {worst} relative");
    let ratio = t.mean().x / i.mean().x;
    // Every pixel is linear in the panel's radiance (no tonemap): the ratio is the texel's up to
    // the film's rounding, which on the GPU's half-float MSAA target is 2⁻¹² relative per pixel
    // in each film (measured: equal to 6 digits on the CPU, 3.4e-4 relative on llvmpipe GL).
    assert!((ratio - grey).abs() <= grey / 1024.0, "the texture ignored: mean ratio {ratio}, texel {grey}");
    println!(
        "grey emission texture: {worst:.1e} relative to its constant; {ratio:.4} of the untextured panel (texel {grey:.4})"
    );
}
