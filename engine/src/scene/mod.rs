//! RON scenes: `desc` (the file format as serde types) → `validate` (checked component values)
//! → `spawn` (entities in a World).

pub mod desc;
mod error;
mod spawn;
mod validate;

use std::path::Path;

pub use error::SceneError;
pub use spawn::{SceneSettings, spawn};
pub use validate::{GltfSource, MAX_RESOLUTION, MeshSource, ValidEntity, ValidLight, ValidScene, validate};

/// Parses RON text (with `implicit_some`) into the scene description. `path` only names the
/// source in errors.
pub fn parse_scene(path: &Path, text: &str) -> Result<desc::SceneDesc, SceneError> {
    let options = ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    options.from_str(text).map_err(|e| SceneError::Parse {
        path: path.to_owned(),
        line: e.span.start.line,
        col: e.span.start.col,
        message: e.code.to_string(),
    })
}

/// Reads, parses and validates a scene file.
pub fn load_scene_file(path: &Path) -> Result<ValidScene, SceneError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneError::Io { path: path.to_owned(), message: format!("cannot read the scene file: {e}") })?;
    validate(path, &parse_scene(path, &text)?)
}
