//! The sweep's table (CSV), its Pareto front, and the Markdown summary.

use std::path::Path;

use super::{SweepPoint, SweepResult};

/// Indices of the Pareto-optimal points (no other point is at least as fast and strictly more
/// accurate, or faster and as accurate), in order of increasing time — so along the front more
/// time always buys less error.
pub fn pareto_front(points: &[SweepPoint]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        points[a].ms.total_cmp(&points[b].ms).then(points[a].metrics.flip_mean.total_cmp(&points[b].metrics.flip_mean))
    });
    let mut front = Vec::new();
    let mut best = f32::INFINITY;
    for i in order {
        if points[i].metrics.flip_mean < best {
            best = points[i].metrics.flip_mean;
            front.push(i);
        }
    }
    front
}

pub fn csv(points: &[SweepPoint]) -> String {
    let mut out = String::new();
    if let Some(first) = points.first() {
        for (k, _) in &first.setting {
            out += &format!("{k},");
        }
    }
    out += "ms,rmse,relmse,flip\n";
    for p in points {
        for (_, v) in &p.setting {
            out += &format!("{v},");
        }
        out += &format!("{:.4},{:.6},{:.6},{:.6}\n", p.ms, p.metrics.rmse, p.metrics.rel_mse, p.metrics.flip_mean);
    }
    out
}

fn label(p: &SweepPoint) -> String {
    p.setting.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(", ")
}

/// Error budgets the summary answers for.
const BUDGETS: [f32; 6] = [0.2, 0.1, 0.05, 0.02, 0.01, 0.005];

pub fn markdown(scene: &Path, result: &SweepResult) -> String {
    let points = &result.points;
    let front = pareto_front(points);
    let mut md = format!(
        "# Sweep of `{}`: error against time\n\nReference: {}. Time: median of warm runs of the {} pass(es); error: mean FLIP, RMSE and relMSE against the reference.\n\n",
        scene.display(),
        result.reference_note,
        match result.renderer {
            super::Renderer::Trace => "trace",
            _ => "shadow + raster + post",
        }
    );
    md += "## Cheapest setting for an error budget\n\n";
    for budget in BUDGETS {
        let cheapest = front.iter().copied().find(|&i| points[i].metrics.flip_mean <= budget);
        match cheapest {
            Some(i) => {
                md += &format!(
                    "- for FLIP ≤ {budget} the cheapest setting is `{}` ({:.1} ms, FLIP {:.4})\n",
                    label(&points[i]),
                    points[i].ms,
                    points[i].metrics.flip_mean
                )
            }
            None => {
                md += &format!("- no setting reaches FLIP ≤ {budget}\n");
                break;
            }
        }
    }
    md += "\n## All settings (★ on the Pareto front)\n\n|";
    if let Some(first) = points.first() {
        for (k, _) in &first.setting {
            md += &format!(" {k} |");
        }
    }
    md += " ms | mean FLIP | RMSE | relMSE | front |\n|";
    if let Some(first) = points.first() {
        md += &"---|".repeat(first.setting.len());
    }
    md += "---:|---:|---:|---:|:---:|\n";
    let mut by_time: Vec<usize> = (0..points.len()).collect();
    by_time.sort_by(|&a, &b| points[a].ms.total_cmp(&points[b].ms));
    for i in by_time {
        let p = &points[i];
        md += "|";
        for (_, v) in &p.setting {
            md += &format!(" {v} |");
        }
        md += &format!(
            " {:.1} | {:.4} | {:.4} | {:.5} | {} |\n",
            p.ms,
            p.metrics.flip_mean,
            p.metrics.rmse,
            p.metrics.rel_mse,
            if front.contains(&i) { "★" } else { "" }
        );
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;
    use candela_engine::image::Metrics;

    fn point(ms: f64, flip: f32) -> SweepPoint {
        let metrics =
            Metrics { rmse: 0.0, rel_mse: 0.0, psnr: 0.0, ssim: 0.0, flip_mean: flip, flip_p95: 0.0, flip_max: 0.0 };
        SweepPoint { setting: vec![("spp".into(), ms.to_string())], ms, metrics }
    }

    #[test]
    fn the_front_keeps_only_points_no_faster_point_beats() {
        let points = [point(10.0, 0.3), point(20.0, 0.1), point(15.0, 0.4), point(40.0, 0.1), point(80.0, 0.05)];
        assert_eq!(pareto_front(&points), [0, 1, 4]);
    }
}
