//! glTF animations as `Keyframes` on the nodes they move: each channel's sampler read like any
//! accessor (times as scalars, which must be finite and increase; values as VEC3 or, for
//! rotations, VEC4 — floats or normalized integers), one value per key for step and linear, three
//! for cubic splines. Every animation of the file plays, from t = 0 (a file's animations are
//! usually its one clip, or clips of different nodes); a channel that targets what an earlier
//! one did replaces it, and the report says so. Morph-target weights are reported, not played.

use std::collections::HashMap;

use glam::{Quat, Vec3};
use gltf::animation::{Interpolation as GltfInterpolation, Property};

use super::accessor::Buffers;
use super::error::{GltfError, element};
use super::node::GltfNode;
use super::report::GltfReport;
use crate::components::{Interpolation, Keyframes, Track};

/// The keyframes of each animated node, by its index in `nodes`.
pub(super) fn keyframes(
    buffers: &Buffers,
    document: &gltf::Document,
    nodes: &[GltfNode],
    report: &mut GltfReport,
) -> Result<HashMap<usize, Keyframes>, GltfError> {
    let in_scene: HashMap<usize, usize> = nodes.iter().enumerate().map(|(i, n)| (n.index, i)).collect();
    let mut animated: HashMap<usize, Keyframes> = HashMap::new();
    for animation in document.animations() {
        let owner = element("animation", animation.index(), animation.name());
        for channel in animation.channels() {
            let what = format!("{owner} channel {}", channel.index());
            let target = channel.target();
            let Some(&node) = in_scene.get(&target.node().index()) else { continue };
            let sampler = channel.sampler();
            let interpolation = match sampler.interpolation() {
                GltfInterpolation::Step => Interpolation::Step,
                GltfInterpolation::Linear => Interpolation::Linear,
                GltfInterpolation::CubicSpline => Interpolation::CubicSpline,
            };
            let times = times(buffers, &sampler.input(), &what)?;
            let per_key = if interpolation == Interpolation::CubicSpline { 3 } else { 1 };
            let keys = Keyframes { rest: nodes[node].transform, translation: None, rotation: None, scale: None };
            let entry = animated.entry(node).or_insert(keys);
            let output = sampler.output();
            let expected = times.len() * per_key;
            let counted = |n: usize| {
                if n == expected {
                    Ok(())
                } else {
                    let at = element("accessor", output.index(), output.name());
                    Err(GltfError::new(
                        buffers.path,
                        at,
                        format!("{what}'s output has {n} values; {} keys need {expected}", times.len()),
                    ))
                }
            };
            let replaced = match target.property() {
                Property::Translation | Property::Scale => {
                    let (values, _) = buffers.floats(&output, "a translation or scale output", &[3])?;
                    let values: Vec<Vec3> = values.chunks_exact(3).map(Vec3::from_slice).collect();
                    counted(values.len())?;
                    let track = Some(Track { times, values, interpolation });
                    if target.property() == Property::Translation {
                        std::mem::replace(&mut entry.translation, track).is_some()
                    } else {
                        std::mem::replace(&mut entry.scale, track).is_some()
                    }
                }
                Property::Rotation => {
                    let (values, _) = buffers.floats(&output, "a rotation output", &[4])?;
                    let values: Vec<Quat> =
                        values.chunks_exact(4).map(|q| Quat::from_xyzw(q[0], q[1], q[2], q[3])).collect();
                    counted(values.len())?;
                    entry.rotation.replace(Track { times, values, interpolation }).is_some()
                }
                Property::MorphTargetWeights => {
                    report.skip(format!("{what}: morph-target weights not played"));
                    false
                }
            };
            if replaced {
                report.skip(format!("{what}: replaces an earlier channel on {}", nodes[node].name));
            }
        }
    }
    // Nodes whose every channel was skipped carry nothing to play.
    animated.retain(|_, k| k.translation.is_some() || k.rotation.is_some() || k.scale.is_some());
    Ok(animated)
}

/// A sampler's key times: finite, increasing scalars.
fn times(buffers: &Buffers, input: &gltf::Accessor, what: &str) -> Result<Vec<f32>, GltfError> {
    let (times, _) = buffers.floats(input, "key times", &[1])?;
    let at = element("accessor", input.index(), input.name());
    if let Some(i) = (0..times.len()).find(|&i| !times[i].is_finite() || (i > 0 && times[i] <= times[i - 1])) {
        return Err(GltfError::new(
            buffers.path,
            at,
            format!("{what}: key time {i} is {}, not finite and after the one before", times[i]),
        ));
    }
    Ok(times)
}
