//! Writes the environment maps the shipped scenes use, `scenes/maps/*.exr`, from the generators
//! in `candela_tests::environment_maps`:
//!
//!   cargo run -p candela-tests --example generate_environment_maps
//!
//! - `sky.exr` (256×128): a blue sky of (0.25, 0.35, 0.5) at the zenith, twice that at the
//!   horizon, a grey ground of 0.15, and a sun of about 5·10³ — some 10⁴× the sky —, a disc of
//!   1.5° radius 35° above the horizon.
//! - `studio.exr` (256×128): dim walls of 0.05 and three soft sources (a key, a fill and a
//!   rim light) of radii 12° to 25°.

use std::path::Path;

use candela_tests::environment_maps::{sky_and_sun, studio};
use glam::Vec3;

fn main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/maps");
    std::fs::create_dir_all(&dir).expect("scenes/maps");
    let elevation = 35f32.to_radians();
    let sun = Vec3::new(elevation.cos() * 0.6, elevation.sin(), elevation.cos() * 0.8).normalize();
    let sky = (Vec3::new(0.25, 0.35, 0.5), Vec3::splat(0.15));
    sky_and_sun(256, 128, sky, (Vec3::new(5e3, 4.7e3, 4.2e3), sun, 1.5f32.to_radians()))
        .write_exr(&dir.join("sky.exr"));
    let lights = [
        (Vec3::new(-0.6, 0.6, 0.5).normalize(), 20f32.to_radians(), Vec3::splat(12.0)),
        (Vec3::new(0.8, 0.2, 0.6).normalize(), 25f32.to_radians(), Vec3::new(2.0, 2.2, 2.6)),
        (Vec3::new(0.1, 0.5, -0.9).normalize(), 12f32.to_radians(), Vec3::splat(8.0)),
    ];
    studio(256, 128, Vec3::splat(0.05), &lights).write_exr(&dir.join("studio.exr"));
    println!("wrote {}", dir.display());
}
