//! Error against time, log-log, as PNG and SVG (plotters): one series per setting of every knob
//! but the first (which varies along each line), and the Pareto front drawn over them.
//! Labels use the embedded DejaVu Sans (`plot_font`).

use std::path::Path;

use candela_engine::image::write_rgb8_png;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::SweepPoint;
use super::summary::pareto_front;
use crate::error::Error;
use crate::plot_font::register_plot_font;

const SIZE: (u32, u32) = (960, 640);

/// A tick label without float noise: 3 significant digits, trailing zeros dropped.
fn short(v: f64) -> String {
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

pub fn plots(points: &[SweepPoint], scene: &Path, out: &Path) -> Result<(), Error> {
    register_plot_font();
    let title = format!("{}: error against time", scene.file_name().map(|n| n.to_string_lossy()).unwrap_or_default());
    let svg = out.join("sweep.svg");
    draw(SVGBackend::new(&svg, SIZE).into_drawing_area(), points, &title).map_err(Error::Plot)?;
    let mut rgb = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    draw(BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area(), points, &title).map_err(Error::Plot)?;
    Ok(write_rgb8_png(&rgb, SIZE.0, SIZE.1, &out.join("sweep.png"))?)
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, points: &[SweepPoint], title: &str) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    // Log-log: the chart's coordinates are log₁₀ of the values, so ticks fall evenly however
    // narrow the range is (plotters' log axes label only around powers of ten); the labels
    // show the values themselves. FLIP of an identical image is 0, drawn at the floor.
    const FLOOR: f32 = 1e-5;
    let lx = |ms: f64| ms.max(1e-3).log10();
    let ly = |flip: f32| (flip.max(FLOOR) as f64).log10();
    let range = |values: Vec<f64>| {
        let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
        let pad = ((hi - lo) * 0.08).max(0.05);
        (lo - pad)..(hi + pad)
    };
    let x_range = range(points.iter().map(|p| lx(p.ms)).collect());
    let y_range = range(points.iter().map(|p| ly(p.metrics.flip_mean)).collect());
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 26))
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x_range, y_range)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&|v| short(10f64.powf(*v)))
        .y_label_formatter(&|v| short(10f64.powf(*v)))
        .x_desc("frame time (ms, median of warm runs; log scale)")
        .y_desc("mean FLIP against the reference (log scale)")
        .label_style(("sans-serif", 16))
        .draw()
        .map_err(err)?;

    let at = |p: &SweepPoint| (lx(p.ms), ly(p.metrics.flip_mean));
    // Series: points that agree on every knob after the first, ordered by time.
    let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for p in points {
        let key = p.setting.iter().skip(1).map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ");
        let key = if key.is_empty() { p.setting.first().map(|(k, _)| k.clone()).unwrap_or_default() } else { key };
        match series.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(at(p)),
            None => series.push((key, vec![at(p)])),
        }
    }
    for (i, (name, mut line)) in series.into_iter().enumerate() {
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(line.clone(), color.stroke_width(2)))
            .map_err(err)?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart.draw_series(line.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(err)?;
    }
    let front: Vec<(f64, f64)> = pareto_front(points).into_iter().map(|i| at(&points[i])).collect();
    chart
        .draw_series(LineSeries::new(front.clone(), BLACK.stroke_width(4)))
        .map_err(err)?
        .label("Pareto front")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(4)));
    chart.draw_series(front.iter().map(|&p| Circle::new(p, 7, BLACK.stroke_width(2)))).map_err(err)?;
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
