//! The RON scene loader: parse, then validate. Any input must give a scene or an error, never a
//! panic, a hang or an abort.

use std::path::Path;

fn main() {
    afl::fuzz!(|data: &[u8]| {
        if let Ok(text) = std::str::from_utf8(data) {
            let path = Path::new("fuzz.ron");
            if let Ok(desc) = candela_engine::scene::parse_scene(path, text) {
                let _ = candela_engine::scene::validate(path, &desc);
            }
        }
    });
}
