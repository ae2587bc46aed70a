//! Malformed and invalid scenes: one clear error naming the file and either the line and
//! column or the entity (or material) and field — never a panic, never a half-spawned world.

use candela_engine::frame::PassId;
use candela_tests::repo_root;

/// (file under tests/scenes/bad, fragments the message must contain)
const CASES: &[(&str, &[&str])] = &[
    ("syntax_error.ron", &["syntax_error.ron:3:55:", "Expected comma"]),
    ("unknown_field.ron", &["unknown_field.ron:3:26:", "`colour`", "expected one of `name`, `parent`, `transform`"]),
    (
        "unknown_mesh_kind.ron",
        &["unknown_mesh_kind.ron:4:31:", "`Torus`", "`Quad`, `Cube`, `Sphere`, `Icosphere`, or `File`"],
    ),
    ("missing_required_field.ron", &["missing_required_field.ron:5:", "missing field named `width` in `Camera`"]),
    ("wrong_type.ron", &["wrong_type.ron:5:92:", "Expected integer"]),
    ("nan_intensity.ron", &["entity 'lamp', field `light.intensity`", "finite", "NaN"]),
    ("infinite_translation.ron", &["entity 'far_away', field `transform.translation`", "finite", "inf"]),
    ("negative_radius.ron", &["entity 'ball', field `mesh.radius`", "greater than 0"]),
    ("zero_scale.ron", &["entity 'flat_lamp', field `transform.scale`", "cannot have a zero scale"]),
    ("zero_resolution.ron", &["entity 'camera', field `camera.width`", "between 1 and 16384"]),
    ("fov_out_of_range.ron", &["entity 'camera', field `camera.projection.fov`", "(0°, 180°)", "180°"]),
    ("far_before_near.ron", &["entity 'camera', field `camera.projection.far`", "greater than near"]),
    ("bad_msaa.ron", &["entity 'camera', field `camera.msaa`", "1, 2, 4, 8 or 16"]),
    ("missing_mesh_file.ron", &["entity 'statue', field `mesh`", "does_not_exist.ply", "not found"]),
    ("corrupt_mesh_file.ron", &["entity 'statue', field `mesh`", "corrupt.ply", "vertex 7"]),
    ("unknown_material.ron", &["entity 'box', field `material`", "'chrome'", "known: 'red', 'white'"]),
    ("mesh_without_material.ron", &["entity 'box', field `material`", "required"]),
    ("hierarchy_cycle.ron", &["entity 'a', field `parent`", "cycle"]),
    ("unknown_parent.ron", &["entity 'child', field `parent`", "'nobody'"]),
    ("duplicate_name.ron", &["entity 'twin', field `name`", "unique"]),
    ("sheared_matrix.ron", &["entity 'skewed', field `transform`", "shear"]),
    ("spot_cone_inverted.ron", &["entity 'spot', field `light.inner_angle`", "outer_angle"]),
    ("negative_albedo.ron", &["material 'weird', field `albedo`", "negative"]),
    ("degenerate_look_at.ron", &["entity 'camera', field `transform`", "eye ≠ target"]),
    ("shadow_settings_without_shadows.ron", &["entity 'lamp', field `light.shadow`", "`shadows` is false"]),
    ("shadow_resolution_out_of_range.ron", &["entity 'lamp', field `light.shadow.resolution`", "256…8192", "100"]),
    ("pcss_without_light_size.ron", &["entity 'spot', field `light.shadow.filter.light_size`", "required"]),
    ("cascades_on_a_point_light.ron", &["entity 'lamp', field `light.shadow`", "directional lights only"]),
    ("too_many_cascades.ron", &["entity 'sun', field `light.shadow.cascades`", "1…4", "6"]),
    ("area_light_without_emitter.ron", &["entity 'panel', field `light`", "emissive material"]),
    ("unknown_shadow_filter.ron", &["unknown_shadow_filter.ron:2:", "`Vsm`", "`Hard`, `Pcf`, or `Pcss`"]),
    ("missing_texture_file.ron", &["material 'board', field `albedo`", "does_not_exist.png"]),
    ("corrupt_texture_file.ron", &["material 'board', field `base_color`", "corrupt.jpg"]),
    ("texture_uv_set_1.ron", &["entity 'floor', field `material`", "'board'", "`albedo`", "uv set 1", "one uv set"]),
    ("texture_channel_on_a_colour.ron", &["material 'board', field `albedo`", "`channel` is for scalar"]),
    ("scalar_texture_factor_rgb.ron", &["material 'metal', field `roughness`", "one number"]),
    ("normal_and_bump_map.ron", &["material 'wall', field `bump`", "a normal map or a bump map, not both"]),
    ("cutout_on_an_emitter.ron", &["material 'screen', field `surface`", "cannot have a cut-out"]),
    ("cutoff_out_of_range.ron", &["material 'leaf', field `cutout.cutoff`", "[0, 1]", "1.5"]),
    ("solid_normal_map.ron", &["material 'wall', field `normal`", "not a normal, bump or emission map"]),
    ("solid_with_a_transform.ron", &["material 'marble', field `albedo`", "object-space point", "`transform`"]),
    ("texture_file_and_solid.ron", &["material 'board', field `albedo`", "`file` or `solid`, not both"]),
    ("unknown_texture_filter.ron", &["unknown_texture_filter.ron:2:", "`Box`", "`Nearest`"]),
    ("environment_radiance_and_map.ron", &["entity 'sky', field `light`", "one of `radiance`, `map` and `cube`"]),
    ("cube_map_missing_face.ron", &["entity 'sky', field `light.cube.nz`", "does_not_exist.exr", "does not exist"]),
    ("cube_map_faces_differ.ron", &["entity 'sky', field `light.cube`", "face ny: 128² texels, not face px's 256²"]),
    ("missing_environment_map.ron", &["entity 'sky', field `light.map`", "does_not_exist.exr", "does not exist"]),
    ("corrupt_environment_map.ron", &["entity 'sky', field `light.map`", "corrupt.jpg"]),
    ("two_environments_with_a_map.ron", &["entity 'studio', field `light`", "'sky' is an environment already"]),
    ("environment_intensity_without_map.ron", &["entity 'sky', field `light`", "apply to an environment map only"]),
    ("negative_environment_intensity.ron", &["entity 'sky', field `light.intensity`", "at least 0", "-1"]),
    (
        "image_based_resolution_too_small.ron",
        &["entity 'sky', field `light.image_based.resolution`", "8 is outside 16…4096"],
    ),
];

#[test]
fn every_bad_scene_gets_its_own_clear_message() {
    let dir = repo_root().join("tests/scenes/bad");
    let mut seen = 0;
    for (file, fragments) in CASES {
        let path = dir.join(file);
        let result = std::panic::catch_unwind(|| candela_systems::engine_for_scene_file(&path).map(|_| ()));
        let error = match result {
            Err(_) => panic!("{file}: loading panicked"),
            Ok(Ok(())) => panic!("{file}: loaded although it is invalid"),
            Ok(Err(e)) => e.to_string(),
        };
        assert!(error.starts_with(&path.display().to_string()), "{file}: the message names the file: {error}");
        for fragment in *fragments {
            assert!(error.contains(fragment), "{file}: expected «{fragment}» in «{error}»");
        }
        seen += 1;
    }
    // Every file in the folder is covered by a case.
    let files = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "ron"))
        .count();
    assert_eq!(seen, files, "each bad scene has an expectation");
}

#[test]
fn a_failed_load_leaves_the_world_as_it_was() {
    let mut engine = candela_tests::engine(&candela_tests::scene("cornell_box.ron"));
    let before = engine.world().entities().len();
    let bad = repo_root().join("tests/scenes/bad/corrupt_mesh_file.ron");
    assert!(engine.load_scene_file(&bad).is_err());
    assert_eq!(engine.world().entities().len(), before, "nothing was spawned");
    // The engine still renders what it had.
    let report = engine.run_frame();
    assert!(report.pass(PassId::Raster).unwrap().ran);
}

#[test]
fn a_missing_scene_file_is_an_io_error_naming_it() {
    let path = repo_root().join("scenes/no_such_scene.ron");
    let error = candela_systems::engine_for_scene_file(&path).unwrap_err().to_string();
    assert!(error.contains("no_such_scene.ron") && error.contains("cannot read"), "{error}");
}

#[test]
fn a_scene_names_its_backend_and_a_wrong_one_is_an_error_at_its_line() {
    use candela_engine::backend::BackendChoice;
    use candela_engine::scene::SceneSettings;
    let scene = |backend: &str| {
        format!(
            "Scene(\n    settings: (backend: {backend}),\n    entities: [(name: \"c\", camera: (projection: Perspective(fov: Vertical(40), near: 0.1, far: 10), width: 8, height: 8))],\n)"
        )
    };
    let e = candela_tests::engine_from_ron(&scene("Wgpu")).expect("loads");
    assert_eq!(e.world().resource::<SceneSettings>().backend, BackendChoice::Wgpu);
    let e = candela_tests::engine_from_ron(&scene("Auto")).expect("loads");
    assert_eq!(e.world().resource::<SceneSettings>().backend, BackendChoice::Auto);
    let error = candela_tests::engine_from_ron(&scene("Vulkan")).expect_err("no such backend").to_string();
    assert!(error.contains("scene.ron:2:") && error.contains("Vulkan"), "{error}");
}
