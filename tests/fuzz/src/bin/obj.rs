//! The OBJ loader: a mesh or an error, never a panic, a hang or an abort.

fn main() {
    afl::fuzz!(|data: &[u8]| {
        let _ = candela_engine::mesh::read_mesh(std::path::Path::new("fuzz.obj"), data);
    });
}
