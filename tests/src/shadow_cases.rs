//! The shadow maps' failure modes as test bodies, run on the CPU by `tests/shadow.rs` and on
//! every GPU adapter by `tests/gpu.rs`: acne at grazing incidence in every cascade,
//! peter-panning at a contact line, cascade coverage of the view frustum, cracks along cube-map
//! edges. `on` puts each engine on the backend under test before its first frame, and every
//! frame checks that the shadow and raster passes ran there; `depth` renders one map's depth
//! (`shadow::render_depth` or the GPU's).

use std::f32::consts::FRAC_PI_2;

use candela_engine::Engine;
use candela_engine::components::{Camera, RenderOrigin, ShadowBias, ShadowFilter};
use candela_engine::frame::PassId;
use candela_engine::math::Aabb;
use candela_engine::mesh;
use candela_engine::shadow::{DepthMap, LightShadow, MapLayout, ShadowMaps, ShadowView};
use candela_systems::shadow::Caster;
use candela_systems::shadow::fit::{CameraFrustum, cube_views};
use glam::{Mat4, Vec2, Vec3};

use crate::{On, frame_on, luminance};

/// One frame on `on`, whose raster pass (and shadow pass, where a light casts shadows) ran
/// there; the first camera's film.
fn frame(on: &On, e: &mut Engine, shadows: bool) -> candela_engine::image::Film {
    let passes: &[PassId] = if shadows { &[PassId::Shadow, PassId::Raster] } else { &[PassId::Raster] };
    frame_on(e, on.backend(), passes);
    let camera = e.cameras()[0];
    e.frame(camera).expect("the camera has a film").clone()
}

/// Renders one shadow map's depth.
pub type DepthRenderer<'a> = &'a mut dyn FnMut(ShadowView, &[Caster]) -> DepthMap;

/// A light's shadow maps as these tests probe them: at world points (the scenes sit near the
/// world's origin), carried into the render space the maps live in (`RenderOrigin`).
#[allow(missing_debug_implementations)] // LightShadow's maps would fill the output.
pub struct WorldShadow {
    shadow: std::sync::Arc<LightShadow>,
    origin: RenderOrigin,
}

impl std::ops::Deref for WorldShadow {
    type Target = LightShadow;
    fn deref(&self) -> &LightShadow {
        &self.shadow
    }
}

impl WorldShadow {
    pub fn render(&self, world: Vec3) -> Vec3 {
        self.origin.point(world.as_dvec3())
    }
    pub fn visibility(&self, world: Vec3, normal: Vec3) -> f32 {
        self.shadow.visibility(self.render(world), normal)
    }
    pub fn home_map(&self, world: Vec3) -> Option<&candela_engine::shadow::DepthMap> {
        self.shadow.home_map(self.render(world))
    }
}

/// The shadow maps of the first light named `light` as the first camera sees them.
pub fn shadow_of(e: &mut candela_engine::Engine, light: &str) -> WorldShadow {
    let light = e.entity_by_name(light).expect("light");
    let camera = e.cameras()[0];
    let shadow = e.world().resource::<ShadowMaps>().get(light, camera).expect("the light has shadow maps");
    WorldShadow { shadow, origin: *e.world().resource::<RenderOrigin>() }
}

pub const FLOOR_AND_CAMERA: &str = r#"
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 50), mesh: Quad, material: "white"),
"#;

pub fn a_plane_at_80_degrees_incidence_has_no_acne_in_any_cascade(on: &On) {
    // The sun 10° above the horizon over a 100 m floor; the camera looks along the floor so all
    // four cascades cover part of the image. A pixel is falsely shadowed if it is darker than the
    // same pixel with shadows off.
    let scene = |shadows: bool| {
        format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: (0, 1.5, 0), target: (3, 0.2, -20)),
         camera: (projection: Perspective(fov: Vertical(50), near: 0.1, far: 100), width: 320, height: 240)),
        {FLOOR_AND_CAMERA}
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: ({x}, {y}, -0.3)),
         light: Directional(irradiance: 3, shadows: {shadows} {settings})),
    ])"#,
            x = -(80f32.to_radians().sin()),
            y = -(80f32.to_radians().cos()),
            settings = if shadows { ", shadow: (max_distance: 40)" } else { "" },
        )
    };
    let reference = frame(on, &mut on.engine(&scene(false)), false);
    let mut e = on.engine(&scene(true));
    let shadowed = frame(on, &mut e, true);
    let shadow = shadow_of(&mut e, "sun");
    let MapLayout::Cascades { splits, .. } = &shadow.layout else { panic!("cascades") };
    assert_eq!(splits.len(), 5);

    // Each pixel's depth along the view axis, where its centre ray meets the floor (y = 0).
    let camera_entity = e.cameras()[0];
    let camera = e.world().get::<Camera>(camera_entity).unwrap().clone();
    // In world coordinates: the floor is the plane y = 0 there.
    let frustum = CameraFrustum::new(&camera, &crate::world_from_view(&e, camera_entity));
    let (mut visible, mut false_shadow) = ([0u32; 4], [0u32; 4]);
    for y in 0..240 {
        for x in 0..320 {
            let across = Vec2::new((x as f32 + 0.5) / 160.0 - 1.0, 1.0 - (y as f32 + 0.5) / 120.0);
            let at_one = frustum.point(1.0, across) - frustum.eye;
            if at_one.y >= 0.0 {
                continue; // Sky.
            }
            let depth = -frustum.eye.y / at_one.y;
            let Some(cascade) = (0..4).find(|&i| depth >= splits[i] && depth < splits[i + 1]) else { continue };
            let (a, b) = (luminance(reference.get(x, y)), luminance(shadowed.get(x, y)));
            visible[cascade] += 1;
            if b < a * (1.0 - 1e-3) {
                false_shadow[cascade] += 1;
            }
        }
    }
    for c in 0..4 {
        assert!(visible[c] >= 200, "cascade {c} covers only {} pixels", visible[c]);
        let fraction = false_shadow[c] as f32 / visible[c] as f32;
        assert!(fraction < 1e-3, "cascade {c}: {:.3}% of {} pixels in false shadow", 100.0 * fraction, visible[c]);
    }
}

pub fn a_box_on_a_plane_casts_a_shadow_from_its_contact_line(on: &On) {
    for filter in ["Hard", "Pcf()"] {
        let mut e = on.engine(&format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: (-3, 3, 4), target: (0, 0, 0)),
         camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 50), width: 64, height: 64)),
        {FLOOR_AND_CAMERA}
        (name: "box", transform: Trs(translation: (0, 0.5, 0), scale: 0.5), mesh: Cube, material: "white"),
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (-1, -1, 0)),
         light: Directional(irradiance: 3, shadows: true, shadow: (filter: {filter}))),
    ])"#
        ));
        frame(on, &mut e, true);
        let shadow = shadow_of(&mut e, "sun");
        // The box's −x face meets the floor at x = −0.5; its shadow covers x ∈ (−1.5, −0.5).
        let contact = Vec3::new(-0.5, 0.0, 0.1);
        let texel = shadow.home_map(contact).unwrap().view.texel_world(1.0);
        let start = (0..=40)
            .map(|k| k as f32 * 0.05 * texel)
            .find(|&s| shadow.visibility(contact - Vec3::X * s, Vec3::Y) < 0.5)
            .expect("the shadow starts within 2 texels");
        assert!(start <= texel, "{filter}: shadow starts {:.2} texels from the contact line", start / texel);
        // And it is a shadow all the way across, to near its far end.
        for k in 1..9 {
            let p = contact - Vec3::X * (0.1 * k as f32);
            assert_eq!(shadow.visibility(p, Vec3::Y), 0.0, "{filter}: {p} is in the box's shadow");
        }
        assert_eq!(shadow.visibility(Vec3::new(1.0, 0.0, 0.0), Vec3::Y), 1.0, "{filter}: the lit side is lit");
    }
}

pub fn cascades_cover_the_view_frustum_up_to_the_shadow_distance(on: &On) {
    for (count, lambda) in [(1, 0.5), (3, 0.0), (4, 0.75), (4, 1.0)] {
        let mut e = on.engine(&format!(
            r#"Scene(materials: {{"white": Diffuse(albedo: 0.8)}}, entities: [
        (name: "camera", transform: LookAt(eye: (2, 4, 9), target: (0, 0, -10)),
         camera: (projection: Perspective(fov: Horizontal(70), near: 0.2, far: 80), width: 160, height: 90)),
        {FLOOR_AND_CAMERA}
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (-0.3, -1, -0.5)),
         light: Directional(irradiance: 3, shadows: true, shadow: (cascades: {count}, split_lambda: {lambda}, max_distance: 60))),
    ])"#
        ));
        frame(on, &mut e, true);
        let shadow = shadow_of(&mut e, "sun");
        let MapLayout::Cascades { splits, maps, .. } = &shadow.layout else { panic!("cascades") };
        let camera_entity = e.cameras()[0];
        let camera = e.world().get::<Camera>(camera_entity).unwrap().clone();
        // In render space, where the cascades are.
        let frustum = CameraFrustum::new(&camera, &crate::render_from_view(&e, camera_entity));
        assert!((splits[0] - 0.2).abs() < 1e-6 && (splits[count] - 60.0).abs() < 1e-3);
        for k in 0..=200 {
            let depth = 0.2 + (60.0 - 0.2) * (k as f32 / 200.0).powi(2) * 0.99999;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0), (0.0, 0.0), (0.3, -0.9)] {
                let p = frustum.point(depth, Vec2::new(a, b));
                let i = (0..count).find(|&i| depth < splits[i + 1]).unwrap();
                let view = &maps[i].as_ref().expect("the floor is in every cascade").view;
                let (xy, _) = view.project(view.view_from_world.transform_point3(p)).unwrap();
                assert!(xy.abs().max_element() <= 1.0, "{count} cascades, λ {lambda}: {p} outside cascade {i}: {xy}");
            }
        }
    }
}

/// Directions that graze cube-map edges and corners, and a Fibonacci sphere.
fn probe_directions() -> Vec<Vec3> {
    let mut d = Vec::new();
    for a in [-1.0f32, 1.0] {
        for b in [-1.0f32, 1.0] {
            for c in [-1.0f32, 0.0, 1.0] {
                d.extend([Vec3::new(a, b, c), Vec3::new(c, a, b), Vec3::new(b, c, a)]);
                // Just to either side of an edge.
                d.extend([Vec3::new(a, b * (1.0 - 1e-4), c * 0.5), Vec3::new(a * (1.0 - 1e-4), b, c * 0.5)]);
            }
        }
    }
    let n = 20_000;
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    d.extend((0..n).map(|k| {
        let z = 1.0 - 2.0 * (k as f32 + 0.5) / n as f32;
        let r = (1.0 - z * z).sqrt();
        let (s, c) = (k as f32 * golden).sin_cos();
        Vec3::new(r * c, r * s, z)
    }));
    d.into_iter().map(Vec3::normalize).collect()
}

fn cube_shadow(casters: &[Caster], filter: ShadowFilter, depth: DepthRenderer) -> LightShadow {
    let bounds = Aabb { min: Vec3::splat(-3.0), max: Vec3::splat(3.0) };
    let faces = cube_views(Vec3::ZERO, &bounds, 256).map(|view| {
        let map = depth(view, casters);
        map.nearest().is_finite().then_some(map)
    });
    let layout = MapLayout::Cube { position: Vec3::ZERO, faces: Box::new(faces) };
    LightShadow::new(layout, filter, ShadowBias::default(), 0.2)
}

pub fn point_light_cube_maps_have_no_cracks_along_cube_edges(depth: DepthRenderer) {
    let filters = [
        ShadowFilter::Hard,
        ShadowFilter::Pcf { taps: 16, radius: 3.0 },
        ShadowFilter::Pcss { light_size: Some(0.05), taps: 16 },
    ];
    // A light inside a closed, tilted box: everything outside is in shadow, in every direction,
    // and filter taps that cross from face to face find the box in the next face too.
    let cube = mesh::cube();
    let tilted = Mat4::from_rotation_y(0.5) * Mat4::from_rotation_x(0.35) * Mat4::from_scale(Vec3::splat(0.4));
    let closed = [Caster { mesh: &cube, mesh_id: 0, world_from_local: tilted, cutout: None }];
    // A floor below an unenclosed light: every floor point is lit, across the five faces the
    // floor spans.
    let quad = mesh::quad();
    let floor_matrix =
        Mat4::from_translation(Vec3::NEG_Y) * Mat4::from_rotation_x(-FRAC_PI_2) * Mat4::from_scale(Vec3::splat(3.0));
    let floor = [Caster { mesh: &quad, mesh_id: 1, world_from_local: floor_matrix, cutout: None }];
    for filter in filters {
        let inside = cube_shadow(&closed, filter, depth);
        let open = cube_shadow(&floor, filter, depth);
        for d in probe_directions() {
            let p = d * 2.0;
            assert_eq!(inside.visibility(p, -d), 0.0, "{filter:?}: light leaks towards {d}");
            if d.y < -0.35 {
                let on_floor = d * (-1.0 / d.y);
                if on_floor.x.abs() < 2.9 && on_floor.z.abs() < 2.9 {
                    assert_eq!(open.visibility(on_floor, Vec3::Y), 1.0, "{filter:?}: false shadow at {on_floor}");
                }
            }
        }
    }
}
