//! The second uv set, the same test body on each backend: `textured.ron`'s meshes given two uv
//! sets, one the other's image under an affine map, render the same bits when a material reads
//! set 1 as when the sets are swapped and it reads set 0 (raster and traced), and other pixels
//! when it reads the set that is not the map's (the negative control: a renderer that ignored
//! the uv set would pass the first check alone).

use candela_engine::Engine;
use candela_engine::assets::Assets;
use candela_engine::frame::{PassId, TraceOptions};
use candela_engine::image::Film;
use candela_engine::material::Material;
use candela_engine::mesh::Mesh;
use candela_engine::texture::UvSet;
use glam::Vec2;

use crate::{On, engine, raster_and_traced, scene, set_first_camera};

/// A rotation by 90° and a stretch, so set 1 puts the texture elsewhere on every surface.
fn second(uv: Vec2) -> Vec2 {
    Vec2::new(0.37 + 1.9 * uv.y, 0.11 - 1.3 * uv.x)
}

/// Gives every mesh a second uv set — the mesh's own uvs and their `second` image, in swapped
/// order when `swapped` — and makes every texture read set `read`.
fn give_two_uv_sets(e: &mut Engine, swapped: bool, read: UvSet) {
    let mut meshes = e.world_mut().resource_mut::<Assets<Mesh>>();
    let handles: Vec<_> = meshes.iter().map(|(h, _)| h).collect();
    for h in handles {
        let m = meshes.get(h);
        let own = m.uvs().to_vec();
        let mapped: Vec<Vec2> = own.iter().map(|&uv| second(uv)).collect();
        let (set0, set1) = if swapped { (mapped, own) } else { (own, mapped) };
        let two = Mesh::new(m.positions().to_vec(), Some(m.normals().to_vec()), Some(set0), m.triangles().to_vec())
            .and_then(|m| m.with_uv1(set1))
            .expect("the same vertices");
        *meshes.get_mut(h) = two;
    }
    let mut materials = e.world_mut().resource_mut::<Assets<Material>>();
    let handles: Vec<_> = materials.iter().map(|(h, _)| h).collect();
    for h in handles {
        let t = &mut materials.get_mut(h).textures;
        for r in t.iter_mut() {
            r.uv_set = read;
        }
    }
}

/// The raster and the traced (4 spp) film of `textured.ron` at 64×48 on `on`.
fn frames(on: &On, swapped: bool, read: UvSet) -> (Film, Film) {
    let mut e = on.place(engine(&scene("textured.ron")));
    set_first_camera(&mut e, |c| (c.width, c.height) = (64, 48));
    give_two_uv_sets(&mut e, swapped, read);
    let (raster, traced, report) = raster_and_traced(&mut e, TraceOptions { spp: 4, ..TraceOptions::default() });
    assert!(report.errors.is_empty(), "{:?}", report.errors);
    for pass in [PassId::Raster, PassId::Trace] {
        assert_eq!(report.pass(pass).and_then(|p| p.backend), Some(on.backend()), "{pass}");
    }
    (raster, traced)
}

fn mean_abs_difference(a: &Film, b: &Film) -> f32 {
    let sum: f32 = a.pixels().iter().zip(b.pixels()).map(|(x, y)| (*x - *y).abs().element_sum()).sum();
    sum / (3 * a.pixels().len()) as f32
}

pub fn uv_set_1_reads_the_meshes_second_set(on: &On) {
    let (raster, traced) = frames(on, false, UvSet::Uv1);
    let (raster_swapped, traced_swapped) = frames(on, true, UvSet::Uv0);
    assert!(raster.pixels() == raster_swapped.pixels(), "raster: set 1 is not the swapped set 0");
    assert!(traced.pixels() == traced_swapped.pixels(), "trace: set 1 is not the swapped set 0");
    let (raster_first, traced_first) = frames(on, false, UvSet::Uv0);
    // The checker and the globe move: measured 0.107 (raster) and 0.133 (trace) mean absolute
    // difference per channel on the CPU (0.1065 and 0.1334 on both adapters); 0.01 is a tenth
    // of either.
    for (what, a, b) in [("raster", &raster, &raster_first), ("trace", &traced, &traced_first)] {
        let d = mean_abs_difference(a, b);
        println!("{what}: set 1 against set 0, mean absolute difference {d:.4}");
        assert!(d > 0.01, "{what}: set 1 and set 0 differ by only {d}");
    }
}
