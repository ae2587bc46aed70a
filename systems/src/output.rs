//! The `output` pass: each requested camera film written to disk, one file per frame. A failed
//! write is recorded (never a panic) and the frame goes on; the caller reads `OutputErrors`.

use std::borrow::Cow;
use std::path::PathBuf;

use bevy_ecs::prelude::*;
use candela_engine::components::{Camera, CameraFilm};
use candela_engine::frame::{FrameReport, PassId, PassInfo, PassTimer, SimulationClock};
use candela_engine::image::{ImageWriteError, TraceFilm, write_image};
use candela_engine::{Engine, Plugin};

#[derive(Debug, Clone, Copy, Default)]
pub struct OutputPlugin;

impl Plugin for OutputPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.world_mut().init_resource::<OutputTargets>();
        engine.world_mut().init_resource::<OutputErrors>();
        engine.add_pass(PassInfo::cpu(PassId::Output, output_needed), write_outputs);
    }
}

/// Which camera's film goes where. `pattern` may hold `{}` or `{:0N}` for the frame index.
#[derive(Resource, Clone, Debug, Default)]
pub struct OutputTargets(pub Vec<OutputTarget>);

#[derive(Clone, Debug)]
pub struct OutputTarget {
    pub camera: Entity,
    pub pattern: String,
    pub source: FilmSource,
}

/// Which of a camera's films a target writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FilmSource {
    Raster,
    /// The traced mean, with a JSON sidecar (`<file>.json`) recording spp and options.
    Traced,
    /// The variance of the traced mean, per pixel and channel.
    TracedVariance,
}

/// Writes that failed, in order.
#[derive(Resource, Clone, Debug, Default)]
pub struct OutputErrors(pub Vec<String>);

fn output_needed(world: &World) -> Result<(), String> {
    if world.resource::<OutputTargets>().0.is_empty() {
        Err("no output file requested (films stay in memory)".into())
    } else {
        Ok(())
    }
}

/// Whether a pattern names the frame index.
pub fn has_frame_placeholder(pattern: &str) -> bool {
    frame_path(pattern, 0).is_ok_and(|p| p.to_string_lossy() != pattern)
}

/// Substitutes the frame index into `{}` or `{:0N}` (zero-padded to N digits).
pub fn frame_path(pattern: &str, frame: u64) -> Result<PathBuf, String> {
    let Some(open) = pattern.find('{') else {
        return Ok(PathBuf::from(pattern));
    };
    let close = pattern[open..].find('}').map(|c| open + c).ok_or_else(|| format!("'{pattern}': unclosed '{{'"))?;
    let spec = &pattern[open + 1..close];
    let index = match spec {
        "" => frame.to_string(),
        _ => {
            let width = spec
                .strip_prefix(":0")
                .and_then(|w| w.parse::<usize>().ok())
                .ok_or_else(|| format!("'{pattern}': the placeholder must be {{}} or {{:0N}}, got {{{spec}}}"))?;
            format!("{frame:0width$}")
        }
    };
    Ok(PathBuf::from(format!("{}{}{}", &pattern[..open], index, &pattern[close + 1..])))
}

fn write_outputs(
    targets: Res<OutputTargets>,
    clock: Res<SimulationClock>,
    films: Query<(&Camera, &CameraFilm, Option<&TraceFilm>)>,
    mut errors: ResMut<OutputErrors>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    if !report.errors.is_empty() {
        // A pass failed this frame: its films are not the frame asked for, and an image under
        // the requested name would pass for one. (The render fails with the pass's error.)
        report.ran(PassId::Output, timer.ms(), &[("images_written", 0)]);
        report.skip_part(PassId::Output, "every image", "a pass failed this frame");
        return;
    }
    let mut written = 0;
    for target in &targets.0 {
        let result = frame_path(&target.pattern, clock.frame).and_then(|path| {
            let (camera, raster, traced) =
                films.get(target.camera).map_err(|_| format!("{}: the camera entity is gone", target.pattern))?;
            let traced = || traced.ok_or_else(|| format!("{}: this camera has no traced film", path.display()));
            // The raster film is written in place; traced films are resolved (mean, variance) first.
            let film = match target.source {
                FilmSource::Raster => Cow::Borrowed(&raster.0),
                FilmSource::Traced => Cow::Owned(traced()?.mean()),
                FilmSource::TracedVariance => Cow::Owned(traced()?.variance()),
            };
            match write_image(&film, &path, camera.exposure, camera.tonemap) {
                Ok(()) => {}
                // Only a failed write has an image worth rescuing; an unknown format would fail
                // the same way in the temporary folder.
                Err(e @ ImageWriteError::Write { .. }) => {
                    return Err(match rescue(&film, &path, clock.frame, camera) {
                        Some(saved) => format!("{e} (the image was saved to {} instead)", saved.display()),
                        None => format!("{e} (and no rescue copy could be written to the temporary folder)"),
                    });
                }
                Err(e) => return Err(e.to_string()),
            }
            if target.source == FilmSource::Traced {
                let t = traced()?;
                let sidecar = serde_json::json!({ "spp": t.spp, "options": t.key.map(|k| k.options) });
                let mut json_path = path.clone().into_os_string();
                json_path.push(".json");
                std::fs::write(&json_path, sidecar.to_string())
                    .map_err(|e| format!("{}: {e}", PathBuf::from(&json_path).display()))?;
            }
            Ok(())
        });
        match result {
            Ok(()) => written += 1,
            Err(e) => errors.0.push(e),
        }
    }
    report.ran(PassId::Output, timer.ms(), &[("images_written", written)]);
}

/// When a film cannot be written where asked (a full disk, a vanished folder), it is not lost:
/// the same image goes to the system's temporary folder, named after the file and the frame.
fn rescue(film: &candela_engine::image::Film, path: &std::path::Path, frame: u64, camera: &Camera) -> Option<PathBuf> {
    let name = path.file_name()?.to_string_lossy();
    let target = std::env::temp_dir().join(format!("candela-rescue-{}-{frame}-{name}", std::process::id()));
    write_image(film, &target, camera.exposure, camera.tonemap).ok().map(|()| target)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_patterns_substitute_the_index() {
        assert_eq!(frame_path("out/frame_{:04}.png", 7).unwrap(), PathBuf::from("out/frame_0007.png"));
        assert_eq!(frame_path("f{}.exr", 12).unwrap(), PathBuf::from("f12.exr"));
        assert_eq!(frame_path("plain.png", 3).unwrap(), PathBuf::from("plain.png"));
        assert!(frame_path("bad{x}.png", 0).is_err());
        assert!(has_frame_placeholder("a_{:03}.png") && !has_frame_placeholder("a.png"));
    }
}
