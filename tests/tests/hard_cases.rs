//! The hard-case suite (`scenes/hard/`, listed with properties and bounds in its README): every
//! scene renders in both passes with no non-finite pixel, and each case's property holds in every
//! pass it binds.

use std::path::PathBuf;

use candela_engine::Engine;
use candela_engine::components::Integrator;
use candela_engine::frame::{RenderMode, TraceOptions};
use candela_engine::image::{Film, TraceFilm};
use candela_tests::{engine, repo_root};

fn hard(name: &str) -> PathBuf {
    repo_root().join("scenes/hard").join(name)
}

/// Samples per pixel for the traced frames: enough for every path type to occur somewhere, few
/// enough that the suite stays quick (the finite-pixel property is per sample, not converged).
const SPP: u32 = 4;

fn raster_frame(e: &mut Engine) -> Film {
    e.world_mut().insert_resource(RenderMode::default());
    e.run_frame();
    let camera = e.cameras()[0];
    e.frame(camera).expect("a raster film").clone()
}

fn traced_frame(e: &mut Engine, integrator: Integrator, spp: u32) -> Film {
    let options = TraceOptions { spp, integrator, seed: 7, ..TraceOptions::default() };
    e.world_mut().insert_resource(RenderMode { raster: false, trace: Some(options) });
    e.run_frame();
    let camera = e.cameras()[0];
    e.world().get::<TraceFilm>(camera).expect("a traced film").mean()
}

fn non_finite(film: &Film) -> usize {
    film.pixels().iter().filter(|p| !p.is_finite()).count()
}

fn hard_scenes() -> Vec<PathBuf> {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(repo_root().join("scenes/hard"))
        .expect("scenes/hard exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    scenes.sort();
    scenes
}

#[test]
fn every_hard_scene_renders_finite_frames_in_both_passes() {
    let scenes = hard_scenes();
    assert!(!scenes.is_empty());
    for path in scenes {
        let mut e = engine(&path);
        let raster = raster_frame(&mut e);
        let traced = traced_frame(&mut e, Integrator::Path, SPP);
        let name = path.file_name().unwrap().to_string_lossy();
        assert_eq!((non_finite(&raster), non_finite(&traced)), (0, 0), "{name}: non-finite pixels (raster, traced)");
    }
}

/// Removes the named entities, keeping the rest of the scene.
fn without(e: &mut Engine, names: &[&str]) {
    for name in names {
        let entity = e.entity_by_name(name).unwrap_or_else(|| panic!("no entity '{name}'"));
        e.world_mut().despawn(entity);
    }
}

fn max_radiance(film: &Film) -> f32 {
    film.pixels().iter().map(|p| p.max_element()).fold(0.0, f32::max)
}

/// Below the horizon of a one-sided floor, and parallel to it, lights add nothing: with only
/// those lights, the raster frame and the traced direct lighting are black. Bound 1e-6: the
/// floor's normal comes from a 90° rotation in f32 (cos 90° ≈ −4.4e-8, not 0), so a light
/// parallel to the floor meets it at |cos θ| ~ 1e-7; a real leak (a wrong sign, a missing
/// horizon test) gives the lit level, ~0.1.
#[test]
fn lights_below_the_horizon_or_parallel_to_the_floor_add_nothing() {
    let mut e = engine(&hard("grazing_lights.ron"));
    let lit = max_radiance(&raster_frame(&mut e));
    assert!(lit > 0.05, "with the key light the floor is lit: {lit}");
    without(&mut e, &["key", "grazing_point", "grazing_spot", "touching_spot"]);
    let raster = max_radiance(&raster_frame(&mut e));
    assert!(raster <= 1e-6, "raster: {raster}");
    let traced = traced_frame(&mut e, Integrator::Direct, 16);
    assert!(max_radiance(&traced) <= 1e-6, "traced direct: {}", max_radiance(&traced));
}

