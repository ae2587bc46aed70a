//! glTF import on the CPU: the shared bodies (`candela_tests::gltf`), what the sample models'
//! READMEs promise about their structure, and bad files, each refused with an error naming the
//! file and the element at fault, never a panic.

use std::path::PathBuf;

use candela_engine::assets::Assets;
use candela_engine::components::{Camera, Mesh3d, Projection};
use candela_engine::gltf::import_gltf;
use candela_engine::material::Material;
use candela_engine::mesh::Mesh;
use candela_engine::texture::UvSet;
use candela_tests::gltf::model;
use candela_tests::gltf_files::{Bin, broken_files, glb_bytes, quad, write_gltf};
use candela_tests::gltf_validator::{assert_valid, validate};
use candela_tests::{On, engine, temp_dir};
use serde_json::{Value, json};

#[test]
fn every_sample_model_renders_raster_and_traced() {
    candela_tests::gltf::every_sample_model_renders_raster_and_traced(&On::Cpu);
}

#[test]
fn box_textured_shows_the_texels_at_known_uvs() {
    candela_tests::gltf::box_textured_shows_the_texels_at_known_uvs(&On::Cpu);
}

#[test]
fn a_point_light_of_i_candela_gives_i_over_d_squared() {
    candela_tests::gltf::a_point_light_of_i_candela_gives_i_over_d_squared(&On::Cpu);
}

#[test]
fn box_textured_rasters_as_it_traces() {
    candela_tests::gltf::box_textured_rasters_as_it_traces(&On::Cpu);
}

#[test]
fn the_shadow_scenes_light_and_shadow_their_ground() {
    candela_tests::gltf::the_shadow_scenes_light_and_shadow_their_ground(&On::Cpu);
}

#[test]
fn blended_surfaces_composite_over_what_is_behind() {
    candela_tests::gltf::blended_surfaces_composite_over_what_is_behind(&On::Cpu);
}

/// Cameras.gltf has a perspective and an orthographic camera; both become cameras, in node
/// order, and no framing camera is added.
#[test]
fn cameras_gives_two_cameras() {
    let Some(path) = model("cameras_gives_two_cameras", "Cameras/glTF/Cameras.gltf") else { return };
    let mut e = engine(&path);
    let cameras: Vec<Projection> =
        e.cameras().iter().map(|&c| e.world().get::<Camera>(c).unwrap().projection).collect();
    assert!(matches!(cameras[..], [Projection::Perspective { .. }, Projection::Orthographic { .. }]), "{cameras:?}");
}

/// CesiumMilkTruck's two wheel nodes draw one mesh: one asset, two entities pointing at it.
#[test]
fn the_milk_truck_instances_its_wheels() {
    let Some(path) = model("the_milk_truck_instances_its_wheels", "CesiumMilkTruck/glTF/CesiumMilkTruck.gltf") else {
        return;
    };
    let mut e = engine(&path);
    let world = e.world_mut();
    let handles: Vec<_> = world.query::<&Mesh3d>().iter(world).map(|m| m.0).collect();
    // The truck's mesh has three primitives (three entities), the wheels' one (two entities).
    assert_eq!(handles.len(), 5, "{handles:?}");
    assert_eq!(world.resource::<Assets<Mesh>>().len(), 4, "one asset per primitive of each mesh");
    let shared = handles.iter().filter(|h| handles.iter().filter(|g| g == h).count() == 2).count();
    assert_eq!(shared, 2, "the two wheel entities share one mesh asset");
}

/// MultiUVTest's emissive texture reads TEXCOORD_1: the material reads uv set 1, and the mesh
/// has a second set that differs from the first.
#[test]
fn multi_uv_test_reads_its_second_uv_set() {
    let Some(path) = model("multi_uv_test_reads_its_second_uv_set", "MultiUVTest/glTF/MultiUVTest.gltf") else {
        return;
    };
    let e = engine(&path);
    let materials = e.world().resource::<Assets<Material>>();
    let reads_uv1 = materials.iter().any(|(_, m)| m.textures.slots().iter().flatten().any(|t| t.uv_set == UvSet::Uv1));
    assert!(reads_uv1, "no texture reads uv set 1");
    let meshes = e.world().resource::<Assets<Mesh>>();
    let (_, mesh) = meshes.iter().next().unwrap();
    assert!(
        mesh.uvs1().is_some_and(|uv1| uv1 != mesh.uvs()),
        "the mesh's second uv set is missing or equal to the first"
    );
}

/// AlphaBlendModeTest's three modes: its opaque materials neither cut nor blend, its masks cut
/// at their cutoffs (0.25, 0.75, and 0.5 by default), its blended one blends; the import report
/// counts what the file has and skips nothing.
#[test]
fn alpha_blend_mode_test_reads_its_three_modes() {
    let Some(path) = model("alpha_blend_mode_test", "AlphaBlendModeTest/glTF/AlphaBlendModeTest.gltf") else { return };
    let import = import_gltf(&path, None).unwrap();
    let r = &import.report;
    assert!(r.nodes > 0 && r.meshes > 0 && r.materials == 6 && r.textures > 0 && r.skipped.is_empty(), "{r}");
    let cutout = |name: &str| {
        let m =
            import.materials.iter().find(|m| m.name.contains(&format!("'{name}'"))).unwrap_or_else(|| panic!("{name}"));
        m.material.cutout.map(|c| (c.cutoff, c.blend))
    };
    assert_eq!(cutout("MatOpaque"), None);
    assert_eq!(cutout("MatBed"), None);
    assert_eq!(cutout("MatCutoff25"), Some((0.25, false)));
    assert_eq!(cutout("MatCutoff75"), Some((0.75, false)));
    assert_eq!(cutout("MatCutoffDefault"), Some((0.5, false)));
    assert_eq!(cutout("MatBlend"), Some((0.5, true)));
}

/// Writes the quad document as `name.gltf` after `change`, and imports it.
fn import_changed(name: &str, change: impl FnOnce(&mut Value, &mut Bin)) -> Result<PathBuf, String> {
    let dir = temp_dir("gltf-bad");
    let (mut doc, mut bin) = quad();
    change(&mut doc, &mut bin);
    let path = write_gltf(&dir, name, doc, &bin);
    import_gltf(&path, None).map(|_| path).map_err(|e| e.to_string())
}

fn refused(name: &str, change: impl FnOnce(&mut Value, &mut Bin), expected: &[&str]) {
    let message = import_changed(name, change).expect_err(name);
    assert!(message.contains(&format!("{name}.gltf")), "{name}: the message names no file: {message}");
    for part in expected {
        assert!(message.contains(part), "{name}: {message:?} does not say {part:?}");
    }
}

#[test]
fn the_quad_itself_imports() {
    import_changed("quad", |_, _| {}).unwrap();
}

/// The Khronos validator's classes of broken file (`gltf_files::broken_files`), each refused
/// naming the element.
#[test]
fn every_bad_file_gets_an_error_naming_its_element() {
    for b in broken_files() {
        refused(b.name, b.change, b.ours);
    }
}

/// The Khronos validator as the oracle of what is valid: it finds no error in the quad (as
/// `.gltf` and as `.glb`) or in any sample model, and in each broken file the error of its
/// class — but for the file requiring an extension Candela lacks, which is valid glTF.
#[test]
fn the_khronos_validator_agrees_on_every_file() {
    let test = "the_khronos_validator_agrees_on_every_file";
    let dir = temp_dir("gltf-validator");
    let (doc, bin) = quad();
    let glb = dir.join("quad.glb");
    std::fs::write(&glb, glb_bytes(doc.clone(), &bin)).unwrap();
    let mut files = vec![write_gltf(&dir, "quad", doc, &bin), glb];
    let broken = broken_files();
    for b in &broken {
        let (mut doc, mut bin) = quad();
        (b.change)(&mut doc, &mut bin);
        files.push(write_gltf(&dir, b.name, doc, &bin));
    }
    let Some(verdicts) = validate(test, &files) else { return };
    for v in &verdicts[..2] {
        assert_eq!(v.errors, 0, "{}: {:?}", v.file.display(), v.codes);
    }
    for (b, v) in broken.iter().zip(&verdicts[2..]) {
        println!("{}: the validator says {:?}", b.name, v.codes);
        match b.validator {
            Some(code) => {
                assert!(v.codes.iter().any(|c| c == code), "{}: the validator says {:?}, not {code}", b.name, v.codes)
            }
            None => assert_eq!(v.errors, 0, "{}: {:?}", b.name, v.codes),
        }
    }
    if let Some(models) = candela_tests::gltf::sample_models(test) {
        assert_valid(test, &models);
    }
}

/// A buffer whose file is gone is refused naming the buffer and the file.
#[test]
fn a_missing_buffer_file_is_refused() {
    let dir = temp_dir("gltf-missing-bin");
    let (doc, bin) = quad();
    let path = write_gltf(&dir, "lonely", doc, &bin);
    std::fs::remove_file(dir.join("lonely.bin")).unwrap();
    let message = import_gltf(&path, None).unwrap_err().to_string();
    assert!(message.contains("lonely.gltf: buffer 0: cannot read") && message.contains("lonely.bin"), "{message}");
}

/// A material reading TEXCOORD_1 on a mesh with one uv set is refused naming both.
#[test]
fn a_texture_on_a_uv_set_the_mesh_lacks_is_refused() {
    let dir = temp_dir("gltf-uv1");
    let (mut doc, bin) = quad();
    let png = dir.join("grey.png");
    candela_engine::image::write_rgb8_png(&[128, 128, 128], 1, 1, &png).unwrap();
    doc["images"] = json!([{ "uri": "grey.png" }]);
    doc["textures"] = json!([{ "source": 0 }]);
    doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0, "texCoord": 1 });
    let path = write_gltf(&dir, "uv1", doc, &bin);
    let message = import_gltf(&path, None).unwrap_err().to_string();
    assert!(
        message.contains("material 0 'white'")
            && message.contains("uv set 1")
            && message.contains("mesh 0 'quad' primitive 0"),
        "{message}"
    );
}

/// JSON syntax errors carry the line and column.
#[test]
fn a_json_syntax_error_names_its_line_and_column() {
    let dir = temp_dir("gltf-json");
    let path = dir.join("broken.gltf");
    std::fs::write(&path, "{\n  \"asset\": { \"version\": \"2.0\" },\n  \"nodes\": [ { \"name\": \"a\" }, ]\n}\n")
        .unwrap();
    let message = import_gltf(&path, None).unwrap_err().to_string();
    assert!(message.contains("broken.gltf") && message.contains("JSON line 3, column"), "{message}");
}

/// A GLB whose chunk runs past the file, and one whose header lies about its length.
#[test]
fn glb_containers_are_checked_against_the_file() {
    let dir = temp_dir("gltf-glb");
    let (doc, bin) = quad();
    let good = glb_bytes(doc, &bin);
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        path
    };
    import_gltf(&write("good.glb", &good), None).unwrap();
    let mut long_chunk = good.clone();
    long_chunk[12..16].copy_from_slice(&(good.len() as u32).to_le_bytes());
    let message = import_gltf(&write("chunk.glb", &long_chunk), None).unwrap_err().to_string();
    assert!(message.contains("chunk.glb: GLB chunk 0"), "{message}");
    let truncated = &good[..good.len() - 8];
    let message = import_gltf(&write("short.glb", truncated), None).unwrap_err().to_string();
    assert!(message.contains("short.glb: GLB header") && message.contains("declares"), "{message}");
}

/// An accessor without a buffer view reads as zeros, and a sparse accessor's substitutions land
/// on the elements it names: the quad's positions given as zeros plus four sparse values.
#[test]
fn viewless_and_sparse_accessors_read_correctly() {
    let dir = temp_dir("gltf-sparse");
    let (mut doc, mut bin) = quad();
    let indices = bin.u16s(&[0, 1, 2, 3]);
    let values = bin.f32s(&[-0.5, -0.5, 0.0, 0.5, -0.5, 0.0, 0.5, 0.5, 0.0, -0.5, 0.5, 0.0]);
    doc["accessors"][0] = json!({
        "componentType": 5126, "count": 4, "type": "VEC3", "min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 0.0],
        "sparse": { "count": 4, "indices": { "bufferView": indices, "componentType": 5123 }, "values": { "bufferView": values } }
    });
    let path = write_gltf(&dir, "sparse", doc, &bin);
    let import = import_gltf(&path, None).unwrap();
    let (mesh, _) = &import.meshes[0].as_ref().unwrap()[0];
    assert_eq!(mesh.positions()[2], glam::Vec3::new(0.5, 0.5, 0.0));
    assert_eq!(mesh.positions()[3], glam::Vec3::new(-0.5, 0.5, 0.0));
}

/// Without normals a primitive is drawn flat: each triangle's vertices are its own.
#[test]
fn a_primitive_without_normals_is_flat() {
    let dir = temp_dir("gltf-flat");
    let (mut doc, bin) = quad();
    doc["meshes"][0]["primitives"][0]["attributes"].as_object_mut().unwrap().remove("NORMAL");
    let path = write_gltf(&dir, "flat", doc, &bin);
    let import = import_gltf(&path, None).unwrap();
    let (mesh, _) = &import.meshes[0].as_ref().unwrap()[0];
    assert_eq!(mesh.positions().len(), 6, "two triangles, three vertices each");
    assert!(mesh.normals().iter().all(|n| *n == glam::Vec3::Z));
}

/// A scene placing a glTF file that is broken reports the glTF's error.
#[test]
fn a_scene_placing_a_broken_gltf_names_the_gltf_element() {
    let dir = temp_dir("gltf-in-scene");
    let (mut doc, bin) = quad();
    doc["accessors"][0]["count"] = json!(5);
    let gltf = write_gltf(&dir, "broken", doc, &bin);
    let scene = candela_tests::write_scene(
        &dir,
        "scene",
        &format!("Scene(materials: {{}}, entities: [(name: \"thing\", gltf: (file: {:?}))])", gltf),
    );
    let message = candela_systems::engine_for_scene_file(&scene).unwrap_err().to_string();
    assert!(message.contains("broken.gltf: accessor 0"), "{message}");
}

/// The quad with `material` (JSON) as its one material and `extensions` used, imported.
fn import_material(name: &str, material: Value, extensions: &[&str]) -> candela_engine::gltf::GltfImport {
    let dir = temp_dir("gltf-extension");
    let (mut doc, bin) = quad();
    let png = dir.join("grey.png");
    candela_engine::image::write_rgb8_png(&[128, 128, 128], 1, 1, &png).unwrap();
    doc["images"] = json!([{ "uri": "grey.png" }]);
    doc["textures"] = json!([{ "source": 0 }]);
    doc["materials"] = json!([material]);
    doc["extensionsUsed"] = json!(extensions);
    import_gltf(&write_gltf(&dir, name, doc, &bin), None).unwrap()
}

/// `KHR_materials_transmission` with `ior` and `volume` is Candela's dielectric with that index
/// and the base colour as its tint; without a volume (thin-walled) it is index-matched, and the
/// report says so; a metal does not transmit.
#[test]
fn transmission_with_ior_and_volume_is_the_dielectric() {
    use candela_engine::material::Surface;
    let glass = |volume: bool, metallic: f32| {
        let mut m = json!({
            "name": "glass",
            "pbrMetallicRoughness": { "baseColorFactor": [0.9, 0.8, 0.7, 1], "metallicFactor": metallic, "roughnessFactor": 0.5 },
            "extensions": { "KHR_materials_transmission": { "transmissionFactor": 1.0 }, "KHR_materials_ior": { "ior": 1.33 } }
        });
        if volume {
            m["extensions"]["KHR_materials_volume"] = json!({ "thicknessFactor": 0.2 });
        }
        m
    };
    let exts = ["KHR_materials_transmission", "KHR_materials_ior", "KHR_materials_volume"];
    let thick = import_material("thick", glass(true, 0.0), &exts);
    let Surface::Dielectric(d) = thick.materials[0].material.surface else {
        panic!("{:?}", thick.materials[0].material)
    };
    assert_eq!((d.ior, d.ggx.alpha_x, d.tint), (1.33, 0.25, glam::Vec3::new(0.9, 0.8, 0.7)));
    let thin = import_material("thin", glass(false, 0.0), &exts);
    let Surface::Dielectric(d) = thin.materials[0].material.surface else { panic!() };
    assert_eq!(d.ior, 1.0);
    assert!(thin.report.skipped.iter().any(|s| s.contains("thin-walled")), "{}", thin.report);
    let metal = import_material("metal", glass(true, 1.0), &exts);
    assert!(matches!(metal.materials[0].material.surface, Surface::Pbr(_)));
}

/// `KHR_materials_unlit` emits its base colour and reflects nothing; `KHR_materials_emissive_strength`
/// multiplies the emissive factor.
#[test]
fn unlit_and_emissive_strength_read_as_stated() {
    use candela_engine::material::{Surface, TextureSlot};
    let unlit = import_material(
        "unlit",
        json!({ "pbrMetallicRoughness": { "baseColorFactor": [0.2, 0.4, 0.6, 1], "baseColorTexture": { "index": 0 } },
                "extensions": { "KHR_materials_unlit": {} } }),
        &["KHR_materials_unlit"],
    );
    let m = &unlit.materials[0];
    assert_eq!((m.material.surface, m.material.emission), (Surface::Black, glam::Vec3::new(0.2, 0.4, 0.6)));
    assert!(m.textures.iter().any(|(slot, _)| *slot == TextureSlot::Emission), "the base texture feeds the emission");
    let strong = import_material(
        "strong",
        json!({ "emissiveFactor": [1, 0.5, 0.25], "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 4.0 } } }),
        &["KHR_materials_emissive_strength"],
    );
    assert_eq!(strong.materials[0].material.emission, glam::Vec3::new(4.0, 2.0, 1.0));
}

/// `KHR_texture_transform` on the normal and occlusion textures (which the `gltf` crate leaves
/// untyped) is read like on the others, `texCoord` override included.
#[test]
fn texture_transforms_apply_to_every_texture() {
    use candela_engine::material::TextureSlot;
    let transform = json!({ "KHR_texture_transform": { "offset": [0.5, 0.25], "rotation": 0.5, "scale": [2, 3] } });
    let import = import_material(
        "transforms",
        json!({
            "pbrMetallicRoughness": { "baseColorTexture": { "index": 0, "extensions": transform } },
            "normalTexture": { "index": 0, "scale": 0.5, "extensions": transform },
            "occlusionTexture": { "index": 0, "strength": 0.75, "extensions": transform }
        }),
        &["KHR_texture_transform"],
    );
    let m = &import.materials[0];
    for slot in [TextureSlot::Base, TextureSlot::Normal, TextureSlot::Occlusion] {
        let (_, t) = m.textures.iter().find(|(s, _)| *s == slot).unwrap_or_else(|| panic!("{slot:?} missing"));
        assert_eq!(
            (t.transform.offset, t.transform.rotation, t.transform.scale),
            (glam::Vec2::new(0.5, 0.25), 0.5, glam::Vec2::new(2.0, 3.0)),
            "{slot:?}"
        );
    }
    assert_eq!((m.material.textures.normal_scale, m.material.textures.occlusion_strength), (0.5, 0.75));
}

/// An animation moves its node as its keys say, frame by frame at t = frame × time step:
/// translation linear, rotation step, scale a cubic spline (its tangents those of a straight
/// line, which the Hermite basis reproduces exactly).
#[test]
fn animations_play_their_keys() {
    use candela_engine::components::Transform;
    let dir = temp_dir("gltf-animation");
    let (mut doc, mut bin) = quad();
    let times = bin.f32s(&[0.0, 1.0]);
    let moves = bin.f32s(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
    let half_turn = std::f32::consts::FRAC_1_SQRT_2;
    let turns = bin.f32s(&[0.0, 0.0, 0.0, 1.0, 0.0, half_turn, 0.0, half_turn]);
    // Cubic: (in-tangent, value, out-tangent) per key, growing at 1 per second from 1.
    let grows = bin.f32s(&[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 1.0, 1.0, 1.0]);
    let accessor = |view: usize, count: usize, ty: &str| json!({ "bufferView": view, "componentType": 5126, "count": count, "type": ty });
    let base = doc["accessors"].as_array().unwrap().len();
    for a in [
        accessor(times, 2, "SCALAR"),
        accessor(moves, 2, "VEC3"),
        accessor(turns, 2, "VEC4"),
        accessor(grows, 6, "VEC3"),
    ] {
        doc["accessors"].as_array_mut().unwrap().push(a);
    }
    doc["accessors"][base]["min"] = json!([0.0]);
    doc["accessors"][base]["max"] = json!([1.0]);
    doc["animations"] = json!([{
        "name": "clip",
        "samplers": [
            { "input": base, "output": base + 1, "interpolation": "LINEAR" },
            { "input": base, "output": base + 2, "interpolation": "STEP" },
            { "input": base, "output": base + 3, "interpolation": "CUBICSPLINE" }
        ],
        "channels": [
            { "sampler": 0, "target": { "node": 0, "path": "translation" } },
            { "sampler": 1, "target": { "node": 0, "path": "rotation" } },
            { "sampler": 2, "target": { "node": 0, "path": "scale" } }
        ]
    }]);
    let path = write_gltf(&dir, "animated", doc, &bin);
    let mut e = engine(&path);
    let quad = e.entity_by_name("quad").unwrap();
    let mut at_frame = |frame: u64| {
        while e.run_frame().index < frame {}
        *e.world().get::<Transform>(quad).unwrap()
    };
    let t = at_frame(30);
    // Frame 30 at 1/60 s: t = ½.
    assert!((t.translation.x - 1.0).abs() < 1e-6, "{t:?}");
    assert_eq!(t.rotation, glam::Quat::IDENTITY, "step: the first key until t = 1");
    assert!(t.scale.abs_diff_eq(glam::Vec3::splat(1.5), 1e-6), "{t:?}");
    let t = at_frame(75);
    assert!(
        (t.translation.x - 2.0).abs() < 1e-6 && t.scale.abs_diff_eq(glam::Vec3::splat(2.0), 1e-6),
        "held after the last key: {t:?}"
    );
    assert!(t.rotation.abs_diff_eq(glam::Quat::from_rotation_y(std::f32::consts::FRAC_PI_2), 1e-6));
}

/// CesiumMilkTruck's animation turns its wheels: a wheel's rotation changes between frames.
#[test]
fn the_milk_truck_turns_its_wheels() {
    use candela_engine::components::{Keyframes, Transform};
    let Some(path) = model("the_milk_truck_turns_its_wheels", "CesiumMilkTruck/glTF/CesiumMilkTruck.gltf") else {
        return;
    };
    let mut e = engine(&path);
    let world = e.world_mut();
    let wheel = world.query::<(bevy_ecs::entity::Entity, &Keyframes)>().iter(world).next().expect("an animated node").0;
    e.run_frame();
    let first = e.world().get::<Transform>(wheel).unwrap().rotation;
    e.run_frame();
    let second = e.world().get::<Transform>(wheel).unwrap().rotation;
    assert!(first.angle_between(second) > 1e-3, "{first} then {second}");
}

/// The round trip: a RON scene, and the same scene written as glTF by the test
/// (`gltf_files::world_as_gltf`) and rendered directly, give the same raster and traced frames
/// to the bit. Every value in it is exact in f32 (the glTF side stores f32), every light's
/// colour ratios too (glTF splits a power into a colour times an intensity), and the ball is an
/// icosphere, traced as its triangles either way (a RON `Sphere` would be traced exactly).
#[test]
fn a_scene_and_the_same_scene_as_gltf_give_the_same_frames() {
    use candela_engine::components::Integrator;
    use candela_engine::frame::TraceOptions;
    let dir = temp_dir("gltf-round-trip");
    let ron = r#"Scene(
    materials: {
        "floor": Pbr(base_color: (0.75, 0.5, 0.25), metallic: 0, roughness: 0.75),
        "metal": Pbr(base_color: (0.875, 0.75, 0.5), metallic: 1, roughness: 0.25),
        "paint": Pbr(base_color: (0.25, 0.375, 0.75), metallic: 0, roughness: 0.5),
    },
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 5), target: (0, 0.5, 0)),
         camera: (projection: Perspective(fov: Vertical(45), near: 0.125, far: 64), width: 96, height: 64, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 4), mesh: Quad, material: "floor"),
        (name: "box", transform: Trs(translation: (1, 0.5, 0), rotation: Euler((0, 30, 0)), scale: 0.5), mesh: Cube, material: "metal"),
        (name: "ball", transform: Trs(translation: (-1, 0.75, 0.5)), mesh: Icosphere(radius: 0.75, levels: 3), material: "paint"),
        (name: "lamp", transform: Trs(translation: (-2, 3, 2)), light: Point(intensity: (24, 18, 12), shadows: true)),
        (name: "spot", transform: LookAt(eye: (2, 4, 1), target: (1, 0, 0)), light: Spot(intensity: 48, inner_angle: 15, outer_angle: 25, shadows: true)),
        (name: "sun", transform: LookAt(eye: (0, 0, 0), target: (0.5, -1, -0.5)), light: Directional(irradiance: (0.5, 0.625, 1), shadows: true)),
    ],
)"#;
    let mut from_ron = engine(&candela_tests::write_scene(&dir, "scene", ron));
    let gltf = candela_tests::gltf_files::world_as_gltf(&mut from_ron, &dir, "scene");
    // What the test writes is valid glTF, by the Khronos validator.
    assert_valid("a_scene_and_the_same_scene_as_gltf_give_the_same_frames", std::slice::from_ref(&gltf));
    let mut from_gltf = engine(&gltf);
    for e in [&mut from_ron, &mut from_gltf] {
        candela_tests::set_first_camera(e, |c| (c.width, c.height) = (96, 64));
    }
    let raster = |e: &mut candela_engine::Engine| candela_tests::raster_frame(&On::Cpu, e);
    let (a, b) = (raster(&mut from_ron), raster(&mut from_gltf));
    assert!(a.pixels().iter().any(|p| p.max_element() > 0.0), "the frame is lit");
    let differing = |a: &candela_engine::image::Film, b: &candela_engine::image::Film| {
        let d: Vec<usize> = (0..a.pixels().len()).filter(|&i| a.pixels()[i] != b.pixels()[i]).collect();
        let worst = d.iter().map(|&i| (a.pixels()[i] - b.pixels()[i]).abs().max_element()).fold(0.0f32, f32::max);
        (d.len(), d.first().copied(), worst)
    };
    assert!(a.pixels() == b.pixels(), "raster frames differ: {:?}", differing(&a, &b));
    let direct = TraceOptions { spp: 4, integrator: Integrator::Direct, ..TraceOptions::default() };
    let (a, b) =
        (On::Cpu.trace(&mut from_ron, 96, 64, direct).mean(), On::Cpu.trace(&mut from_gltf, 96, 64, direct).mean());
    assert!(a.pixels() == b.pixels(), "traced frames differ: {:?}", differing(&a, &b));
}

/// BoxVertexColors' colours: the mesh's vertex colours are the file's `COLOR_0` (24 float RGBA
/// values, read here straight from the JSON and the buffer, not through the importer), and
/// they tint the raster frame (its pixels are not all grey).
#[test]
fn box_vertex_colors_reads_its_colours() {
    let Some(path) = model("box_vertex_colors", "BoxVertexColors/glTF/BoxVertexColors.gltf") else { return };
    let doc: Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let accessor =
        &doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"].as_u64().unwrap() as usize];
    let view = &doc["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let bin = std::fs::read(path.with_file_name(doc["buffers"][0]["uri"].as_str().unwrap())).unwrap();
    let start = (view["byteOffset"].as_u64().unwrap() + accessor["byteOffset"].as_u64().unwrap_or(0)) as usize;
    let count = accessor["count"].as_u64().unwrap() as usize;
    let expected: Vec<glam::Vec4> = (0..count)
        .map(|i| {
            let f = |c: usize| f32::from_le_bytes(bin[start + 16 * i + 4 * c..][..4].try_into().unwrap());
            glam::Vec4::new(f(0), f(1), f(2), f(3))
        })
        .collect();
    let import = import_gltf(&path, None).unwrap();
    let (mesh, _) = &import.meshes[0].as_ref().unwrap()[0];
    assert_eq!(mesh.colors(), Some(&expected[..]));
    let mut e = engine(&path);
    candela_tests::set_first_camera(&mut e, |c| (c.width, c.height) = (48, 36));
    let film = candela_tests::raster_frame(&On::Cpu, &mut e);
    let coloured = film.pixels().iter().filter(|p| p.max_element() > 1.5 * p.min_element() + 1e-3).count();
    assert!(coloured > 100, "only {coloured} pixels are coloured");
}

// The sample models' README checks (`candela_tests::gltf_samples`), on the CPU: they test what
// the import reads (samplers, uvs, rotations, normal maps and tangents); the wgpu passes' wrap
// modes, texture reads and normal mapping are the CPU's twins, tested as such elsewhere.

#[test]
fn texture_settings_test_shows_its_sample_passes() {
    candela_tests::gltf_samples::texture_settings_test_shows_its_sample_passes(&On::Cpu);
}

#[test]
fn texture_coordinate_test_has_its_uv_origin_top_left() {
    candela_tests::gltf_samples::texture_coordinate_test_has_its_uv_origin_top_left(&On::Cpu);
}

#[test]
fn orientation_test_arrows_point_at_their_targets() {
    candela_tests::gltf_samples::orientation_test_arrows_point_at_their_targets(&On::Cpu);
}

#[test]
fn normal_tangent_tests_match_their_geometry() {
    candela_tests::gltf_samples::normal_tangent_tests_match_their_geometry(&On::Cpu);
}
