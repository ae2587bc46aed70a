//! FXAA (Lottes 2009, "FXAA 3.11" quality path) on a linear film.
//!
//! Quality preset, as in FXAA 3.11's `FXAA_QUALITY__PRESET 12`: an edge is a local luma contrast
//! of at least max(1/32, 1/8 of the brightest neighbour); the search walks along the edge with
//! steps of 1, 1, 1, 1, 1, 1.5, 2, 2, 2, 2, 4, 8 pixels; sub-pixel aliasing is removed with
//! strength 0.75. Luma is that of the displayed image (ACES, sRGB), so edges are judged as a
//! viewer sees them, while blending mixes linear radiance.

use candela_engine::components::Tonemap;
use candela_engine::image::{Film, display_rgb, luminance, srgb_encode};
use glam::{Vec2, Vec3};
use rayon::prelude::*;

use super::pixels::Image;

const EDGE_THRESHOLD: f32 = 1.0 / 8.0;
const EDGE_THRESHOLD_MIN: f32 = 1.0 / 32.0;
const SUBPIXEL: f32 = 0.75;
const STEPS: [f32; 12] = [1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0];

/// Perceptual luma of the displayed pixel: its luminance, sRGB-encoded.
fn luma(c: Vec3, exposure: f32, tonemap: Tonemap) -> f32 {
    srgb_encode(luminance(display_rgb(c, exposure, tonemap)))
}

/// The film with FXAA applied; `exposure` and `tonemap` are the camera's display.
pub fn fxaa(film: &Film, exposure: f32, tonemap: Tonemap) -> Film {
    let (w, h) = (film.width() as usize, film.height() as usize);
    let lumas: Vec<f32> = film.pixels().par_iter().map(|&c| luma(c, exposure, tonemap)).collect();
    let l = Image { data: &lumas, width: w, height: h };
    let c = Image { data: film.pixels(), width: w, height: h };
    let mut out = Film::new(film.width(), film.height());
    out.pixels_mut().par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        for (x, px) in row.iter_mut().enumerate() {
            *px = fxaa_pixel(&l, &c, x as i64, y as i64);
        }
    });
    out
}

fn fxaa_pixel(l: &Image<f32>, c: &Image<Vec3>, x: i64, y: i64) -> Vec3 {
    let m = l.at(x, y);
    let (n, s, e, w) = (l.at(x, y - 1), l.at(x, y + 1), l.at(x + 1, y), l.at(x - 1, y));
    let max = m.max(n).max(s).max(e).max(w);
    let min = m.min(n).min(s).min(e).min(w);
    let range = max - min;
    if range < EDGE_THRESHOLD_MIN.max(max * EDGE_THRESHOLD) {
        return c.at(x, y);
    }
    let (nw, ne, sw, se) = (l.at(x - 1, y - 1), l.at(x + 1, y - 1), l.at(x - 1, y + 1), l.at(x + 1, y + 1));

    // Sub-pixel aliasing: how far the centre stands out from its 3×3 average.
    let average = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    let sub = ((average - m).abs() / range).clamp(0.0, 1.0);
    let sub = (-2.0 * sub + 3.0) * sub * sub;
    let sub = sub * sub * SUBPIXEL;

    // Horizontal edge (luma changes along y) or vertical, from second differences.
    let horizontal = 2.0 * (n + s - 2.0 * m).abs() + (ne + se - 2.0 * e).abs() + (nw + sw - 2.0 * w).abs();
    let vertical = 2.0 * (e + w - 2.0 * m).abs() + (ne + nw - 2.0 * n).abs() + (se + sw - 2.0 * s).abs();
    let is_horizontal = horizontal >= vertical;
    // Which side of the centre the edge lies on.
    let (l1, l2) = if is_horizontal { (n, s) } else { (w, e) };
    let (g1, g2) = ((l1 - m).abs(), (l2 - m).abs());
    let towards_first = g1 >= g2;
    let gradient = 0.25 * g1.max(g2);
    let (step, local_average) = if towards_first { (-1.0, 0.5 * (l1 + m)) } else { (1.0, 0.5 * (l2 + m)) };
    let across = if is_horizontal { Vec2::new(0.0, step) } else { Vec2::new(step, 0.0) };
    let along = if is_horizontal { Vec2::X } else { Vec2::Y };

    // Walk both ways along the edge, on the line halfway to the chosen neighbour, until the
    // luma there leaves the local average by a quarter of the gradient.
    let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
    let start = centre + across * 0.5;
    let walk = |direction: f32| {
        let mut distance = 0.0;
        let mut end = 0.0;
        for &s in &STEPS {
            distance += s;
            end = l.sample(start + along * (direction * distance)) - local_average;
            if end.abs() >= gradient {
                break;
            }
        }
        (distance, end)
    };
    let (d_neg, end_neg) = walk(-1.0);
    let (d_pos, end_pos) = walk(1.0);
    let (distance, end) = if d_neg < d_pos { (d_neg, end_neg) } else { (d_pos, end_pos) };
    // Blend only if the centre is on the side of the edge whose end is nearer.
    let centre_smaller = m < local_average;
    let edge_offset = if (end < 0.0) != centre_smaller { 0.5 - distance / (d_neg + d_pos) } else { 0.0 };
    let offset = edge_offset.max(sub);
    c.sample(centre + across * offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edge_film(w: u32, h: u32, slope: f32) -> Film {
        // A hard, slightly slanted edge: aliased staircase, white below the line.
        let mut f = Film::new(w, h);
        for y in 0..h {
            for x in 0..w {
                let inside = (y as f32) > 10.0 + slope * x as f32;
                f.pixels_mut()[(y * w + x) as usize] = if inside { Vec3::ONE } else { Vec3::ZERO };
            }
        }
        f
    }

    #[test]
    fn flat_regions_are_untouched_and_staircases_are_softened() {
        let film = edge_film(64, 32, 0.1);
        let out = fxaa(&film, 0.0, Tonemap::None);
        // Far from the edge nothing changes.
        assert_eq!(out.get(5, 0), Vec3::ZERO);
        assert_eq!(out.get(5, 31), Vec3::ONE);
        // Along the edge some pixels now hold intermediate values.
        let blended = (0..64).flat_map(|x| (8..20).map(move |y| (x, y))).filter(|&(x, y)| {
            let v = out.get(x, y).x;
            v > 0.05 && v < 0.95
        });
        assert!(blended.count() >= 20);
        // Energy stays put: the image mean barely moves.
        assert!((out.mean().x - film.mean().x).abs() < 0.01);
    }
}
