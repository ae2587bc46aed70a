//! The CPU rasterizer against closed forms: watertight coverage, perspective-correct
//! interpolation, near-plane clipping, depth precision, MSAA coverage, back-face culling.

use candela_engine::frame::PassId;
use candela_tests::{Pinhole, engine_from_ron, render, temp_dir};
use glam::Vec3;

/// Writes an OBJ file and returns its path.
fn obj(name: &str, vertices: &[Vec3], faces: &[[usize; 3]]) -> std::path::PathBuf {
    let mut text = String::new();
    for v in vertices {
        text += &format!("v {} {} {}\n", v.x, v.y, v.z);
    }
    for f in faces {
        text += &format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
    }
    let path = temp_dir("obj").join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_fan_of_triangles_has_no_cracks() {
    // A 40-gon fanned around its centre, pure emitter of radiance 1 over black, 16× MSAA: a
    // crack or a missed sample on any shared edge would leave a pixel below 1.
    let n = 40;
    let mut v = vec![Vec3::new(0.013, -0.021, 0.0)];
    v.extend((0..n).map(|k| {
        let a = k as f32 / n as f32 * std::f32::consts::TAU;
        Vec3::new(0.9 * a.cos(), 0.9 * a.sin(), 0.0)
    }));
    let faces: Vec<_> = (0..n).map(|k| [0, 1 + k, 1 + (k + 1) % n]).collect();
    let path = obj("fan.obj", &v, &faces);
    let mut e = engine_from_ron(&format!(
        r#"Scene(
            materials: {{ "glow": Emissive(radiance: 1) }},
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 0, 3), target: (0, 0, 0)),
                 camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 10), width: 97, height: 97, msaa: 16)),
                (name: "fan", mesh: File("{}"), material: "glow"),
            ],
        )"#,
        path.display()
    ))
    .unwrap();
    let film = render(&mut e);
    // Rim vertices projected to pixels by the hand-derived pinhole (not the engine's matrix, so
    // a wrong projection cannot agree with itself); a pixel is inside when its four corners are.
    let pinhole = Pinhole {
        eye: Vec3::new(0.0, 0.0, 3.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fov_y_degrees: 40.0,
        width: 97,
        height: 97,
    };
    let rim: Vec<[f32; 2]> = v[1..].iter().map(|p| pinhole.pixel(*p).to_array()).collect();
    // The rim is convex: a point is inside when it lies on the same side of every rim edge.
    let inside = |x: f32, y: f32| {
        let sides: Vec<f32> = (0..n)
            .map(|k| {
                let (a, b) = (rim[k], rim[(k + 1) % n]);
                (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])
            })
            .collect();
        sides.iter().all(|&s| s > 0.0) || sides.iter().all(|&s| s < 0.0)
    };
    let mut checked = 0;
    for y in 0..97 {
        for x in 0..97 {
            let (fx, fy) = (x as f32, y as f32);
            if inside(fx, fy) && inside(fx + 1.0, fy) && inside(fx, fy + 1.0) && inside(fx + 1.0, fy + 1.0) {
                assert_eq!(film.get(x, y), Vec3::ONE, "pixel ({x}, {y}) inside the fan lost samples");
                checked += 1;
            }
        }
    }
    assert!(checked > 4000, "most of the disk is checked: {checked}");
}

#[test]
fn interpolation_is_perspective_correct_on_a_receding_plane() {
    // A floor lit by a point light; the camera looks down at a grazing angle so screen-space
    // interpolation of world positions would be far off. Expected radiance per pixel comes from
    // intersecting the pixel-centre ray with the plane y = 0.
    let mut e = engine_from_ron(
        r#"Scene(
            materials: { "white": Diffuse(albedo: 1) },
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 1, 0), target: (0, 0, -4)),
                 camera: (projection: Perspective(fov: Vertical(60), near: 0.05, far: 200), width: 64, height: 64)),
                (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 50), mesh: Quad, material: "white"),
                (name: "lamp", transform: Trs(translation: (0.5, 3, -6)), light: Point(intensity: 10)),
            ],
        )"#,
    )
    .unwrap();
    let report = e.run_frame();
    assert!(
        report.pass(PassId::Raster).unwrap().counts["triangles_clipped"] > 0,
        "the floor reaches behind the camera"
    );
    let camera = e.cameras()[0];
    let film = e.frame(camera).unwrap().clone();
    let eye = Vec3::new(0.0, 1.0, 0.0);
    // Pixel centres' rays from the hand-derived pinhole, not the engine's inverse matrix.
    let pinhole =
        Pinhole { eye, target: Vec3::new(0.0, 0.0, -4.0), up: Vec3::Y, fov_y_degrees: 60.0, width: 64, height: 64 };
    let light = Vec3::new(0.5, 3.0, -6.0);
    let mut worst: f32 = 0.0;
    for y in 32..64 {
        for x in 0..64 {
            let dir = pinhole.ray(glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let t = -eye.y / dir.y;
            let p = eye + t * dir;
            let to_light = light - p;
            let r = to_light.length();
            let expected = 10.0 * (to_light.y / r) / (r * r) / std::f32::consts::PI;
            let got = film.get(x, y).x;
            worst = worst.max((got - expected).abs() / expected);
        }
    }
    // Tolerance: vertex snapping (1/256 px) and f32 interpolation (measured 1.1e-4); affine
    // (not perspective-correct) interpolation errs by tens of percent here.
    assert!(worst < 4e-4, "worst relative error {worst}");
}

#[test]
fn a_floor_reaching_behind_the_camera_is_clipped_and_drawn_exactly() {
    // Camera 1 m above an infinite-looking floor, looking at the horizon: every pixel below the
    // horizon shows the floor's exact radiance albedo/π · E · cosθ, every pixel above is black.
    let mut e = engine_from_ron(
        r#"Scene(
            materials: { "grey": Diffuse(albedo: 0.5) },
            entities: [
                (name: "cam", transform: LookAt(eye: (0, 1, 0), target: (0, 1, -1)),
                 camera: (projection: Perspective(fov: Vertical(90), near: 0.01, far: 1000), width: 40, height: 40)),
                (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 400), mesh: Quad, material: "grey"),
                (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (0, -1, 0), up: (0, 0, -1)), light: Directional(irradiance: 2)),
            ],
        )"#,
    )
    .unwrap();
    let report = e.run_frame();
    assert!(report.pass(PassId::Raster).unwrap().counts["triangles_clipped"] >= 1);
    let camera = e.cameras()[0];
    let film = e.frame(camera).unwrap().clone();
    let expected = 0.5 / std::f32::consts::PI * 2.0;
    for y in 0..40 {
        for x in 0..40 {
            let v = film.get(x, y);
            assert!(v.is_finite());
            if y >= 21 {
                assert!((v.x - expected).abs() < 1e-5, "floor pixel ({x}, {y}) = {v}");
            } else if y < 19 {
                assert_eq!(v, Vec3::ZERO, "sky pixel ({x}, {y})");
            }
        }
    }
}

#[test]
fn quads_a_millimetre_apart_at_a_hundred_metres_keep_their_order() {
    for front_first in [true, false] {
        let front =
            r#"(name: "front", transform: Trs(translation: (0, 0, -100), scale: 20), mesh: Quad, material: "red"),"#;
        let back = r#"(name: "back", transform: Trs(translation: (0, 0, -100.001), scale: 20), mesh: Quad, material: "green"),"#;
        let (a, b) = if front_first { (front, back) } else { (back, front) };
        let mut e = engine_from_ron(&format!(
            r#"Scene(
                materials: {{ "red": Emissive(radiance: (1, 0, 0)), "green": Emissive(radiance: (0, 1, 0)) }},
                entities: [
                    (name: "cam", camera: (projection: Perspective(fov: Vertical(10), near: 0.1, far: 1000), width: 32, height: 32)),
                    {a}
                    {b}
                ],
            )"#
        ))
        .unwrap();
        let film = render(&mut e);
        for (i, p) in film.pixels().iter().enumerate() {
            assert_eq!(
                *p,
                Vec3::new(1.0, 0.0, 0.0),
                "pixel {i}: the nearer quad wins (front drawn first: {front_first})"
            );
        }
    }
}

#[test]
fn msaa_quantises_coverage_and_converges_to_the_exact_area() {
    // An edge x = 0.1 + 0.3·y across an orthographic view of [−1, 1]²: each pixel's value is its
    // covered-sample fraction k/N; the error against the exact covered area falls with N.
    let path = obj(
        "edge.obj",
        &[Vec3::new(-1.4, -5.0, 0.0), Vec3::new(1.6, 5.0, 0.0), Vec3::new(-20.0, 0.0, 0.0)],
        &[[0, 1, 2]],
    );
    let exact = |x: u32, y: u32| {
        let (x0, y_top) = (-1.0 + x as f64 / 32.0, 1.0 - y as f64 / 32.0);
        let steps = 2000;
        (0..steps)
            .map(|k| {
                let wy = y_top - (k as f64 + 0.5) / steps as f64 / 32.0;
                ((0.1 + 0.3 * wy - x0) * 32.0).clamp(0.0, 1.0)
            })
            .sum::<f64>()
            / steps as f64
    };
    let mut errors = Vec::new();
    for n in [1u32, 2, 4, 8, 16] {
        let mut e = engine_from_ron(&format!(
            r#"Scene(
                materials: {{ "glow": Emissive(radiance: 1, two_sided: true) }},
                entities: [
                    (name: "cam", transform: Trs(translation: (0, 0, 5)),
                     camera: (projection: Orthographic(height: 2, near: 0.1, far: 10), width: 64, height: 64, msaa: {n})),
                    (name: "edge", mesh: File("{}"), material: "glow"),
                ],
            )"#,
            path.display()
        ))
        .unwrap();
        let film = render(&mut e);
        let mut error = 0.0;
        let mut fractional = 0;
        for y in 0..64 {
            for x in 0..64 {
                let v = film.get(x, y).x;
                let k = v * n as f32;
                assert!((k - k.round()).abs() < 1e-4, "msaa {n}: pixel ({x}, {y}) = {v} is not k/{n}");
                if v > 0.0 && v < 1.0 {
                    fractional += 1;
                }
                error += (v as f64 - exact(x, y)).abs();
            }
        }
        assert_eq!(fractional > 0, n > 1, "msaa {n}: edge pixels are partially covered");
        errors.push(error);
    }
    assert!(errors[0] > errors[2] && errors[2] > errors[4], "coverage error falls with samples: {errors:?}");
}

#[test]
fn back_faces_are_culled_unless_two_sided() {
    for two_sided in [false, true] {
        let mut e = engine_from_ron(&format!(
            r#"Scene(
                materials: {{ "m": Diffuse(albedo: 0.8, two_sided: {two_sided}) }},
                entities: [
                    (name: "cam", transform: LookAt(eye: (0, 0, -3), target: (0, 0, 0)),
                     camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 10), width: 16, height: 16)),
                    // Front normal +z, seen from −z: its back.
                    (name: "quad", mesh: Quad, material: "m"),
                    (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (0, 0, 1)), light: Directional(irradiance: 1)),
                ],
            )"#
        ))
        .unwrap();
        let report = e.run_frame();
        let camera = e.cameras()[0];
        let film = e.frame(camera).unwrap();
        let centre = film.get(8, 8);
        if two_sided {
            // Lit from the viewer's side: the flipped normal faces the light.
            assert!((centre.x - 0.8 / std::f32::consts::PI).abs() < 1e-5, "{centre}");
        } else {
            assert_eq!(centre, Vec3::ZERO);
            assert_eq!(report.pass(PassId::Raster).unwrap().counts["triangles_backface_culled"], 2);
        }
    }
}

/// MSAA coverage against the exact count: each pixel of a constant-radiance triangle resolves to
/// (standard sample positions inside it) / N, the count done here in exact integer arithmetic from
/// the D3D / Vulkan rules (samples at the standard positions; inside when every edge function is
/// positive, or zero on a top edge — horizontal, the triangle below it — or a left edge), not
/// with the rasterizer's kernels. Vertices lie on the 1/16-pixel grid, so edges run exactly
/// through sample positions and the fill rule decides many of them; the projection maps world
/// units to pixels exactly (powers of two), so snapping adds no rounding.
#[test]
fn msaa_coverage_equals_the_exact_count_of_standard_sample_positions() {
    use candela_engine::material::{Material, ShadingFrequency, Surface};
    use candela_engine::mesh::Mesh;
    use candela_engine::sampling::{hash_key, unit_float};
    use candela_systems::raster::cpu::rasterize;
    use candela_systems::raster::{Draw, Eye, Lighting, View};
    use glam::{Mat4, Vec3, Vec4};

    const SIZE: u32 = 32;
    // Standard sample positions in 1/16 pixel from the centre, +y down (Vulkan §25.3 table),
    // typed from the specification here rather than read from `rasterize::msaa`: the oracle
    // must not share the table it checks.
    let patterns: [(u32, &[(i64, i64)]); 5] = [
        (1, &[(0, 0)]),
        (2, &[(4, 4), (-4, -4)]),
        (4, &[(-2, -6), (6, -2), (-6, 2), (2, 6)]),
        (8, &[(1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)]),
        (
            16,
            &[
                (1, 1),
                (-1, -3),
                (-3, 2),
                (4, -1),
                (-5, -2),
                (2, 5),
                (5, 3),
                (3, -5),
                (-2, 6),
                (0, -7),
                (-4, -6),
                (-6, 4),
                (-8, 0),
                (7, -4),
                (6, 7),
                (-7, -8),
            ],
        ),
    ];
    // World (x, y) in pixels, y down → clip space; z constant, in the reversed-Z range.
    let clip_from_world = Mat4::from_cols(
        Vec4::new(2.0 / SIZE as f32, 0.0, 0.0, 0.0),
        Vec4::new(0.0, -2.0 / SIZE as f32, 0.0, 0.0),
        Vec4::new(0.0, 0.0, 0.0, 0.0),
        Vec4::new(-1.0, 1.0, 0.5, 1.0),
    );
    let mut emitter = Material::reflective(Surface::Black, true, ShadingFrequency::Flat);
    emitter.emission = Vec3::ONE;
    // 1/16-pixel units.
    let inside = |v: [[i64; 2]; 3], p: [i64; 2]| {
        let cross =
            |a: [i64; 2], b: [i64; 2], c: [i64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        let v = if cross(v[0], v[1], v[2]) < 0 { [v[0], v[2], v[1]] } else { v };
        (0..3).all(|i| {
            let (a, b) = (v[i], v[(i + 1) % 3]);
            let e = cross(a, b, p);
            let top = a[1] == b[1] && b[0] > a[0];
            let left = b[1] < a[1];
            e > 0 || (e == 0 && (top || left))
        })
    };
    for t in 0..40u64 {
        let coord = |d: u64| (unit_float(hash_key(5, t, 0, d)) * (SIZE * 16) as f32) as i64;
        let v = [[coord(0), coord(1)], [coord(2), coord(3)], [coord(4), coord(5)]];
        let area = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[1][1] - v[0][1]) * (v[2][0] - v[0][0]);
        if area == 0 {
            continue;
        }
        let positions = v.map(|p| Vec3::new(p[0] as f32 / 16.0, p[1] as f32 / 16.0, 0.0)).to_vec();
        let mesh = Mesh::new(positions, None, None, vec![[0, 1, 2]]).unwrap();
        for (n, offsets) in patterns {
            let view = View {
                clip_from_world,
                width: SIZE,
                height: SIZE,
                msaa: n,
                eye: Eye::Direction(Vec3::Z),
                motion: None,
            };
            let draw = Draw {
                mesh: &mesh,
                material: 0,
                world_from_local: Mat4::IDENTITY,
                prev_world_from_local: Mat4::IDENTITY,
            };
            let film = rasterize(&view, &[draw], &[emitter], &Default::default(), &Lighting::default()).film;
            for y in 0..SIZE {
                for x in 0..SIZE {
                    let centre = [x as i64 * 16 + 8, y as i64 * 16 + 8];
                    let count = offsets.iter().filter(|o| inside(v, [centre[0] + o.0, centre[1] + o.1])).count();
                    // The resolve averages N samples of radiance 1: exact in f32 for N ≤ 16.
                    let expected = count as f32 / n as f32;
                    assert_eq!(film.get(x, y).x, expected, "triangle {t} {v:?}, msaa {n}, pixel ({x}, {y})");
                }
            }
        }
    }
}
