//! Occlusion maps, the same test body on each backend: under ambient light alone, a floor whose
//! occlusion map is 1 on its left half and 0.2 on its right rasterizes as the floor without one
//! on the left, bit for bit, and times 1 + strength·(0.2 − 1) on the right (0.2 at strength 1,
//! 0.6 at strength ½); the traced frame ignores the map (the tracer finds occlusion by tracing):
//! the same bits with it as without.

use std::path::{Path, PathBuf};

use candela_engine::frame::TraceOptions;
use candela_engine::image::{Film, write_rgb8_png};

use crate::emission_textures::raster;
use crate::{On, engine, temp_dir};

const SIDE: u32 = 32;
/// Columns either side of the middle left out (pixels whose footprint reaches across).
const BAND: u32 = 3;

/// The floor lit by ambient radiance 1 alone (raster) or a furnace (trace), seen from above.
fn scene(dir: &Path, name: &str, occlusion: &str) -> PathBuf {
    let ron = format!(
        r#"Scene(
    settings: (ambient: 1),
    materials: {{ "floor": Diffuse(albedo: 0.8{occlusion}) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 3), mesh: Quad, material: "floor"),
        (name: "sky", light: Environment(radiance: 0.5)),
    ],
)"#
    );
    crate::write_scene(dir, name, &ron)
}

/// The largest |a/b − ratio| over columns `columns`.
fn worst_ratio(a: &Film, b: &Film, ratio: f32, columns: std::ops::Range<u32>) -> f32 {
    (0..SIDE)
        .flat_map(|y| columns.clone().map(move |x| (x, y)))
        .map(|(x, y)| (a.get(x, y) / b.get(x, y) - glam::Vec3::splat(ratio)).abs().max_element())
        .fold(0.0, f32::max)
}

pub fn an_occlusion_map_darkens_the_raster_ambient_alone(on: &On) {
    let dir = temp_dir("occlusion-maps");
    write_rgb8_png(&[255, 0, 0, 51, 0, 0], 2, 1, &dir.join("ao.png")).unwrap();
    let map = |strength: f32| format!(r#", occlusion: Texture(file: "ao.png", filter: Nearest, factor: {strength})"#);
    let plain = scene(&dir, "plain", "");
    let (full, half) = (scene(&dir, "full", &map(1.0)), scene(&dir, "half", &map(0.5)));
    let reference = raster(on, &plain);
    let (left, right) = (0..SIDE / 2 - BAND, SIDE / 2 + BAND..SIDE);
    // The GPU's MSAA target is half float, 2⁻¹¹ relative (measured 1.6e-4 on llvmpipe GL, 0 on
    // lavapipe); the CPU's is f32 (measured 1.5e-8).
    let tolerance = if matches!(on, On::Cpu) { 1e-6 } else { 2e-3 };
    for (path, occluded) in [(&full, 0.2f32), (&half, 0.6)] {
        let film = raster(on, path);
        // Which half the texture's left texel lands on depends on the view; one half is
        // unoccluded, the other occluded.
        let (open, shaded) = if worst_ratio(&film, &reference, 1.0, left.clone()) <= tolerance {
            (left.clone(), right.clone())
        } else {
            (right.clone(), left.clone())
        };
        let unoccluded = worst_ratio(&film, &reference, 1.0, open);
        let darkened = worst_ratio(&film, &reference, occluded, shaded);
        println!("occlusion {occluded}: {unoccluded:.1e} from 1, {darkened:.1e} from {occluded}");
        assert!(
            unoccluded <= tolerance && darkened <= tolerance,
            "{path:?}: {unoccluded}, {darkened} from 1 and {occluded}"
        );
    }
    let traced = |p: &Path| {
        let mut e = on.place(engine(p));
        on.trace(&mut e, SIDE, SIDE, TraceOptions { spp: 4, ..TraceOptions::default() }).mean()
    };
    assert!(traced(&full).pixels() == traced(&plain).pixels(), "the tracer read the occlusion map");
}
