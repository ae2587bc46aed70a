//! A small seeded generator for the WGSL-against-Rust tests (SplitMix64): the same inputs every
//! run.

use candela_engine::light::{EmissiveTriangle, PunctualLight};
use glam::Vec3;

#[derive(Debug)]
pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform on the unit sphere.
    pub fn unit_vector(&mut self) -> Vec3 {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f32::consts::TAU);
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// A point in the cube [−2, 2]³.
pub fn point(r: &mut Random) -> Vec3 {
    Vec3::new(r.range(-2.0, 2.0), r.range(-2.0, 2.0), r.range(-2.0, 2.0))
}

/// A point, spot or directional light (by `i` mod 3) of random placement and power.
pub fn random_punctual(r: &mut Random, i: usize) -> PunctualLight {
    let power = Vec3::new(r.range(0.0, 10.0), r.range(0.0, 10.0), r.range(0.0, 10.0));
    let inner = r.range(1.0, 60.0).to_radians();
    // Every other positional light has a range, 3 to 8 m (the test cube's diagonal is 6.9, so
    // the window's whole span is exercised); drawn from i, not from `r`, so the other draws,
    // and the cases the twin tests measured their bounds on, stay as they were.
    let range = if (i / 3).is_multiple_of(2) { 3.0 + 5.0 * ((i * 7919) % 1000) as f32 / 1000.0 } else { f32::INFINITY };
    match i % 3 {
        0 => PunctualLight::Point { position: point(r), intensity: power, range },
        1 => PunctualLight::Spot {
            position: point(r),
            direction: r.unit_vector(),
            intensity: power,
            cos_inner: inner.cos(),
            cos_outer: (inner + r.range(0.0, 0.3)).cos(),
            range,
        },
        _ => PunctualLight::Directional { direction: r.unit_vector(), irradiance: power },
    }
}

/// An emissive triangle in `point`'s cube (a degenerate one keeps +z as its normal).
pub fn random_triangle(r: &mut Random, two_sided: bool) -> EmissiveTriangle {
    let radiance = Vec3::new(r.range(0.0, 10.0), r.range(0.0, 10.0), r.range(0.0, 10.0));
    let vertices = [point(r), point(r), point(r)];
    EmissiveTriangle::new(vertices, radiance, two_sided).unwrap_or(EmissiveTriangle {
        vertices,
        radiance,
        normal: Vec3::Z,
        two_sided: true,
    })
}
