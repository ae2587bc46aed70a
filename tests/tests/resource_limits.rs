//! Memory is estimated before a render allocates anything (`candela_systems::memory`): a
//! request over the limit is refused with the estimate, the largest part and the option that
//! lowers it — never an abort — and nothing is written.

use candela_systems::Error;
use candela_systems::render_job::{RenderJob, RenderKind};
use candela_tests::{scene, temp_dir};

const GIB: u64 = 1 << 30;

#[test]
fn a_film_larger_than_the_limit_is_refused_naming_the_size_options() {
    let out = temp_dir("memory").join("huge.exr");
    let job = RenderJob {
        kind: RenderKind::Both,
        width: Some(16384),
        height: Some(16384),
        out: Some(out.to_string_lossy().into_owned()),
        memory_limit: Some(4 * GIB),
        ..RenderJob::new(scene("cornell_box.ron"))
    };
    let Err(e @ Error::OutOfMemory { needed, .. }) = job.start() else {
        panic!("a 16384² traced film fits in 4 GiB?")
    };
    let message = e.to_string();
    // 16384² pixels × (12 raster + 36 traced) bytes = 12 GiB, plus the shadow maps.
    assert!(needed >= 12 * GIB, "{message}");
    assert!(message.contains("traced film of camera") && message.contains("--width, --height"), "{message}");
    assert!(!out.exists(), "nothing is written");
}

#[test]
fn shadow_maps_larger_than_the_limit_are_refused_naming_the_resolution() {
    let dir = temp_dir("memory-shadow");
    let path = dir.join("lamp.ron");
    std::fs::write(
        &path,
        r#"Scene(
            materials: { "m": Diffuse(albedo: 0.5) },
            entities: [
                (name: "camera", transform: Trs(translation: (0, 1, 4)),
                 camera: (projection: Perspective(fov: Vertical(45), near: 0.1, far: 100), width: 64, height: 48)),
                (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 4), mesh: Quad, material: "m"),
                (name: "lamp", transform: Trs(translation: (0, 3, 0)),
                 light: Point(intensity: 10, shadows: true, shadow: (resolution: 8192))),
            ],
        )"#,
    )
    .unwrap();
    // Six faces of 8192² depths: 1.5 GiB.
    let job = RenderJob {
        memory_limit: Some(GIB),
        out: Some(dir.join("lamp.png").to_string_lossy().into()),
        ..RenderJob::new(&path)
    };
    let Err(e @ Error::OutOfMemory { .. }) = job.start() else { panic!("1.5 GiB of shadow maps fit in 1 GiB?") };
    let message = e.to_string();
    assert!(
        message.contains("shadow maps of light 'lamp' (1.50 GiB; lower the light's shadow.resolution)"),
        "{message}"
    );
    // Within the limit the same render starts.
    let job = RenderJob {
        memory_limit: Some(2 * GIB),
        out: Some(dir.join("lamp.png").to_string_lossy().into()),
        ..RenderJob::new(&path)
    };
    assert!(job.start().is_ok());
}
