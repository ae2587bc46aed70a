//! Accumulation of traced samples: per pixel the sum and the sum of squares (f64, so millions
//! of samples add without loss), and the sample count, reset whenever the scene changes.

use bevy_ecs::component::Component;
use glam::{DVec3, Vec3};

use super::Film;
use crate::frame::TraceOptions;

/// A camera's traced samples, written by the trace pass (any backend) and read by output,
/// compare and the CLI.
#[derive(Component, Clone, Debug, Default)]
pub struct TraceFilm {
    pub width: u32,
    pub height: u32,
    pub sum: Vec<DVec3>,
    pub sum_sq: Vec<DVec3>,
    /// Samples per pixel accumulated so far.
    pub spp: u64,
    /// What the samples were taken under; `None` for a film not yet started.
    pub key: Option<FilmKey>,
}

/// What a film was accumulated under; any difference resets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmKey {
    pub options: TraceOptions,
    pub scene_version: u64,
    pub camera: u64,
}

impl TraceFilm {
    pub fn new(width: u32, height: u32) -> TraceFilm {
        let n = width as usize * height as usize;
        TraceFilm { width, height, sum: vec![DVec3::ZERO; n], sum_sq: vec![DVec3::ZERO; n], spp: 0, key: None }
    }

    /// The per-pixel mean radiance (the box-filtered estimate).
    pub fn mean(&self) -> Film {
        let mut film = Film::new(self.width, self.height);
        let inv = 1.0 / self.spp.max(1) as f64;
        for (out, s) in film.pixels_mut().iter_mut().zip(&self.sum) {
            *out = (*s * inv).as_vec3();
        }
        film
    }

    /// The variance of each pixel's mean: the sample variance over n, per channel.
    pub fn variance(&self) -> Film {
        let mut film = Film::new(self.width, self.height);
        let n = self.spp as f64;
        if n < 2.0 {
            return film;
        }
        for ((out, s), q) in film.pixels_mut().iter_mut().zip(&self.sum).zip(&self.sum_sq) {
            let mean = *s / n;
            let var = (*q / n - mean * mean).max(DVec3::ZERO) * (n / (n - 1.0));
            *out = (var / n).as_vec3();
        }
        film
    }
}

/// Adds one sample to a pixel's running sum and sum of squares.
pub fn accumulate(sum: &mut DVec3, sum_sq: &mut DVec3, value: Vec3) {
    let v = value.as_dvec3();
    *sum += v;
    *sum_sq += v * v;
}
