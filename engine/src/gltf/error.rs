//! Why a glTF file could not be imported: the file, the element at fault (as the Khronos
//! validator names it: "accessor 3 'positions'", "buffer view 2", "node 5 'Wheel'", or the JSON
//! path validation reports), and what is wrong with it.

use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq)]
pub struct GltfError {
    pub path: PathBuf,
    /// The element at fault, or for a JSON syntax error its line and column.
    pub element: String,
    pub message: String,
}

impl GltfError {
    pub(crate) fn new(path: &Path, element: impl Into<String>, message: impl Into<String>) -> GltfError {
        GltfError { path: path.to_owned(), element: element.into(), message: message.into() }
    }
}

impl fmt::Display for GltfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.path.display(), self.element, self.message)
    }
}

impl std::error::Error for GltfError {}

/// How errors name an element: its kind and index, and its name where the file gives one.
pub(crate) fn element(kind: &str, index: usize, name: Option<&str>) -> String {
    match name {
        Some(name) => format!("{kind} {index} '{name}'"),
        None => format!("{kind} {index}"),
    }
}
