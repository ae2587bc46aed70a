//! The split sum's error per roughness: one sphere of a white (F = 1) GGX conductor under each
//! shipped map, rasterized with image-based lighting and path traced (1024 spp; a lone convex
//! sphere has no interreflection, so the traced frame is the exact lobe integral up to noise),
//! compared over the sphere's pixels. Prints a Markdown table for docs/environment.md and plots
//! it, docs/images/split_sum_error.svg:
//!
//!   cargo run --release -p candela-tests --example split_sum_error

use candela_engine::components::Integrator;
use candela_engine::frame::TraceOptions;
use candela_engine::image::flip;
use candela_tests::{engine, luminance, raster_and_traced, repo_root, temp_dir, write_scene};
use glam::{Vec2, Vec3};
use plotters::prelude::*;

const ROUGHNESSES: [f32; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

fn main() {
    println!("| map | ρ | raster / traced (mean over the sphere) | mean FLIP over the sphere |");
    println!("|---|---|---|---|");
    let dir = temp_dir("split_sum");
    std::fs::create_dir_all(dir.join("maps")).expect("maps");
    for map in ["sky.exr", "studio.exr"] {
        std::fs::copy(repo_root().join("scenes/maps").join(map), dir.join("maps").join(map)).expect("copy the map");
    }
    let mut curves = Vec::new();
    for map in ["sky", "studio"] {
        let mut ratios = Vec::new();
        for rho in ROUGHNESSES {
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
            let ratio = luminance(r) / luminance(t);
            println!("| {map} | {rho} | {ratio:.3} | {:.3} |", f / n);
            ratios.push((rho as f64, ratio as f64));
        }
        curves.push((map, ratios));
    }
    let svg = repo_root().join("docs/images/split_sum_error.svg");
    plot(&svg, &curves).expect("the plot draws");
    println!("wrote {}", svg.display());
}

/// The ratios' span with 1 in it, padded by a tenth of the span each side.
fn ratio_range(curves: &[(&str, Vec<(f64, f64)>)]) -> std::ops::Range<f64> {
    let ratios = curves.iter().flat_map(|(_, line)| line.iter().map(|p| p.1));
    let (lo, hi) = ratios.fold((1.0f64, 1.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    let pad = 0.1 * (hi - lo).max(0.1);
    (lo - pad)..(hi + pad)
}

/// Raster over traced against ρ, one line per map, and the exact answer 1.
fn plot(path: &std::path::Path, curves: &[(&str, Vec<(f64, f64)>)]) -> Result<(), String> {
    candela_systems::plot_font::register_plot_font();
    let root = SVGBackend::new(path, (800, 520)).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Split sum: image-based raster over path traced, white GGX sphere", ("sans-serif", 22))
        .margin(20)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0.05f64..1.05, ratio_range(curves))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("perceptual roughness ρ (α = ρ²)")
        .y_desc("raster mean / traced mean over the sphere")
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    chart.draw_series(LineSeries::new([(0.05, 1.0), (1.05, 1.0)], BLACK.mix(0.4).stroke_width(1))).map_err(err)?;
    for (i, (map, line)) in curves.iter().enumerate() {
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(line.clone(), color.stroke_width(2)))
            .map_err(err)?
            .label(format!("{map}.exr"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(line.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(err)?;
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::LowerLeft)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
