//! Keyframed placements (glTF animations): tracks of translation, rotation and scale sampled at
//! the frame's time by the simulate stage, each with glTF's interpolations — step, linear
//! (spherical for rotations) and cubic Hermite splines (glTF 2.0 Appendix C). A component the
//! tracks leave out keeps the rest placement. Before the first key a track holds its first
//! value, after the last its last: an animation plays once from t = 0.

use bevy_ecs::component::Component;
use glam::{Quat, Vec3};

use super::Transform;

/// How a track moves between its keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// The earlier key's value until the next key.
    Step,
    /// Linear (vectors) or spherical linear (rotations).
    Linear,
    /// Cubic Hermite: each key holds an in-tangent, a value and an out-tangent, per unit time.
    CubicSpline,
}

/// One animated quantity: key times (seconds, increasing) and values (three per key for
/// `CubicSpline`: in-tangent, value, out-tangent).
#[derive(Clone, Debug, PartialEq)]
pub struct Track<T> {
    pub times: Vec<f32>,
    pub values: Vec<T>,
    pub interpolation: Interpolation,
}

/// What a track's values need to interpolate.
pub trait Animatable: Copy {
    fn lerp(a: Self, b: Self, s: f32) -> Self;
    fn hermite(p0: Self, m0: Self, p1: Self, m1: Self, s: f32, dt: f32) -> Self;
}

/// The cubic Hermite basis at s ∈ [0, 1] (glTF 2.0 Appendix C).
fn hermite_weights(s: f32) -> [f32; 4] {
    let (s2, s3) = (s * s, s * s * s);
    [2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2]
}

impl Animatable for Vec3 {
    fn lerp(a: Vec3, b: Vec3, s: f32) -> Vec3 {
        a.lerp(b, s)
    }
    fn hermite(p0: Vec3, m0: Vec3, p1: Vec3, m1: Vec3, s: f32, dt: f32) -> Vec3 {
        let [a, b, c, d] = hermite_weights(s);
        a * p0 + b * dt * m0 + c * p1 + d * dt * m1
    }
}

impl Animatable for Quat {
    fn lerp(a: Quat, b: Quat, s: f32) -> Quat {
        a.slerp(b, s)
    }
    /// The spline on the quaternion's components, then normalized (as the appendix says).
    fn hermite(p0: Quat, m0: Quat, p1: Quat, m1: Quat, s: f32, dt: f32) -> Quat {
        let [a, b, c, d] = hermite_weights(s);
        let v = a * glam::Vec4::from(p0)
            + b * dt * glam::Vec4::from(m0)
            + c * glam::Vec4::from(p1)
            + d * dt * glam::Vec4::from(m1);
        Quat::from_vec4(v).normalize()
    }
}

impl<T: Animatable> Track<T> {
    /// The key value of key `k` (the middle one of a cubic key's three).
    fn value(&self, k: usize) -> T {
        match self.interpolation {
            Interpolation::CubicSpline => self.values[3 * k + 1],
            _ => self.values[k],
        }
    }

    /// The track at time `t`.
    pub fn at(&self, t: f32) -> T {
        let last = self.times.len() - 1;
        if t <= self.times[0] {
            return self.value(0);
        }
        if t >= self.times[last] {
            return self.value(last);
        }
        // The key interval [times[k], times[k + 1]) holding t.
        let k = self.times.partition_point(|&key| key <= t) - 1;
        let dt = self.times[k + 1] - self.times[k];
        let s = (t - self.times[k]) / dt;
        match self.interpolation {
            Interpolation::Step => self.value(k),
            Interpolation::Linear => T::lerp(self.value(k), self.value(k + 1), s),
            Interpolation::CubicSpline => {
                let (out_tangent, in_tangent) = (self.values[3 * k + 2], self.values[3 * (k + 1)]);
                T::hermite(self.value(k), out_tangent, self.value(k + 1), in_tangent, s, dt)
            }
        }
    }
}

/// An entity's keyframed placement: `rest` with the animated components replaced.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Keyframes {
    pub rest: Transform,
    pub translation: Option<Track<Vec3>>,
    pub rotation: Option<Track<Quat>>,
    pub scale: Option<Track<Vec3>>,
}

impl Keyframes {
    /// The placement at `seconds`.
    pub fn at(&self, seconds: f32) -> Transform {
        let mut t = self.rest;
        if let Some(track) = &self.translation {
            t.translation = track.at(seconds).as_dvec3();
        }
        if let Some(track) = &self.rotation {
            t.rotation = track.at(seconds).normalize();
        }
        if let Some(track) = &self.scale {
            t.scale = track.at(seconds);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(interpolation: Interpolation, values: Vec<Vec3>) -> Track<Vec3> {
        Track { times: vec![1.0, 3.0], values, interpolation }
    }

    #[test]
    fn each_interpolation_passes_through_its_keys_and_holds_outside_them() {
        let (a, b) = (Vec3::ZERO, Vec3::new(2.0, 4.0, 6.0));
        let linear = track(Interpolation::Linear, vec![a, b]);
        assert_eq!((linear.at(0.0), linear.at(1.0), linear.at(2.0), linear.at(9.0)), (a, a, b * 0.5, b));
        let step = track(Interpolation::Step, vec![a, b]);
        assert_eq!((step.at(2.9), step.at(3.0)), (a, b));
        // Zero tangents inside the interval (the outer ones play no part): the smoothstep between
        // the keys, ½ at the middle.
        let cubic = track(Interpolation::CubicSpline, vec![Vec3::ONE, a, Vec3::ZERO, Vec3::ZERO, b, Vec3::ONE]);
        assert_eq!((cubic.at(1.0), cubic.at(2.0), cubic.at(3.0)), (a, b * 0.5, b));
    }

    /// A cubic track with the tangents of a straight line reproduces the line (the Hermite
    /// basis is exact on cubics, so on lines): tangents are per second, scaled by the interval.
    #[test]
    fn cubic_tangents_are_per_second() {
        let velocity = Vec3::new(1.0, 2.0, 3.0);
        let (p0, p1) = (Vec3::ZERO, velocity * 2.0);
        let cubic = track(Interpolation::CubicSpline, vec![velocity, p0, velocity, velocity, p1, velocity]);
        for t in [1.25, 2.0, 2.5] {
            assert!(cubic.at(t).abs_diff_eq(velocity * (t - 1.0), 1e-6), "{t}: {}", cubic.at(t));
        }
    }

    #[test]
    fn rotations_slerp() {
        let q = Track {
            times: vec![0.0, 1.0],
            values: vec![Quat::IDENTITY, Quat::from_rotation_y(std::f32::consts::FRAC_PI_2)],
            interpolation: Interpolation::Linear,
        };
        assert!(q.at(0.5).abs_diff_eq(Quat::from_rotation_y(std::f32::consts::FRAC_PI_4), 1e-6));
    }
}
