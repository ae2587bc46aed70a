//! The Khronos glTF validator as an oracle: the npm package `gltf-validator`, pinned in
//! `tests/validator/package.json` and installed by `npm ci --prefix tests/validator` (`.ci/run`),
//! run by node on a batch of files through `tests/validator/validate.js`. Without node or the
//! package the tests that ask for it skip, saying so; with `CANDELA_REQUIRE_VALIDATOR=1` (CI)
//! that fails instead.

use std::path::PathBuf;
use std::process::Command;

use crate::repo_root;

/// The validator's verdict on one file.
#[derive(Debug)]
pub struct Verdict {
    pub file: PathBuf,
    /// Issues of severity Error.
    pub errors: u64,
    /// Their issue codes (ISSUES.md of the package), each once.
    pub codes: Vec<String>,
}

/// The verdicts on `files`, in order; `None` (the test skips) where node or the package is
/// missing and not required.
pub fn validate(test: &str, files: &[PathBuf]) -> Option<Vec<Verdict>> {
    let dir = repo_root().join("tests/validator");
    let required = std::env::var("CANDELA_REQUIRE_VALIDATOR").is_ok_and(|v| v == "1");
    let skip = |why: String| {
        assert!(!required, "{test}: CANDELA_REQUIRE_VALIDATOR=1 but {why}");
        println!("{test}: skipped, {why} (npm ci --prefix tests/validator)");
        None
    };
    if !dir.join("node_modules/gltf-validator").exists() {
        return skip(format!("{} has no gltf-validator", dir.display()));
    }
    let output = match Command::new("node").arg(dir.join("validate.js")).args(files).output() {
        Ok(output) => output,
        Err(e) => return skip(format!("node does not run: {e}")),
    };
    assert!(output.status.success(), "validate.js failed: {}", String::from_utf8_lossy(&output.stderr));
    let verdicts: Vec<Verdict> = String::from_utf8(output.stdout)
        .expect("UTF-8")
        .lines()
        .map(|line| {
            let v: serde_json::Value = serde_json::from_str(line).expect("one JSON object per line");
            let file = PathBuf::from(v["file"].as_str().expect("file"));
            assert!(v.get("failed").is_none(), "the validator gave up on {}: {}", file.display(), v["failed"]);
            let codes = v["codes"].as_array().expect("codes").iter().map(|c| c.as_str().unwrap().to_owned()).collect();
            Verdict { file, errors: v["errors"].as_u64().expect("errors"), codes }
        })
        .collect();
    assert_eq!(verdicts.len(), files.len(), "a verdict per file");
    Some(verdicts)
}

/// Asserts that the validator finds no error in any of `files` (skips as `validate` does).
pub fn assert_valid(test: &str, files: &[PathBuf]) {
    for v in validate(test, files).into_iter().flatten() {
        assert_eq!(v.errors, 0, "the validator finds {} error(s) in {}: {:?}", v.errors, v.file.display(), v.codes);
    }
}
