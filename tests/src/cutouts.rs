//! Alpha cut-outs, the same test bodies on each backend. A leaf — a quad whose base texture's
//! alpha is a 4×4 checker of cut and kept cells (nearest) — floats over a white floor under a
//! sun:
//! - seen and lit from straight above (an orthographic camera, the sun behind it), every floor
//!   pixel inside a cut cell is the floor without the leaf, to the bit, in the raster and the
//!   traced frame: camera rays and shadow rays (and the shadow map's depth pass) pass through
//!   the cut; every pixel of a kept cell is the leaf;
//! - a leaf cut everywhere (its alpha factor 0) leaves the frames the leafless floor's, bits
//!   and all: it casts no shadow in either pass;
//! - under an oblique sun, the raster (its shadow map) and the traced direct light agree on the
//!   checkered shadow within a FLIP bound, and the uncut leaf's square shadow is far outside it.

use std::path::{Path, PathBuf};

use candela_engine::components::Integrator;
use candela_engine::components::Tonemap;
use candela_engine::frame::{PassId, RenderMode, TraceOptions};
use candela_engine::image::{Film, flip};

use crate::{On, engine, frame_on, temp_dir};

const SIDE: u32 = 48;
/// The leaf's cells across (the checker's texels).
const CELLS: u32 = 4;

/// The 4×4 checker: alpha 255 where (x + y) is even (kept), 0 where odd (cut); grey RGB.
fn checker(dir: &Path) -> String {
    let texels: Vec<u8> = (0..CELLS * CELLS)
        .flat_map(|i| {
            let kept = (i % CELLS + i / CELLS).is_multiple_of(2);
            [128, 128, 128, if kept { 255 } else { 0 }]
        })
        .collect();
    image::RgbaImage::from_raw(CELLS, CELLS, texels).unwrap().save(dir.join("checker.png")).unwrap();
    "checker.png".into()
}

/// The leaf a scene has.
#[derive(Clone, Copy, PartialEq)]
enum Leaf {
    None,
    /// The checker cut at alpha 0.5.
    Checker,
    /// Cut everywhere: alpha factor 0.
    Gone,
    /// The same leaf without a cut-out: a grey square.
    Uncut,
}

/// The floor (3 m square) and the leaf (1.5 m square, 0.5 m above it) seen from straight above
/// (orthographic, 3 m across); the sun straight above too, or from (1, 2, 0.5) when `oblique`.
fn scene(dir: &Path, name: &str, leaf: Leaf, oblique: bool) -> PathBuf {
    let texture = checker(dir);
    let cutout = match leaf {
        Leaf::Checker => ", cutout: (cutoff: 0.5)",
        Leaf::Gone => ", cutout: (alpha: 0)",
        Leaf::None | Leaf::Uncut => "",
    };
    let entity = if leaf == Leaf::None {
        ""
    } else {
        r#"(name: "leaf", transform: Trs(translation: (0, 0.5, 0), rotation: Euler((-90, 0, 0)), scale: 0.75), mesh: Quad, material: "leaf"),"#
    };
    let sun = if oblique { "(1, 2, 0.5)" } else { "(0, 4, 0)" };
    let ron = format!(
        r#"Scene(
    materials: {{
        "floor": Diffuse(albedo: 0.8),
        "leaf": Diffuse(albedo: Texture(file: "{texture}", filter: Nearest), two_sided: true{cutout}),
    }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 3, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Orthographic(height: 3, near: 0.1, far: 10), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 1.5), mesh: Quad, material: "floor"),
        {entity}
        (name: "sun", transform: LookAt(eye: {sun}, target: (0, 0, 0), up: (0, 0, -1)), light: Directional(irradiance: 3, shadows: true)),
    ],
)"#
    );
    crate::write_scene(dir, name, &ron)
}

/// The raster frame (shadows on) and the direct-lit traced frame (16 spp, seed 7) of `path`.
fn frames(on: &On, path: &Path) -> (Film, Film) {
    let mut e = on.place(engine(path));
    e.world_mut().insert_resource(RenderMode::default());
    frame_on(&mut e, on.backend(), &[PassId::Shadow, PassId::Raster]);
    let camera = e.cameras()[0];
    let raster = e.frame(camera).expect("a raster frame").clone();
    let options = TraceOptions { spp: 16, seed: 7, integrator: Integrator::Direct, ..TraceOptions::default() };
    (raster, on.trace(&mut e, SIDE, SIDE, options).mean())
}

/// Where pixel (x, y)'s centre falls on the leaf seen from above: `Some(kept)` inside a cell
/// and at least a pixel from its borders (the leaf spans pixels 12…36: 6 a cell), else `None`.
fn cell_of(x: u32, y: u32) -> Option<bool> {
    let per_cell = SIDE as f32 / 2.0 / CELLS as f32;
    let (u, v) = ((x as f32 + 0.5 - 12.0) / per_cell, (y as f32 + 0.5 - 12.0) / per_cell);
    let inside = |c: f32| {
        (0.0..CELLS as f32).contains(&c) && (c - c.floor()) * per_cell >= 1.0 && (c.ceil() - c) * per_cell >= 1.0
    };
    (inside(u) && inside(v)).then(|| (u as u32 + v as u32).is_multiple_of(2))
}

pub fn rays_and_shadows_pass_through_the_cut(on: &On) {
    let dir = temp_dir("cutouts-through");
    let (bare_raster, bare_trace) = frames(on, &scene(&dir, "bare", Leaf::None, false));
    let (raster, trace) = frames(on, &scene(&dir, "leaf", Leaf::Checker, false));
    for (pass, bare, leafy) in [("raster", &bare_raster, &raster), ("trace", &bare_trace, &trace)] {
        let (mut cut, mut kept) = (0, 0);
        for y in 0..SIDE {
            for x in 0..SIDE {
                let (a, b) = (bare.get(x, y), leafy.get(x, y));
                match cell_of(x, y) {
                    Some(false) => {
                        assert_eq!(a, b, "{pass}: pixel ({x}, {y}) in a cut cell differs from the bare floor");
                        cut += 1;
                    }
                    // The grey leaf (albedo 0.216) over the white floor (0.8): the negative
                    // control, that the leaf is there at all.
                    Some(true) => {
                        assert!(b.x < 0.5 * a.x, "{pass}: pixel ({x}, {y}) in a kept cell is {b}, the floor {a}");
                        kept += 1;
                    }
                    None => {}
                }
            }
        }
        println!("{pass}: {cut} pixels through cut cells equal the bare floor's, {kept} in kept cells show the leaf");
        assert!(cut > 0 && kept > 0);
    }
}

pub fn a_fully_cut_surface_casts_no_shadow(on: &On) {
    let dir = temp_dir("cutouts-gone");
    for oblique in [false, true] {
        let bare = frames(on, &scene(&dir, &format!("bare{oblique}"), Leaf::None, oblique));
        let gone = frames(on, &scene(&dir, &format!("gone{oblique}"), Leaf::Gone, oblique));
        assert!(
            bare.0.pixels() == gone.0.pixels(),
            "raster: a fully cut leaf changed the frame (oblique sun: {oblique})"
        );
        assert!(
            bare.1.pixels() == gone.1.pixels(),
            "trace: a fully cut leaf changed the frame (oblique sun: {oblique})"
        );
    }
}

pub fn the_raster_and_traced_shadows_of_a_cut_out_agree(on: &On) {
    let dir = temp_dir("cutouts-oblique");
    let (raster, trace) = frames(on, &scene(&dir, "leaf", Leaf::Checker, true));
    let (_, uncut_trace) = frames(on, &scene(&dir, "uncut", Leaf::Uncut, true));
    let agree = flip(&trace, &raster, 0.0, Tonemap::None).mean;
    let against_uncut = flip(&uncut_trace, &raster, 0.0, Tonemap::None).mean;
    println!(
        "cut-out shadow: raster against trace FLIP {agree:.2e}; against the uncut leaf's trace {against_uncut:.4}"
    );
    // The leaf's cells are 6 pixels and the sun shifts its shadow by 4 and 2: every edge lies
    // on a pixel edge, so each pixel is wholly lit or wholly shadowed in both frames (measured
    // FLIP 0 on the CPU). 1e-3 leaves room for a backend's rounding on a few pixels; one
    // misplaced cell, 36 of the 2304 pixels at full contrast (FLIP about 0.7 each), is ten
    // times that.
    assert!(agree <= 1e-3, "the raster and traced shadows of the cut-out differ: FLIP {agree}");
    // Measured 0.16 on the CPU, lavapipe and llvmpipe GL; the bound 0.08 is half of it, and 80
    // times the agreement bound above.
    assert!(against_uncut >= 0.08, "the uncut leaf's shadow is not told from the cut-out's: FLIP {against_uncut}");
}
