//! Solid textures, the same test body on each backend: a floor whose albedo is a solid checker
//! (low 0.2, high 0.9, a cell per object-space unit) shows its quad's four object-space cells
//! meeting at the centre, each quadrant bit for bit the floor of that constant albedo, raster
//! and traced — and the same quadrants when the floor is placed twice as large: the pattern is
//! the object's, not the world's.

use std::path::{Path, PathBuf};

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::Film;

use crate::emission_textures::raster;
use crate::{On, engine, temp_dir};

/// Pixels across; `BAND` pixels either side of the quadrants' borders are left out.
const SIDE: u32 = 32;
const BAND: u32 = 3;

/// The floor (the quad, placed `scale` times its size) with albedo `albedo`, under a point
/// light, seen from straight above (±1.15 m in view).
fn scene(dir: &Path, name: &str, albedo: &str, scale: f32) -> PathBuf {
    let ron = format!(
        r#"Scene(
    materials: {{ "floor": Diffuse(albedo: {albedo}) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 100), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: {scale}), mesh: Quad, material: "floor"),
        (name: "lamp", transform: Trs(translation: (0.4, 1.2, 0.3)), light: Point(intensity: 4)),
    ],
)"#
    );
    crate::write_scene(dir, name, &ron)
}

/// Whether `film` equals `of` bit for bit over the quadrant `(right, top)`.
fn same_quadrant(film: &Film, of: &Film, (right, top): (bool, bool)) -> bool {
    let half = |upper: bool| if upper { SIDE / 2 + BAND..SIDE } else { 0..SIDE / 2 - BAND };
    // Image rows run down: the top quadrant is rows 0…, object +y (world −z) is up.
    half(!top).all(|y| half(right).all(|x| film.get(x, y) == of.get(x, y)))
}

pub fn a_solid_checker_shows_the_objects_cells(on: &On) {
    let dir = temp_dir("solid-textures");
    let checker = "Texture(solid: (kind: Checker, low: 0.2, high: 0.9))";
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    let traced = |p: &Path| {
        let mut e = on.place(engine(p));
        on.trace(&mut e, SIDE, SIDE, direct).mean()
    };
    for (pass, render) in [("raster", &(|p: &Path| raster(on, p)) as &dyn Fn(&Path) -> Film), ("trace", &traced)] {
        for scale in [3.0, 6.0] {
            let film = render(&scene(&dir, &format!("checker{scale}"), checker, scale));
            let [low, high] = ["0.2", "0.9"].map(|a| render(&scene(&dir, &format!("c{a}-{scale}"), a, scale)));
            // Object cell (−1, −1) (bottom left) is even: low; its neighbours high.
            for (quadrant, expected, name) in [
                ((false, false), &low, "low"),
                ((true, false), &high, "high"),
                ((false, true), &high, "high"),
                ((true, true), &low, "low"),
            ] {
                assert!(
                    same_quadrant(&film, expected, quadrant),
                    "{pass}, scale {scale}: quadrant (right, top) {quadrant:?} is not the {name} constant"
                );
            }
        }
    }
}
