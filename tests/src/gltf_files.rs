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
        while self.bytes.len() % 4 != 0 {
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
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let mut data = bin.bytes.clone();
    while data.len() % 4 != 0 {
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
