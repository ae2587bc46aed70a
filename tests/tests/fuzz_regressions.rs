//! Replays every input the fuzz targets (`tests/fuzz/`) ever crashed or hung on, and their seed
//! corpora, through the same loaders: each must give a value or an error — no panic — and give
//! it quickly. The fuzzing itself runs outside CI (`tests/fuzz/run.sh`, ≥ 10⁶ executions a
//! target); what it found lives in `tests/fuzz/regressions/<target>/`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use candela_tests::repo_root;

fn inputs(folder: &str) -> Vec<PathBuf> {
    let dir = repo_root().join("tests/fuzz").join(folder);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|entries| entries.map(|e| e.unwrap().path()).filter(|p| p.is_file()).collect())
        .unwrap_or_default();
    files.sort();
    files
}

/// Runs `load` on every input of `target` (its regressions and seeds); each must return (not
/// panic) within `LIMIT`. Returns how many inputs were replayed.
fn replay(target: &str, load: impl Fn(&Path, &[u8])) -> usize {
    // Tolerance: the fuzzer's hang limit is 1 s for a release build; a debug-assertion test
    // build is a few times slower, and the machine is shared.
    const LIMIT: Duration = Duration::from_secs(5);
    let files: Vec<PathBuf> =
        [format!("regressions/{target}"), format!("seeds/{target}")].iter().flat_map(|f| inputs(f)).collect();
    for file in &files {
        let bytes = std::fs::read(file).unwrap();
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load(file, &bytes)));
        assert!(outcome.is_ok(), "{}: the loader panicked", file.display());
        assert!(start.elapsed() < LIMIT, "{}: took {:?}", file.display(), start.elapsed());
    }
    files.len()
}

#[test]
fn meshes_the_fuzzer_found_load_or_fail_cleanly() {
    for format in ["ply", "obj"] {
        let replayed = replay(format, |file, bytes| {
            // The loader picks the format by extension; regression files keep AFL's names.
            let named = file.with_extension(format);
            if let Err(e) = candela_engine::mesh::read_mesh(&named, bytes) {
                // Errors name the file.
                assert!(e.to_string().contains(&*named.file_name().unwrap().to_string_lossy()), "{e}");
            }
        });
        assert!(replayed > 0, "no {format} inputs");
    }
}

#[test]
fn scenes_the_fuzzer_found_load_or_fail_cleanly() {
    replay("scene", |file, bytes| {
        if let Ok(text) = std::str::from_utf8(bytes)
            && let Ok(desc) = candela_engine::scene::parse_scene(file, text)
        {
            let _ = candela_engine::scene::validate(file, &desc);
        }
    });
}
