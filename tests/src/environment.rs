//! Environment maps in the tracer (`light::environment`), on generated maps written as EXR
//! beside a RON scene that places them (`environment_maps`): a white map in a furnace returns
//! the albedo, a map of one colour per hemisphere gives the closed-form irradiance on a plane,
//! a map of six colours by axis shows its orientation (and turns with its entity and its
//! `rotation`), and a sun 10⁴× brighter than its sky is sampled by luminance with less
//! variance than uniformly, to the same mean.

use candela_engine::components::Integrator;
use candela_engine::frame::{PassId, TraceOptions};
use candela_engine::image::{Film, TraceFilm};
use glam::Vec3;

use crate::environment_maps::{CUBE_FACE_FRAMES, CubeFaces, Panorama, axes, constant, hemispheres, sky_and_sun};
use crate::{On, engine, temp_dir, write_scene};

/// A scene of `entities` (RON, besides the environment) lit by `map`, written as `name.exr`
/// and placed by an entity `sky` with the given `transform` and Environment `fields`.
fn scene_with_map(
    name: &str,
    map: &Panorama,
    sky: (&str, &str),
    materials: &str,
    entities: &str,
) -> std::path::PathBuf {
    scene_with_source(name, &MapSource::Panorama(map), sky, materials, entities)
}

/// An environment's image: one panorama, or a cube map's faces.
enum MapSource<'a> {
    Panorama(&'a Panorama),
    Cube(&'a CubeFaces),
}

/// `scene_with_map` for either kind of map.
fn scene_with_source(
    name: &str,
    map: &MapSource,
    sky: (&str, &str),
    materials: &str,
    entities: &str,
) -> std::path::PathBuf {
    let dir = temp_dir("environment");
    let source = match map {
        MapSource::Panorama(map) => {
            map.write_exr(&dir.join(format!("{name}.exr")));
            format!("map: \"{name}.exr\"")
        }
        MapSource::Cube(faces) => faces.write_exr(&dir, name),
    };
    let (transform, fields) = sky;
    let ron = format!(
        r#"Scene(
    materials: {{ {materials} }},
    entities: [
        {entities}
        (name: "sky", transform: {transform}, light: Environment({source}{fields})),
    ],
)"#
    );
    write_scene(&dir, name, &ron)
}

/// An orthographic camera at `eye` looking at `target`, `side` pixels square over `height` m.
fn camera(eye: Vec3, target: Vec3, up: Vec3, height: f32, side: u32) -> String {
    format!(
        r#"(name: "camera", transform: LookAt(eye: ({}, {}, {}), target: ({}, {}, {}), up: ({}, {}, {})),
         camera: (projection: Orthographic(height: {height}, near: 0.01, far: 100), width: {side}, height: {side}, tonemap: None)),"#,
        eye.x, eye.y, eye.z, target.x, target.y, target.z, up.x, up.y, up.z
    )
}

fn direct(spp: u32) -> TraceOptions {
    TraceOptions { spp, integrator: Integrator::Direct, ..TraceOptions::default() }
}

/// The mean over the frame's pixels, and its standard error from the variances of the pixels'
/// means (pixels independent: each has its own random keys).
fn frame_mean(film: &TraceFilm) -> (Vec3, Vec3) {
    let (mean, variance) = (film.mean(), film.variance());
    let n = mean.pixels().len() as f32;
    let m = mean.pixels().iter().sum::<Vec3>() / n;
    let v = variance.pixels().iter().sum::<Vec3>();
    (m, v.powf(0.5) / n)
}

/// The white furnace under a map: a white map (radiance 1 in every texel) around a sphere of
/// albedo 0.8 (path tracing, 64 spp at 32²): every pixel on the sphere converges to 0.8 and
/// every background pixel is 1 — the map's importance sampling, its pdf and MIS with the BSDF
/// add up to the constant environment's answer. Bound: 5σ of the frame's mean over the sphere's
/// inner pixels (σ ≈ 1.3·10⁻³; measured 2.3σ), and 1e-6 for the background (the bilinear
/// filter of equal texels).
pub fn a_white_map_returns_the_albedo(on: &On) {
    let map = constant(64, 32, Vec3::ONE);
    let ron_camera = camera(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, Vec3::Y, 2.5, 32);
    let entities = format!(
        r#"{ron_camera}
        (name: "sphere", mesh: Sphere(radius: 1), material: "grey"),"#
    );
    let path = scene_with_map("white", &map, ("Identity", ""), r#""grey": Diffuse(albedo: 0.8)"#, &entities);
    let mut e = on.place(engine(&path));
    let options = TraceOptions { spp: 64, ..TraceOptions::default() };
    let film = on.trace(&mut e, 32, 32, options);
    let (mean, variance) = (film.mean(), film.variance());
    let (mut on_sphere, mut sum, mut var) = (0usize, Vec3::ZERO, Vec3::ZERO);
    for (i, (m, v)) in mean.pixels().iter().zip(variance.pixels()).enumerate() {
        let (x, y) = ((i % 32) as f32 + 0.5, (i / 32) as f32 + 0.5);
        let r = ((x - 16.0).powi(2) + (y - 16.0).powi(2)).sqrt() * 2.5 / 32.0;
        // Inside 0.85 every sample of the pixel (a pixel is 0.078 m) hits the sphere.
        if r < 0.85 {
            on_sphere += 1;
            sum += *m;
            var += *v;
        } else if r > 1.05 {
            assert!((*m - Vec3::ONE).abs().max_element() <= 1e-6, "background pixel {i}: {m}");
        }
    }
    let n = on_sphere as f32;
    let sigma = var.powf(0.5) / n;
    let got = sum / n;
    println!("white map furnace: sphere mean {got} (σ {sigma}) over {on_sphere} pixels");
    // The frame report gives the map's power, ∫ Le dω = 4π W·m⁻² (in mW·m⁻²; the sum over
    // the rows is a midpoint rule, 4·10⁻⁴ high at 32 rows), and its size.
    let report = crate::frame_on(&mut e, on.backend(), &[PassId::Trace]);
    let counts = &report.pass(PassId::Propagate).expect("the propagate pass").counts;
    let power = counts["environment_power_mw_per_m2"] as f64 / 1e3;
    assert!((power / (4.0 * std::f64::consts::PI) - 1.0).abs() < 1e-3, "power {power} W·m⁻²");
    assert_eq!(counts["environment_texels"], 64 * 32);
    assert!(((got - Vec3::splat(0.8)).abs() - 5.0 * sigma).max_element() <= 0.0, "{got} ± 5·{sigma}");
}

/// A map of radiance A above the horizon and B below lights a white Lambertian plane facing
/// up with irradiance πA (it sees the upper hemisphere alone), so its radiance is A; a plane
/// facing +x sees half of each: (A + B)/2. Direct lighting, 256 spp, within 5σ of the frame
/// mean; the negative control — the other plane's value — is rejected by 10σ or more.
pub fn a_two_hemisphere_map_gives_the_closed_form_irradiance(on: &On) {
    let (a, b) = HEMISPHERES;
    for (name, normal, expected, other) in [("up", Vec3::Y, a, (a + b) * 0.5), ("sideways", Vec3::X, (a + b) * 0.5, a)]
    {
        hemisphere_plane(on, (name, normal, false), "", direct(256), (expected, other));
    }
}

/// The two hemispheres as a cube map (128² faces): the same closed forms, the same bounds.
/// A cube is read into a panorama at load, before any renderer sees it, so every renderer
/// reads it as it reads a panorama: this runs on the CPU tracer alone.
pub fn a_two_hemisphere_cube_map_gives_the_closed_form_irradiance(on: &On) {
    let (a, b) = HEMISPHERES;
    for (name, normal, expected, other) in
        [("cube-up", Vec3::Y, a, (a + b) * 0.5), ("cube-sideways", Vec3::X, (a + b) * 0.5, a)]
    {
        hemisphere_plane(on, (name, normal, true), "", direct(256), (expected, other));
    }
}

/// A cube map of eight colours by octant — (x > 0, y > 0, z > 0) as (r, g, b), generated by
/// the convention written out in `CUBE_FACE_FRAMES`, not the engine's — seen in 24
/// directions, four on each face, one in each quarter of it (a point 0.5 along its right and
/// 0.3 along its up, signs varied): each shows its own octant's colour. A swapped face, or one
/// mirrored left to right or top to bottom, shows a neighbouring octant's in two of its four.
/// Turned by `rotation: 90`, the map's octant of (1, 1, 1) is seen toward R_y(90°)·(1, 1, 1)
/// = (1, 1, −1).
pub fn a_cube_map_shows_its_orientation(on: &On) {
    let octant = |d: Vec3| Vec3::new((d.x > 0.0) as u8 as f32, (d.y > 0.0) as u8 as f32, (d.z > 0.0) as u8 as f32);
    let faces = CubeFaces::from_direction(16, octant);
    let ron_camera = camera(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y, 0.01, 3);
    let upright = scene_with_source("octants", &MapSource::Cube(&faces), ("Identity", ""), "", &ron_camera);
    for (axis, right, up) in CUBE_FACE_FRAMES {
        for (sr, su) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
            let dir = (axis + right * (0.5 * sr) + up * (0.3 * su)).normalize();
            let seen = background_seen(on, &upright, dir);
            assert!(
                (seen - octant(dir)).abs().max_element() <= 1e-6,
                "looking along {dir}: {seen}, not {}",
                octant(dir)
            );
        }
    }
    let turned =
        scene_with_source("octants-turned", &MapSource::Cube(&faces), ("Identity", ", rotation: 90"), "", &ron_camera);
    let seen = background_seen(on, &turned, Vec3::new(1.0, 1.0, -1.0).normalize());
    assert!((seen - Vec3::ONE).abs().max_element() <= 1e-6, "turned: {seen}, not the (1, 1, 1) octant's white");
}

/// The Whitted integrator samples lights alone, without MIS: under `sampling: Compensated`,
/// which leaves what is darker than the map's mean to BSDF sampling, it draws the map by
/// luminance instead (`sample_light_without_mis`), so the plane facing +x — half of what it
/// sees is the darker lower hemisphere, which compensated sampling never draws — still gets
/// (A + B)/2, within 5σ (256 spp); the control as above. (Drawing from the compensated
/// distribution gave A/2, the lower hemisphere lost.) CPU only: Whitted runs there.
pub fn whitted_lights_by_a_compensated_map_without_bias(on: &On) {
    let (a, b) = HEMISPHERES;
    let whitted = TraceOptions { spp: 256, integrator: Integrator::Whitted, ..TraceOptions::default() };
    hemisphere_plane(on, ("whitted", Vec3::X, false), ", sampling: Compensated", whitted, ((a + b) * 0.5, a));
}

/// The two hemispheres' radiances, A above the horizon and B below.
const HEMISPHERES: (Vec3, Vec3) = (Vec3::new(1.0, 0.5, 0.25), Vec3::new(0.125, 0.25, 1.0));

/// A white Lambertian quad facing `normal` under the hemispheres map (a panorama, or with
/// `cube` a cube map; Environment `fields`),
/// seen straight on from 3 m, traced with `options`: its frame mean within 5σ of `expected`,
/// and `other` 10σ or more away.
fn hemisphere_plane(
    on: &On,
    (name, normal, cube): (&str, Vec3, bool),
    fields: &str,
    options: TraceOptions,
    (expected, other): (Vec3, Vec3),
) {
    let (a, b) = HEMISPHERES;
    // 128 rows: the bilinear filter blends the hemispheres within half a row of the horizon,
    // where a plane facing up sees them at cos θ < π/256, so the blend moves its irradiance by
    // a fraction of order (π/256)² ≈ 1.5·10⁻⁴, under the 5σ bound (at 32 rows it was 16× that,
    // 10⁻³: about 1σ).
    let panorama = hemispheres(256, 128, a, b);
    // A cube map's horizon runs along its side faces' middle rows, blended within a texel of
    // it (1/64 rad at 128²): as for the panorama's half row, (1/64)² ≈ 2.4·10⁻⁴.
    let faces = CubeFaces::from_direction(128, |d| if d.y >= 0.0 { a } else { b });
    let map = if cube { MapSource::Cube(&faces) } else { MapSource::Panorama(&panorama) };
    let up = if normal == Vec3::Y { Vec3::NEG_Z } else { Vec3::Y };
    let ron_camera = camera(normal * 3.0, Vec3::ZERO, up, 0.5, 16);
    let facing = if normal == Vec3::Y {
        "Trs(rotation: AxisAngle(axis: (1, 0, 0), degrees: -90))"
    } else {
        "Trs(rotation: AxisAngle(axis: (0, 1, 0), degrees: 90))"
    };
    let entities = format!(
        r#"{ron_camera}
        (name: "plane", transform: {facing}, mesh: Quad, material: "white"),"#
    );
    let path = scene_with_source(name, &map, ("Identity", fields), r#""white": Diffuse(albedo: 1)"#, &entities);
    let mut e = on.place(engine(&path));
    let (got, sigma) = frame_mean(&on.trace(&mut e, 16, 16, options));
    println!("hemispheres, plane {name}: {got} against {expected} (σ {sigma})");
    assert!(((got - expected).abs() - 5.0 * sigma).max_element() <= 1e-6, "{name}: {got} against {expected}");
    assert!((got - other).abs().max_element() >= 10.0 * sigma.max_element(), "{name}: the control is not rejected");
}

/// The colour the first camera's centre pixel sees of the background, looking along `dir`.
fn background_seen(on: &On, path: &std::path::Path, dir: Vec3) -> Vec3 {
    let mut e = on.place(engine(path));
    let up = if dir.y.abs() > 0.9 { Vec3::NEG_Z } else { Vec3::Y };
    {
        use candela_engine::components::Transform;
        let camera = e.cameras()[0];
        let placed = Transform::try_look_at(glam::DVec3::ZERO, dir.as_dvec3(), up).unwrap();
        *e.world_mut().get_mut::<Transform>(camera).unwrap() = placed;
    }
    let film: Film = on.trace(&mut e, 3, 3, direct(1)).mean();
    film.get(1, 1)
}

/// A map of six colours by axis (`environment_maps::axes`, laid out by image regions: the
/// documented convention, independent of the engine's mapping): a camera looking along each
/// world axis sees that axis's colour in the background. Turned by its entity's transform
/// (90° about +y) and, separately, by the Environment's `rotation: 90`, the map frame's +x is
/// seen looking down world −z and its −z looking along −x (R_y(90°) takes +x to −z). A mirrored
/// u, a flipped v or a turn the wrong way would each swap two of these colours.
pub fn an_asymmetric_map_shows_its_orientation(on: &On) {
    let colours = [
        Vec3::new(1.0, 0.0, 0.0), // +x
        Vec3::new(0.0, 1.0, 1.0), // −x
        Vec3::new(0.0, 1.0, 0.0), // +y
        Vec3::new(1.0, 0.0, 1.0), // −y
        Vec3::new(0.0, 0.0, 1.0), // +z
        Vec3::new(1.0, 1.0, 0.0), // −z
    ];
    let map = axes(64, 32, colours);
    let ron_camera = camera(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y, 0.01, 3);
    let axes_dirs = [Vec3::X, Vec3::NEG_X, Vec3::Y, Vec3::NEG_Y, Vec3::Z, Vec3::NEG_Z];
    let upright = scene_with_map("axes", &map, ("Identity", ""), "", &ron_camera);
    for (dir, colour) in axes_dirs.iter().zip(colours) {
        let seen = background_seen(on, &upright, *dir);
        assert!((seen - colour).abs().max_element() <= 1e-6, "looking along {dir}: {seen}, not {colour}");
    }
    let turned = [
        ("by its entity", ("Trs(rotation: AxisAngle(axis: (0, 1, 0), degrees: 90))", "")),
        ("by rotation", ("Identity", ", rotation: 90")),
    ];
    for (how, sky) in turned {
        let path = scene_with_map("axes-turned", &map, sky, "", &ron_camera);
        for (dir, colour, was) in [(Vec3::NEG_Z, colours[0], "+x"), (Vec3::NEG_X, colours[5], "−z")] {
            let seen = background_seen(on, &path, dir);
            assert!(
                (seen - colour).abs().max_element() <= 1e-6,
                "turned {how}, looking along {dir}: {seen}, not the map's {was} colour {colour}"
            );
        }
    }
}

/// A sun 10⁴× brighter than its sky (radiance 2·10⁴ over a disc of 3°, against a sky of 0.5
/// to 1 and a ground of 0.2) over a white Lambertian floor, direct lighting at 2048 spp on 32²
/// (enough for the uniform frame's mean to be known to about 1%):
/// drawing the map's directions by luminance (the default) and uniformly (`sampling:
/// Uniform`) give the same frame mean (z < 4; measured 0.08), and the luminance
/// draws have less variance — under a hundredth (measured 1/1400). Negative control: the
/// uniform mean against the luminance one scaled by 0.9 gives z ≥ 4, so the z-test sees a 10%
/// bias. The MIS-compensated draws (`sampling: Compensated`) give the same mean too (z < 4),
/// their variance measured against the luminance draws' (docs/environment.md).
pub fn importance_sampling_a_sun_beats_uniform_sampling(on: &On) {
    let sun_direction = Vec3::new(0.3, 0.8, 0.2).normalize();
    let map = sky_and_sun(
        256,
        128,
        (Vec3::splat(0.5), Vec3::splat(0.2)),
        (Vec3::splat(2e4), sun_direction, 3f32.to_radians()),
    );
    let ron_camera = camera(Vec3::new(0.0, 3.0, 0.0), Vec3::ZERO, Vec3::NEG_Z, 1.0, 32);
    let entities = format!(
        r#"{ron_camera}
        (name: "floor", transform: Trs(rotation: AxisAngle(axis: (1, 0, 0), degrees: -90), scale: 2), mesh: Quad, material: "white"),"#
    );
    let frame = |name: &str, sampling: &str| {
        let path = scene_with_map(name, &map, ("Identity", sampling), r#""white": Diffuse(albedo: 1)"#, &entities);
        let mut e = on.place(engine(&path));
        let film = on.trace(&mut e, 32, 32, direct(2048));
        let variance = film.variance().pixels().iter().map(|v| crate::luminance(*v)).sum::<f32>();
        (frame_mean(&film), variance)
    };
    let ((luminance_mean, luminance_se), luminance_var) = frame("sun-luminance", "");
    let ((uniform_mean, uniform_se), uniform_var) = frame("sun-uniform", ", sampling: Uniform");
    let ((compensated_mean, compensated_se), compensated_var) = frame("sun-compensated", ", sampling: Compensated");
    let compensated_z = ((compensated_mean - luminance_mean).abs()
        / (compensated_se * compensated_se + luminance_se * luminance_se).powf(0.5))
    .max_element();
    println!(
        "sun: compensated {compensated_mean} (se {compensated_se}), z {compensated_z:.2} against luminance; variance ratio {:.3}",
        compensated_var / luminance_var
    );
    assert!(compensated_z < 4.0, "the MIS-compensated mean differs");
    let z = |a: Vec3, b: Vec3| {
        let se = (luminance_se * luminance_se + uniform_se * uniform_se).powf(0.5);
        ((a - b).abs() / se).max_element()
    };
    println!(
        "sun: luminance {luminance_mean} (se {luminance_se}), uniform {uniform_mean} (se {uniform_se}); z {:.2}; variance ratio {:.4}",
        z(luminance_mean, uniform_mean),
        luminance_var / uniform_var
    );
    assert!(z(luminance_mean, uniform_mean) < 4.0, "the two means differ");
    assert!(
        luminance_var * 100.0 < uniform_var,
        "luminance sampling's variance is {luminance_var}, uniform's {uniform_var}"
    );
    assert!(z(luminance_mean * 0.9, uniform_mean) >= 4.0, "the z-test does not see a 10% bias");
}
