//! The glTF importer (JSON `.gltf` with `data:` URIs, and GLB): an import or an error, never a
//! panic, a hang or an abort. External files resolve beside "fuzz.gltf" (there are none).

fn main() {
    afl::fuzz!(|data: &[u8]| {
        let _ = candela_engine::gltf::import_gltf_bytes(std::path::Path::new("fuzz.gltf"), data, None);
    });
}
