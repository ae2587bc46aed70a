//! `candela render` as a library call: the same files, summary and errors without the binary.

use candela_engine::frame::PassId;
use candela_systems::Error;
use candela_systems::render_job::{RenderJob, RenderKind};
use candela_tests::{scene, temp_dir};

#[test]
fn a_render_job_writes_both_frames_and_reports_what_it_did() {
    let dir = temp_dir("render-job");
    let out = dir.join("box.exr").to_string_lossy().into_owned();
    let report = dir.join("report.json");
    let job = RenderJob {
        kind: RenderKind::Both,
        width: Some(32),
        height: Some(24),
        spp: 2,
        frames: 1,
        out: Some(out.clone()),
        report: Some(report.clone()),
        variance: true,
        ..RenderJob::new(scene("cornell_box.ron"))
    };
    let mut frames = 0;
    let outcome = job.start().unwrap().run(|_| frames += 1).unwrap();
    assert_eq!(frames, 1);
    for file in ["box.exr", "box.traced.exr", "box.traced.exr.json", "box.variance.exr", "report.json"] {
        assert!(dir.join(file).is_file(), "{file} written");
    }
    assert_eq!((outcome.width, outcome.height), (32, 24));
    let traced = outcome.traced.expect("a traced film");
    assert_eq!(traced.spp, 2);
    assert!(traced.mean.min_element() > 0.0, "the lit box has a positive mean");
    assert!(outcome.mean_ms(PassId::Raster).is_some() && outcome.mean_ms(PassId::Trace).is_some());
    assert!(outcome.summary().starts_with(&format!("wrote {out}: 32×24, 1 frame(s)")), "{}", outcome.summary());
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(report).unwrap()).unwrap();
    assert_eq!(json["frames"][0]["passes"][0]["name"], "simulate");
}

#[test]
fn a_render_job_refuses_what_cannot_be_done_with_a_typed_error() {
    let named = RenderJob { camera: Some("nobody".into()), ..RenderJob::new(scene("cornell_box.ron")) };
    assert!(matches!(named.start(), Err(Error::NoSuchCamera { name, .. }) if name == "nobody"));
    let overwritten = RenderJob { frames: 3, out: Some("one.png".into()), ..RenderJob::new(scene("cornell_box.ron")) };
    assert!(matches!(overwritten.start(), Err(Error::Invalid(m)) if m.contains("overwritten")));
    let missing = RenderJob::new(scene("no_such_scene.ron"));
    assert!(matches!(missing.start(), Err(Error::Scene(_))));
}
