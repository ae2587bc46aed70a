//! The split sum's error per roughness: one sphere of a white (F = 1) GGX conductor under each
//! shipped map, rasterized with image-based lighting and path traced (1024 spp; a lone convex
//! sphere has no interreflection, so the traced frame is the exact lobe integral up to noise),
//! compared over the sphere's pixels. Prints a Markdown table for docs/environment.md:
//!
//!   cargo run --release -p candela-tests --example split_sum_error

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::flip;
use candela_tests::{engine, luminance, raster_and_traced, repo_root, temp_dir, write_scene};
use glam::{Vec2, Vec3};

fn main() {
    println!("| map | ρ | raster / traced (mean over the sphere) | mean FLIP over the sphere |");
    println!("|---|---|---|---|");
    let dir = temp_dir("split_sum");
    std::fs::create_dir_all(dir.join("maps")).expect("maps");
    for map in ["sky.exr", "studio.exr"] {
        std::fs::copy(repo_root().join("scenes/maps").join(map), dir.join("maps").join(map)).expect("copy the map");
    }
    for map in ["sky", "studio"] {
        for rho in [0.1f32, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0] {
            let ron = format!(
                r#"Scene(
    materials: {{ "white metal": Conductor(eta: 1, k: 10000, roughness: {rho}) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 0, 4), target: (0, 0, 0)),
         camera: (projection: Perspective(fov: Vertical(30), near: 0.05, far: 100), width: 64, height: 64, tonemap: None)),
        (name: "ball", mesh: Sphere(radius: 1), material: "white metal"),
        (name: "sky", light: Environment(map: "maps/{map}.exr")),
    ],
)"#
            );
            let mut e = engine(&write_scene(&dir, "sphere", &ron));
            let options = TraceOptions { spp: 1024, integrator: Integrator::Path, ..TraceOptions::default() };
            let (raster, traced, _) = raster_and_traced(&mut e, options);
            let error = flip(&traced, &raster, 0.0, candela_engine::components::Tonemap::Aces);
            // The sphere's inner pixels: its projected radius is 64/(2 tan 15°)/√15 ≈ 30.9 px.
            let (mut r, mut t, mut f, mut n) = (Vec3::ZERO, Vec3::ZERO, 0.0, 0.0);
            for y in 0..64 {
                for x in 0..64 {
                    if (Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - 32.0).length() < 28.0 {
                        r += raster.get(x, y);
                        t += traced.get(x, y);
                        f += error.per_pixel[(y * 64 + x) as usize];
                        n += 1.0;
                    }
                }
            }
            println!("| {map} | {rho} | {:.3} | {:.3} |", luminance(r) / luminance(t), f / n);
        }
    }
}
