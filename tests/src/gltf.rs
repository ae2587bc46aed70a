//! glTF import (`engine::gltf`), the test bodies shared by the backends: every sample model
//! (`../shared/assets/gltf`, see its SOURCES.md, and the meshes' GLBs) loads and renders raster
//! and traced with finite, non-black pixels; BoxTextured's top face shows its texture's texels
//! at known uvs; a glTF point light gives the irradiance its units convention states.

use std::path::{Path, PathBuf};

use candela_engine::components::{Integrator, NotShadowCaster};
use candela_engine::frame::TraceOptions;
use candela_engine::image::Film;
use candela_engine::material::{Diffuse, Material, Surface, set_texture_filter};
use candela_engine::texture::TextureFilter;
use serde_json::json;

use crate::gltf_files::{quad, write_gltf};
use crate::{On, engine, raster_frame, set_first_camera, shared_asset, temp_dir, write_scene};

/// Every sample model: the Khronos folders' `.gltf` and `.glb` variants, the two non-Khronos
/// scenes, and the meshes' GLBs; `None` when the shared assets are absent (`shared_asset`).
pub fn sample_models(test: &str) -> Option<Vec<PathBuf>> {
    let gltf = shared_asset(test, "gltf")?;
    let meshes = shared_asset(test, "meshes")?;
    let mut models = Vec::new();
    let files = |dir: PathBuf, ext: &str| -> Vec<PathBuf> {
        let mut found: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map(|d| d.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == ext)).collect())
            .unwrap_or_default();
        found.sort();
        found
    };
    let mut folders: Vec<PathBuf> =
        std::fs::read_dir(&gltf).unwrap().flatten().map(|e| e.path()).filter(|p| p.is_dir()).collect();
    folders.sort();
    for folder in folders {
        if folder.ends_with("non-khronos") {
            let mut scenes: Vec<PathBuf> = std::fs::read_dir(&folder).unwrap().flatten().map(|e| e.path()).collect();
            scenes.sort();
            for s in scenes {
                models.extend(files(s.join("glTF"), "gltf"));
            }
            continue;
        }
        models.extend(files(folder.join("glTF"), "gltf"));
        models.extend(files(folder.join("glTF-Binary"), "glb"));
    }
    models.extend(files(meshes, "glb"));
    Some(models)
}

/// Finite everywhere and not black everywhere.
fn assert_finite_and_lit(film: &Film, what: &str) {
    let pixels = film.pixels();
    assert!(pixels.iter().all(|p| p.is_finite()), "{what}: a pixel is not finite");
    let brightest = pixels.iter().map(|p| p.max_element()).fold(0.0f32, f32::max);
    assert!(brightest > 0.0, "{what}: every pixel is black");
}

/// Each model at 48×36 through its first camera (its own, or the framing one): the raster
/// frame, and one direct-lighting traced sample per pixel.
pub fn every_sample_model_renders_raster_and_traced(on: &On) {
    let Some(models) = sample_models("every_sample_model_renders") else { return };
    assert!(models.len() >= 30, "found only {} models", models.len());
    let direct = TraceOptions { spp: 1, integrator: Integrator::Direct, ..TraceOptions::default() };
    for path in models {
        let what = path.display().to_string();
        let mut e = on.place(engine(&path));
        set_first_camera(&mut e, |c| (c.width, c.height) = (48, 36));
        assert_finite_and_lit(&raster_frame(on, &mut e), &format!("{what} (raster)"));
        assert_finite_and_lit(&on.trace(&mut e, 48, 36, direct).mean(), &format!("{what} (trace)"));
    }
}

/// sRGB code → linear (IEC 61966-2-1), the oracle's own decoding.
fn srgb(code: u8) -> f32 {
    let c = code as f32 / 255.0;
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

/// BoxTextured placed by a scene, its top face seen straight down by an orthographic camera
/// that spans it exactly, lit straight down with irradiance π, its material made a white
/// Lambertian keeping the texture and its filter made Nearest: each pixel's radiance is then
/// the linear texel at the pixel centre's uv. The uv there comes from the file read by hand:
/// the mesh's +z face (vertices 0–3) has u = 5.5 − x, v = y + 0.5, and the root node's matrix
/// turns local +y to world −z and local +z to world +y, so on the top face u = 5.5 − X and
/// v = 0.5 − Z (u taken mod 1: the sampler repeats). Pixels whose uv is within a tenth of a
/// texel of a texel edge are left out (rounding may put them either side).
pub fn box_textured_shows_the_texels_at_known_uvs(on: &On) {
    let test = "box_textured_shows_the_texels_at_known_uvs";
    let Some(model) = shared_asset(test, "gltf/BoxTextured/glTF/BoxTextured.gltf") else { return };
    let png = image::open(model.with_file_name("CesiumLogoFlat.png")).unwrap().into_rgba8();
    const SIDE: u32 = 80;
    let dir = temp_dir("box-textured");
    let ron = format!(
        r#"Scene(
    materials: {{}},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 2, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Orthographic(height: 1, near: 0.1, far: 10), width: {SIDE}, height: {SIDE}, tonemap: None)),
        (name: "box", gltf: (file: {model:?})),
        (name: "sun", transform: LookAt(eye: (0, 5, 0), target: (0, 0, 0), up: (0, 0, -1)),
         light: Directional(irradiance: 3.14159265, shadows: false)),
    ],
)"#
    );
    let mut e = on.place(engine(&write_scene(&dir, "box", &ron)));
    {
        let mut materials = e.world_mut().resource_mut::<candela_engine::assets::Assets<Material>>();
        assert_eq!(materials.len(), 1, "BoxTextured has one material");
        let h = materials.handle_at(0).unwrap();
        materials.get_mut(h).surface = Surface::Diffuse(Diffuse { albedo: glam::Vec3::ONE });
        set_texture_filter(&mut materials, TextureFilter::Nearest);
    }
    let film = raster_frame(on, &mut e);
    let uv_at = |px: u32, py: u32| {
        let x = -0.5 + (px as f32 + 0.5) / SIDE as f32;
        let z = -0.5 + (py as f32 + 0.5) / SIDE as f32;
        Some(((5.5 - x).rem_euclid(1.0), 0.5 - z))
    };
    let TexelProbe { probed, mismatched, worst } = texels_at_uvs(on, &film, &png, uv_at);
    println!("BoxTextured: {probed} pixels probed, worst relative error {worst:.2e}");
    assert_eq!(mismatched, 0, "{mismatched} of {probed} pixels show another texel; worst relative error {worst}");
    assert!(probed > SIDE * SIDE / 2, "only {probed} pixels probed");
}

/// What `texels_at_uvs` found.
pub(crate) struct TexelProbe {
    pub probed: u32,
    /// Pixels not showing their texel.
    pub mismatched: u32,
    /// The worst relative error.
    pub worst: f32,
}

/// Compares each pixel of `film` for which `uv_at` gives a uv with `png`'s texel there (uv
/// (0, 0) the image's top-left corner, as glTF has it), decoded from sRGB by the test's own
/// code — the frame of a white Lambertian under irradiance π seen straight on, with Nearest
/// filtering. Pixels whose uv is within a tenth of a texel of a texel edge are left out
/// (rounding may put them either side).
pub(crate) fn texels_at_uvs(
    on: &On,
    film: &Film,
    png: &image::RgbaImage,
    uv_at: impl Fn(u32, u32) -> Option<(f32, f32)>,
) -> TexelProbe {
    let (mut probed, mut mismatched, mut worst) = (0, 0, 0.0f32);
    for py in 0..film.height() {
        for px in 0..film.width() {
            let Some((u, v)) = uv_at(px, py) else { continue };
            let (u, v) = (u * png.width() as f32, v * png.height() as f32);
            let near_edge = |t: f32| (t - t.round()).abs() < 0.1;
            if near_edge(u) || near_edge(v) {
                continue;
            }
            let texel = png.get_pixel(u as u32, v as u32).0;
            let expected = glam::Vec3::new(srgb(texel[0]), srgb(texel[1]), srgb(texel[2]));
            let got = film.get(px, py);
            // Round-off: the irradiance π/π and a cosine within 1e-7 of 1; 1e-5 relative, and
            // the film's own precision.
            let error = (got - expected).abs().max_element() / expected.max_element().max(1e-3);
            worst = worst.max(error);
            mismatched += (error > 1e-5 + on.film_precision()) as u32;
            probed += 1;
        }
    }
    TexelProbe { probed, mismatched, worst }
}

/// A glTF file holding one point light of I = 8 cd at d = 2 m above the origin, placed by a
/// scene over a white Lambertian floor seen straight down: under the light the floor's
/// radiance is ρ/π · I/d² (the convention 1 cd ↦ 1 W·sr⁻¹, `engine::gltf::node`); with a
/// `range` of 4 m, 15/16 of that (the window 1 − (d/range)⁴).
pub fn a_point_light_of_i_candela_gives_i_over_d_squared(on: &On) {
    for (range, window) in [(None, 1.0), (Some(4.0), 15.0 / 16.0)] {
        point_light_radiance(on, range, window);
    }
}

fn point_light_radiance(on: &On, range: Option<f32>, window: f32) {
    let dir = temp_dir("gltf-point-light");
    let (mut doc, bin) = quad();
    doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    let mut light = json!({ "type": "point", "intensity": 8.0, "color": [1, 1, 1] });
    if let Some(r) = range {
        light["range"] = json!(r);
    }
    doc["extensions"] = json!({ "KHR_lights_punctual": { "lights": [light] } });
    doc["nodes"] =
        json!([{ "name": "lamp", "translation": [0, 2, 0], "extensions": { "KHR_lights_punctual": { "light": 0 } } }]);
    let light = write_gltf(&dir, "lamp", doc, &bin);
    let ron = format!(
        r#"Scene(
    materials: {{ "white": Diffuse(albedo: 1) }},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 1, 0), target: (0, 0, 0), up: (0, 0, -1)),
         camera: (projection: Orthographic(height: 0.01, near: 0.1, far: 10), width: 3, height: 3, tonemap: None)),
        (name: "floor", transform: Trs(rotation: Euler((-90, 0, 0)), scale: 3), mesh: Quad, material: "white"),
        (name: "lights", gltf: (file: {light:?})),
    ],
)"#
    );
    let mut e = on.place(engine(&write_scene(&dir, "floor", &ron)));
    let film = raster_frame(on, &mut e);
    let expected = window * 8.0 / (4.0 * std::f32::consts::PI);
    let got = film.get(1, 1);
    // The centre pixel is within 0.0017 m of the point below the light: cos and 1/r² differ
    // from 1 by under 1e-6 there; 1e-5 relative for that and round-off, and the film's own
    // precision.
    let bound = (1e-5 + on.film_precision()) * expected;
    assert!(
        (got - glam::Vec3::splat(expected)).abs().max_element() <= bound,
        "range {range:?}: {got} against {expected}"
    );
}

/// The path of a sample model, for the tests about one model.
pub fn model(test: &str, relative: &str) -> Option<PathBuf> {
    shared_asset(test, &Path::new("gltf").join(relative).to_string_lossy())
}

/// BoxTextured lit by the default rig through its framing camera: the raster frame against the
/// traced direct-lighting frame (256 spp), mean FLIP ≤ 0.15 (the issue's bound; measured
/// 0.026 on the CPU: texture filtering by uv gradients against ray footprints, shadow-map
/// edges, and the traced noise).
pub fn box_textured_rasters_as_it_traces(on: &On) {
    let Some(path) = model("box_textured_rasters_as_it_traces", "BoxTextured/glTF/BoxTextured.gltf") else { return };
    let mut e = on.place(engine(&path));
    set_first_camera(&mut e, |c| (c.width, c.height) = (160, 120));
    let raster = raster_frame(on, &mut e);
    let direct = TraceOptions { spp: 256, integrator: Integrator::Direct, ..TraceOptions::default() };
    let traced = on.trace(&mut e, 160, 120, direct).mean();
    let flip = candela_engine::image::compare(&traced, &raster).flip_mean;
    println!("BoxTextured raster against traced direct: mean FLIP {flip:.4}");
    // The issue's bound, about 6× the 0.026 measured (the traced noise at 256 spp and the two
    // texture filters set its floor).
    assert!(flip <= 0.15, "mean FLIP {flip}");
}

/// The two non-Khronos scenes (they require `KHR_lights_punctual`): each one's light — a sun in
/// shadows-directional.gltf, a spot in shadows-spot.gltf — lights the ground, and its objects
/// shadow it: the raster frame is lit, and turning the light's shadows off brightens at least
/// `shadowed_permille` of the frame's pixels by a tenth or more, never darkening one beyond the
/// film's precision. Measured on the CPU at 96×54: 27‰ under the sun (three objects' shadows),
/// 3.9‰ under the spot (whose disc holds the sphere's shadow alone); the bounds are about half.
/// The spot sits inside its own gizmo, a closed cone of alpha BLEND: it lights the ground
/// because blended surfaces cast no shadows (`gltf::spawn`), and the tracer follows the same
/// rule — the traced direct frame's mean is within 15% of the raster frame's (measured 0.994
/// and 1.033; with shadow rays that see the gizmo, as before the rule, the spot's was 0.573).
pub fn the_shadow_scenes_light_and_shadow_their_ground(on: &On) {
    let test = "the_shadow_scenes_light_and_shadow_their_ground";
    for (file, shadowed_permille) in
        [("ShadowsDirectional/glTF/shadows-directional.gltf", 13), ("ShadowsSpot/glTF/shadows-spot.gltf", 2)]
    {
        let Some(path) = model(test, &format!("non-khronos/{file}")) else { return };
        light_and_shadow_ground(on, &path, shadowed_permille);
    }
}

fn light_and_shadow_ground(on: &On, path: &Path, shadowed_permille: usize) {
    use candela_engine::components::{DirectionalLight, Keyframes, PointLight, SpotLight};
    let what = path.file_name().unwrap().to_string_lossy().into_owned();
    let mut e = on.place(engine(path));
    set_first_camera(&mut e, |c| (c.width, c.height) = (96, 54));
    let shadowed = raster_frame(on, &mut e);
    assert_finite_and_lit(&shadowed, &what);
    {
        let world = e.world_mut();
        // The files animate their objects: they are held where the first frame put them, so the
        // two frames differ by the shadows alone.
        let animated: Vec<_> =
            world.query_filtered::<bevy_ecs::entity::Entity, bevy_ecs::query::With<Keyframes>>().iter(world).collect();
        for entity in animated {
            world.entity_mut(entity).remove::<Keyframes>();
        }
        let mut count = 0;
        for mut l in world.query::<&mut DirectionalLight>().iter_mut(world) {
            (l.shadows, count) = (false, count + 1);
        }
        for mut l in world.query::<&mut SpotLight>().iter_mut(world) {
            (l.shadows, count) = (false, count + 1);
        }
        for mut l in world.query::<&mut PointLight>().iter_mut(world) {
            (l.shadows, count) = (false, count + 1);
        }
        assert_eq!(count, 1, "{what} has one light");
    }
    let unshadowed = raster_frame(on, &mut e);
    let (mut brighter, mut darker) = (0, 0);
    for (s, u) in shadowed.pixels().iter().zip(unshadowed.pixels()) {
        let (s, u) = (crate::luminance(*s), crate::luminance(*u));
        brighter += (u > 1.1 * s + 1e-4) as usize;
        darker += (s > u * (1.0 + 2.0 * on.film_precision()) + 1e-6) as usize;
    }
    let n = shadowed.pixels().len();
    println!("{what}: {brighter} of {n} pixels shadowed, {darker} brighter in shadow");
    assert!(brighter * 1000 >= n * shadowed_permille, "{what}: only {brighter} of {n} pixels are shadowed");
    assert_eq!(darker, 0, "{what}: a pixel is brighter with shadows on");
    let direct = TraceOptions { spp: 16, integrator: Integrator::Direct, ..TraceOptions::default() };
    let traced = on.trace(&mut e, 96, 54, direct).mean();
    assert_finite_and_lit(&traced, &what);
    let mean = |f: &Film| f.pixels().iter().map(|p| crate::luminance(*p) as f64).sum::<f64>() / n as f64;
    let ratio = mean(&traced) / mean(&shadowed);
    println!("{what}: traced direct mean / raster mean = {ratio:.3}");
    assert!((ratio - 1.0).abs() <= 0.15, "{what}: the traced mean is {ratio} of the raster one");
}

/// The blend test's scene: glTF quads facing +z — `layers` of (z, colour, alpha, mode) — under
/// a RON camera looking straight down −z (orthographic) and a sun shining down −z without
/// shadow maps, so every layer is lit alike.
fn blend_scene(dir: &Path, name: &str, layers: &[(f32, [f32; 3], f32, &str)]) -> PathBuf {
    let (mut doc, bin) = quad();
    let materials: Vec<serde_json::Value> = layers
        .iter()
        .map(|(_, c, a, mode)| {
            json!({ "alphaMode": mode, "pbrMetallicRoughness": { "baseColorFactor": [c[0], c[1], c[2], *a], "metallicFactor": 0, "roughnessFactor": 1 } })
        })
        .collect();
    // One mesh per layer (a primitive's material is the mesh's), all the same quad.
    let primitive = doc["meshes"][0]["primitives"][0].clone();
    let meshes: Vec<serde_json::Value> = (0..layers.len())
        .map(|i| {
            let mut p = primitive.clone();
            p["material"] = json!(i);
            json!({ "primitives": [p] })
        })
        .collect();
    let nodes: Vec<serde_json::Value> = layers
        .iter()
        .enumerate()
        .map(|(i, (z, ..))| json!({ "name": format!("layer {i}"), "mesh": i, "translation": [0, 0, z] }))
        .collect();
    doc["materials"] = json!(materials);
    doc["meshes"] = json!(meshes);
    doc["scenes"][0]["nodes"] = json!((0..layers.len()).collect::<Vec<_>>());
    doc["nodes"] = json!(nodes);
    let gltf = write_gltf(dir, name, doc, &bin);
    let ron = format!(
        r#"Scene(
    materials: {{}},
    entities: [
        (name: "camera", transform: LookAt(eye: (0, 0, 2), target: (0, 0, 0)),
         camera: (projection: Orthographic(height: 0.5, near: 0.1, far: 10), width: 8, height: 8, tonemap: None)),
        (name: "layers", gltf: (file: {gltf:?})),
        (name: "sun", transform: LookAt(eye: (0, 0, 1), target: (0, 0, 0)), light: Directional(irradiance: 3)),
    ],
)"#
    );
    write_scene(dir, name, &ron)
}

/// Alpha BLEND (`material::cutout`). Raster: a blended layer is composited over what lies
/// behind, back to front whatever the file's order: with layers B (opaque), F (α = ¼) and G
/// (α = ½) the frame is ½G + ½(¼F + ¾B) of the frames of each drawn opaque alone, to f32
/// rounding (1e-6 relative, and the film's precision). Traced (direct lighting, 256 spp on the
/// 8×8 frame that the quads fill): each layer is kept with probability α by camera rays, and
/// shadow rays pass it (blended surfaces cast no shadows), so with the sun straight behind the
/// camera a blended F over B has the mean ¼F + ¾B; made to cast shadows, shadow rays keep it
/// with probability α too, and the mean is ¼F + (¾)²B (B lit only where the shadow ray passes
/// F); each within 5σ of the per-sample spread.
pub fn blended_surfaces_composite_over_what_is_behind(on: &On) {
    let dir = temp_dir("gltf-blend");
    let (b, f, g) = ((0.0, [1.0, 0.2, 0.2], 1.0), (0.25, [0.2, 0.2, 1.0], 0.25), (0.5, [0.2, 1.0, 0.2], 0.5));
    let layer = |l: (f32, [f32; 3], f32), mode| (l.0, l.1, l.2, mode);
    let raster = |name: &str, layers: &[(f32, [f32; 3], f32, &str)]| {
        let mut e = on.place(engine(&blend_scene(&dir, name, layers)));
        raster_frame(on, &mut e).get(4, 4)
    };
    let alone = |l: (f32, [f32; 3], f32), name: &str| raster(name, &[layer(l, "OPAQUE")]);
    let (rb, rf, rg) = (alone(b, "b"), alone(f, "f"), alone(g, "g"));
    let expected = rg * 0.5 + (rf * 0.25 + rb * 0.75) * 0.5;
    for (name, order) in [("in-order", [0, 1, 2]), ("reversed", [2, 1, 0]), ("mixed", [1, 2, 0])] {
        let all = [layer(b, "OPAQUE"), layer(f, "BLEND"), layer(g, "BLEND")];
        let got = raster(name, &order.map(|i| all[i]));
        let bound = (1e-6 + on.film_precision()) * expected.max_element();
        assert!((got - expected).abs().max_element() <= bound, "{name}: {got} against {expected}");
    }
    let direct = TraceOptions { spp: 256, integrator: Integrator::Direct, ..TraceOptions::default() };
    // `casting`: the blended layers made to cast shadows again (glTF's import makes them
    // `NotShadowCaster`), so that shadow rays pass them with probability 1 − α.
    let traced = |name: &str, layers: &[(f32, [f32; 3], f32, &str)], casting: bool| {
        let mut e = on.place(engine(&blend_scene(&dir, name, layers)));
        if casting {
            let world = e.world_mut();
            let veils: Vec<_> = world
                .query_filtered::<bevy_ecs::entity::Entity, bevy_ecs::query::With<NotShadowCaster>>()
                .iter(world)
                .collect();
            assert!(!veils.is_empty(), "the blended layer casts no shadow");
            for entity in veils {
                world.entity_mut(entity).remove::<NotShadowCaster>();
            }
        }
        on.trace(&mut e, 8, 8, direct).mean().mean()
    };
    let (tb, tf) = (traced("tb", &[layer(b, "OPAQUE")], false), traced("tf", &[layer(f, "OPAQUE")], false));
    let a = f.2;
    // A sample is F (probability a) or B (1 − a) without the veil's shadow; with it, F, B lit
    // ((1 − a)²) or black. The means and the variances over 64·256 samples.
    let unshadowed = (tf * a + tb * (1.0 - a), tf * tf * a + tb * tb * (1.0 - a));
    let shadowed = (tf * a + tb * (1.0 - a) * (1.0 - a), tf * tf * a + tb * tb * (1.0 - a) * (1.0 - a));
    for (casting, (expected, second), other) in [(false, unshadowed, shadowed.0), (true, shadowed, unshadowed.0)] {
        let got = traced(&format!("tfb-{casting}"), &[layer(b, "OPAQUE"), layer(f, "BLEND")], casting);
        let sigma = ((second - expected * expected) / (64.0 * 256.0)).max(glam::Vec3::ZERO).powf(0.5);
        println!("blend traced (casting {casting}): {got} against {expected} (σ {sigma}); F {tf}, B {tb}");
        assert!(((got - expected).abs() - 5.0 * sigma).max_element() <= 1e-6, "{got} against {expected} ± 5·{sigma}");
        // The negative controls: the blend drawn opaque, or shadowing as the other case does,
        // are 10σ or more away (derived from the frames: ¾F − ¾B or ¾F − (¾)²B, and ¼·¾B;
        // measured 54σ or more here), so a tracer making either mistake fails the 5σ test.
        assert!((tf - expected).abs().max_element() > 10.0 * sigma.max_element());
        assert!((other - expected).abs().max_element() > 10.0 * sigma.max_element());
    }
}
