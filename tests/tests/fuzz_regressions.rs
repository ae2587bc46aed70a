//! Replays every input the fuzz targets (`tests/fuzz/`) ever crashed or hung on, and their seed
//! corpora, through the same loaders: each must give a value or an error — no panic — and give
//! it quickly. The fuzzing itself runs outside CI (`tests/fuzz/run.sh`, ≥ 10⁶ executions a
//! target); what it found lives in `tests/fuzz/regressions/<target>/`. The scene target's seeds
//! are every shipped scene (`scenes/**/*.ron`) and the malformed ones of `tests/scenes/bad/`, as
//! `run.sh` gives the fuzzer.
//!
//! Every folder's count is committed below: a folder that lost inputs (or went missing) fails
//! the test, not only one that lost them all. Adding inputs means raising its count.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use candela_tests::repo_root;

/// The inputs each folder holds, as committed. (folder under the repository, extension, count)
const FOLDERS: &[(&str, &str, usize)] = &[
    ("tests/fuzz/regressions/obj", "obj", 67),
    ("tests/fuzz/seeds/obj", "obj", 2),
    ("tests/fuzz/seeds/ply", "ply", 4),
    ("tests/fuzz/regressions/gltf", "gltf", 35),
    ("tests/fuzz/seeds/gltf", "gltf", 2),
    ("tests/fuzz/seeds/gltf", "glb", 1),
    ("scenes", "ron", 9),
    ("scenes/hard", "ron", 16),
    ("tests/scenes/bad", "ron", 31),
];

/// The files of `folder` ending in `.ext`, sorted; fails when the folder is missing or holds
/// fewer than its committed count.
fn inputs(folder: &str, ext: &str) -> Vec<PathBuf> {
    let &(_, _, expected) = FOLDERS.iter().find(|(f, e, _)| *f == folder && *e == ext).expect("a listed folder");
    let dir = repo_root().join(folder);
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut files: Vec<PathBuf> = entries
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == ext))
        .collect();
    files.sort();
    assert!(
        files.len() >= expected,
        "{folder}: {} .{ext} inputs, {expected} committed (inputs were lost; a deliberate removal lowers the count in FOLDERS)",
        files.len()
    );
    files
}

/// Runs `load` on every input of `folders`; each must return (not panic) within `LIMIT`.
fn replay(folders: &[&str], ext: &str, load: impl Fn(&Path, &[u8])) {
    // Tolerance: the fuzzer's hang limit is 1 s for a release build; a debug-assertion test
    // build is a few times slower, and the machine is shared.
    const LIMIT: Duration = Duration::from_secs(5);
    for file in folders.iter().flat_map(|f| inputs(f, ext)) {
        let bytes = std::fs::read(&file).unwrap();
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load(&file, &bytes)));
        assert!(outcome.is_ok(), "{}: the loader panicked", file.display());
        assert!(start.elapsed() < LIMIT, "{}: took {:?}", file.display(), start.elapsed());
    }
}

#[test]
fn every_committed_folder_is_replayed() {
    // The folders `run.sh` gives the fuzzer are the ones listed here (a new target or seed
    // folder without a count would go unreplayed).
    for sub in ["seeds", "regressions"] {
        for entry in std::fs::read_dir(repo_root().join("tests/fuzz").join(sub)).expect("the fuzz folders") {
            let folder = format!("tests/fuzz/{sub}/{}", entry.expect("an entry").file_name().to_string_lossy());
            assert!(FOLDERS.iter().any(|(f, ..)| *f == folder), "{folder} has no committed count");
        }
    }
}

#[test]
fn meshes_the_fuzzer_found_load_or_fail_cleanly() {
    for format in ["ply", "obj"] {
        let folders = [format!("tests/fuzz/regressions/{format}"), format!("tests/fuzz/seeds/{format}")];
        let present: Vec<&str> =
            folders.iter().map(String::as_str).filter(|f| FOLDERS.iter().any(|(g, ..)| g == f)).collect();
        replay(&present, format, |file, bytes| {
            if let Err(e) = candela_engine::mesh::read_mesh(file, bytes) {
                // Errors name the file.
                assert!(e.to_string().contains(&*file.file_name().unwrap().to_string_lossy()), "{e}");
            }
        });
    }
}

#[test]
fn gltf_files_the_fuzzer_found_import_or_fail_cleanly() {
    for ext in ["gltf", "glb"] {
        let folders: Vec<&str> = ["tests/fuzz/regressions/gltf", "tests/fuzz/seeds/gltf"]
            .into_iter()
            .filter(|f| FOLDERS.iter().any(|(g, e, _)| g == f && *e == ext))
            .collect();
        replay(&folders, ext, |file, bytes| {
            if let Err(e) = candela_engine::gltf::import_gltf_bytes(file, bytes, None) {
                assert!(e.to_string().contains(&*file.file_name().unwrap().to_string_lossy()), "{e}");
            }
        });
    }
}

#[test]
fn scenes_load_or_fail_cleanly() {
    replay(&["scenes", "scenes/hard", "tests/scenes/bad"], "ron", |file, bytes| {
        if let Ok(text) = std::str::from_utf8(bytes)
            && let Ok(desc) = candela_engine::scene::parse_scene(file, text)
        {
            let _ = candela_engine::scene::validate(file, &desc);
        }
    });
}
