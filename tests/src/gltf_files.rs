//! Hand-written glTF files for the import tests: a document built as JSON (`serde_json::json!`)
//! over one binary buffer assembled here, written as `.gltf` + `.bin` or as one `.glb`. The
//! tests then break one thing at a time and check that the error names it.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

/// One buffer's bytes, appended to view by view (each view 4-byte aligned).
#[derive(Debug, Default)]
pub struct Bin {
    pub bytes: Vec<u8>,
    pub views: Vec<Value>,
}

impl Bin {
    /// Appends `data` as a new buffer view; its index.
    pub fn view(&mut self, data: &[u8]) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        self.views.push(json!({ "buffer": 0, "byteOffset": self.bytes.len(), "byteLength": data.len() }));
        self.bytes.extend_from_slice(data);
        self.views.len() - 1
    }

    pub fn f32s(&mut self, values: &[f32]) -> usize {
        self.view(&values.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>())
    }

    pub fn u16s(&mut self, values: &[u16]) -> usize {
        self.view(&values.iter().flat_map(|v| v.to_le_bytes()).collect::<Vec<u8>>())
    }
}

/// A unit quad in z = 0 facing +z (four vertices with normals and uvs, two triangles), with a
/// plain white material: the document and its buffer, ready to be changed by a test.
pub fn quad() -> (Value, Bin) {
    let mut bin = Bin::default();
    let positions = bin.f32s(&[-0.5, -0.5, 0.0, 0.5, -0.5, 0.0, 0.5, 0.5, 0.0, -0.5, 0.5, 0.0]);
    let normals = bin.f32s(&[0.0, 0.0, 1.0].repeat(4));
    let uvs = bin.f32s(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
    let indices = bin.u16s(&[0, 1, 2, 0, 2, 3]);
    let doc = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "name": "main", "nodes": [0] }],
        "nodes": [{ "name": "quad", "mesh": 0 }],
        "meshes": [{ "name": "quad", "primitives": [{
            "attributes": { "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 },
            "indices": 3,
            "material": 0
        }]}],
        "materials": [{ "name": "white", "pbrMetallicRoughness": { "baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0 } }],
        "accessors": [
            { "bufferView": positions, "componentType": 5126, "count": 4, "type": "VEC3",
              "min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 0.0] },
            { "bufferView": normals, "componentType": 5126, "count": 4, "type": "VEC3" },
            { "bufferView": uvs, "componentType": 5126, "count": 4, "type": "VEC2" },
            { "bufferView": indices, "componentType": 5123, "count": 6, "type": "SCALAR" }
        ]
    });
    (doc, bin)
}

/// Writes `doc` (its buffer views and buffer filled in from `bin`) as `dir/name.gltf` beside
/// `name.bin`; the `.gltf` path.
pub fn write_gltf(dir: &Path, name: &str, mut doc: Value, bin: &Bin) -> PathBuf {
    let bin_name = format!("{name}.bin");
    doc["bufferViews"] = Value::Array(bin.views.clone());
    doc["buffers"] = json!([{ "uri": bin_name, "byteLength": bin.bytes.len() }]);
    std::fs::write(dir.join(&bin_name), &bin.bytes).expect("write bin");
    let path = dir.join(format!("{name}.gltf"));
    std::fs::write(&path, serde_json::to_vec_pretty(&doc).expect("json")).expect("write gltf");
    path
}

/// The GLB container of `doc` and `bin`: header, JSON chunk (space-padded), BIN chunk
/// (zero-padded).
pub fn glb_bytes(mut doc: Value, bin: &Bin) -> Vec<u8> {
    doc["bufferViews"] = Value::Array(bin.views.clone());
    doc["buffers"] = json!([{ "byteLength": bin.bytes.len() }]);
    let mut json = serde_json::to_vec(&doc).expect("json");
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut data = bin.bytes.clone();
    while !data.len().is_multiple_of(4) {
        data.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + data.len();
    let mut out = b"glTF".to_vec();
    for word in [2, total as u32, json.len() as u32, 0x4E4F_534A] {
        out.extend(u32::to_le_bytes(word));
    }
    out.extend(&json);
    out.extend(u32::to_le_bytes(data.len() as u32));
    out.extend(u32::to_le_bytes(0x004E_4942));
    out.extend(&data);
    out
}

/// Writes the meshes, `Pbr` materials, camera and punctual lights of `engine`'s world as a glTF
/// file `dir/name.gltf` (each entity a root node with its placement, each light's colour its
/// power over the largest component): the round trip's second half. Panics on what it does not
/// write (another surface model, a hierarchy), so a round trip cannot pass by leaving things
/// out.
pub fn world_as_gltf(engine: &mut candela_engine::Engine, dir: &Path, name: &str) -> PathBuf {
    use candela_engine::assets::Assets;
    use candela_engine::components::{
        Camera, DirectionalLight, Fov, Mesh3d, MeshMaterial, PointLight, Projection, SpotLight, Transform,
    };
    use candela_engine::material::{Material, Surface};
    use candela_engine::mesh::Mesh;

    let world = engine.world_mut();
    let mut bin = Bin::default();
    let (mut nodes, mut meshes, mut materials, mut accessors) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut lights, mut cameras) = (Vec::new(), Vec::new());
    // The entity's own placement, its values as they are (a root's is its world placement).
    let trs = |t: &Transform| json!({ "translation": t.translation.as_vec3().to_array(), "rotation": t.rotation.to_array(), "scale": t.scale.to_array() });
    let mut entities: Vec<_> =
        world.query::<(bevy_ecs::entity::Entity, &Transform)>().iter(world).map(|(e, t)| (e, *t)).collect();
    entities.sort_by_key(|(e, _)| e.index_u32());
    for (entity, transform) in entities {
        let e = world.entity(entity);
        assert!(e.get::<candela_engine::components::ChildOf>().is_none(), "the round trip writes root entities only");
        let mut node = trs(&transform);
        if let (Some(mesh), Some(material)) = (e.get::<Mesh3d>(), e.get::<MeshMaterial>()) {
            let mesh = world.resource::<Assets<Mesh>>().get(mesh.0);
            let material = world.resource::<Assets<Material>>().get(material.0);
            let Surface::Pbr(p) = material.surface else { panic!("the round trip writes Pbr materials only") };
            let positions: Vec<f32> = mesh.positions().iter().flat_map(|p| p.to_array()).collect();
            let normals: Vec<f32> = mesh.normals().iter().flat_map(|p| p.to_array()).collect();
            let uvs: Vec<f32> = mesh.uvs().iter().flat_map(|p| p.to_array()).collect();
            let indices: Vec<u32> = mesh.triangles().iter().flatten().copied().collect();
            let aabb = mesh.aabb();
            let base = accessors.len();
            let n = mesh.positions().len();
            accessors
                .push(json!({ "bufferView": bin.f32s(&positions), "componentType": 5126, "count": n, "type": "VEC3",
                                   "min": aabb.min.to_array(), "max": aabb.max.to_array() }));
            accessors
                .push(json!({ "bufferView": bin.f32s(&normals), "componentType": 5126, "count": n, "type": "VEC3" }));
            accessors.push(json!({ "bufferView": bin.f32s(&uvs), "componentType": 5126, "count": n, "type": "VEC2" }));
            let index_bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
            accessors.push(json!({ "bufferView": bin.view(&index_bytes), "componentType": 5125, "count": indices.len(), "type": "SCALAR" }));
            materials.push(json!({
                "pbrMetallicRoughness": { "baseColorFactor": [p.base_color.x, p.base_color.y, p.base_color.z, 1.0],
                                          "metallicFactor": p.metallic, "roughnessFactor": p.roughness },
                "doubleSided": material.two_sided
            }));
            meshes.push(
                json!({ "primitives": [{ "attributes": { "POSITION": base, "NORMAL": base + 1, "TEXCOORD_0": base + 2 },
                                                 "indices": base + 3, "material": materials.len() - 1 }] }),
            );
            node["mesh"] = json!(meshes.len() - 1);
        }
        if let Some(c) = e.get::<Camera>() {
            let Projection::Perspective { fov: Fov::Vertical(yfov), near, far } = c.projection else {
                panic!("the round trip writes vertical-fov perspective cameras only")
            };
            cameras.push(json!({ "type": "perspective", "perspective": { "yfov": yfov, "aspectRatio": c.aspect(), "znear": near, "zfar": far } }));
            node["camera"] = json!(cameras.len() - 1);
        }
        let light = |kind: &str, power: glam::Vec3| {
            let peak = power.max_element();
            json!({ "type": kind, "intensity": peak, "color": (power / peak).to_array() })
        };
        let punctual = if let Some(l) = e.get::<PointLight>() {
            Some(light("point", l.intensity))
        } else if let Some(l) = e.get::<SpotLight>() {
            let mut spot = light("spot", l.intensity);
            spot["spot"] = json!({ "innerConeAngle": l.inner_angle, "outerConeAngle": l.outer_angle });
            Some(spot)
        } else {
            e.get::<DirectionalLight>().map(|l| light("directional", l.irradiance))
        };
        if let Some(l) = punctual {
            lights.push(l);
            node["extensions"] = json!({ "KHR_lights_punctual": { "light": lights.len() - 1 } });
        }
        if node.get("mesh").is_some() || node.get("camera").is_some() || node.get("extensions").is_some() {
            nodes.push(node);
        }
    }
    let doc = json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": ["KHR_lights_punctual"],
        "extensions": { "KHR_lights_punctual": { "lights": lights } },
        "scene": 0,
        "scenes": [{ "nodes": (0..nodes.len()).collect::<Vec<_>>() }],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "accessors": accessors,
        "cameras": cameras,
    });
    write_gltf(dir, name, doc, &bin)
}

/// A broken file: the quad with one thing broken by `change`, what our error must say, and the
/// error the Khronos validator reports for it (`gltf_validator`).
#[derive(Debug)]
pub struct Broken {
    pub name: &'static str,
    pub change: fn(&mut Value, &mut Bin),
    /// Parts of our error message, besides the file's name.
    pub ours: &'static [&'static str],
    /// The validator's issue code; `None` where the file is valid glTF that Candela cannot
    /// read (an extension it lacks, required).
    pub validator: Option<&'static str>,
}

/// The Khronos validator's classes of broken file, one of each.
pub fn broken_files() -> Vec<Broken> {
    vec![
        Broken {
            name: "accessor-past-view",
            change: |d, _| d["accessors"][0]["count"] = json!(5),
            ours: &["accessor 0", "run past"],
            validator: Some("ACCESSOR_TOO_LONG"),
        },
        Broken {
            name: "view-past-buffer",
            change: |d, b| {
                b.views[0]["byteLength"] = json!(4096);
                d["accessors"][0]["count"] = json!(4);
            },
            ours: &["buffer view 0", "past the end of buffer 0"],
            validator: Some("BUFFER_VIEW_TOO_LONG"),
        },
        Broken {
            name: "index-past-vertices",
            change: |_, b| {
                let at = b.views[3]["byteOffset"].as_u64().unwrap() as usize;
                b.bytes[at + 4..at + 6].copy_from_slice(&7u16.to_le_bytes());
            },
            ours: &["accessor 3", "index 2 is 7", "vertex count 4"],
            validator: Some("ACCESSOR_INDEX_OOB"),
        },
        Broken {
            name: "nan-position",
            change: |_, b| b.bytes[4..8].copy_from_slice(&f32::NAN.to_le_bytes()),
            ours: &["mesh 0 'quad' primitive 0", "non-finite"],
            validator: Some("ACCESSOR_INVALID_FLOAT"),
        },
        Broken {
            name: "node-loop",
            change: |d, _| {
                d["nodes"] = json!([{ "name": "a", "children": [1] }, { "name": "b", "children": [0] }]);
                d["scenes"][0]["nodes"] = json!([0]);
            },
            ours: &["node 0 'a'", "reached twice"],
            validator: Some("NODE_LOOP"),
        },
        Broken {
            name: "missing-image-file",
            change: |d, _| {
                d["images"] = json!([{ "uri": "none.png" }]);
                d["textures"] = json!([{ "source": 0 }]);
                d["materials"][0]["emissiveTexture"] = json!({ "index": 0 });
                d["materials"][0]["emissiveFactor"] = json!([1, 1, 1]);
            },
            ours: &["image 0", "none.png"],
            validator: Some("IO_ERROR"),
        },
        Broken {
            name: "required-extension",
            change: |d, _| {
                d["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
                d["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
            },
            ours: &["extensionsRequired[0] 'KHR_draco_mesh_compression'", "does not support"],
            validator: None,
        },
        Broken {
            name: "sheared-matrix",
            change: |d, _| {
                d["nodes"][0]["matrix"] = json!([1, 0, 0, 0, 0.5, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
            },
            ours: &["node 0 'quad'", "shear"],
            validator: Some("NODE_MATRIX_NON_TRS"),
        },
        Broken {
            name: "bad-index-reference",
            change: |d, _| d["nodes"][0]["mesh"] = json!(9),
            ours: &["nodes[0].mesh", "past the end"],
            validator: Some("UNRESOLVED_REFERENCE"),
        },
    ]
}
