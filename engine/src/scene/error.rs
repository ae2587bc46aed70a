use std::fmt;
use std::path::PathBuf;

/// Why a scene could not be loaded. Every variant names the file; parse errors carry RON's line
/// and column, semantic errors the entity (or material) and field.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    Io {
        path: PathBuf,
        message: String,
    },
    Parse {
        path: PathBuf,
        line: usize,
        col: usize,
        message: String,
    },
    Invalid {
        path: PathBuf,
        location: String,
        field: String,
        message: String,
    },
    /// A glTF file (rendered directly or placed by the scene) that cannot be imported.
    Gltf(crate::gltf::GltfError),
}

impl SceneError {
    pub(crate) fn invalid(
        path: &std::path::Path,
        location: String,
        field: &str,
        message: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid { path: path.to_owned(), location, field: field.to_owned(), message: message.into() }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Io { path, message } => write!(f, "{}: {message}", path.display()),
            SceneError::Parse { path, line, col, message } => write!(f, "{}:{line}:{col}: {message}", path.display()),
            SceneError::Invalid { path, location, field, message } => {
                write!(f, "{}: {location}, field `{field}`: {message}", path.display())
            }
            SceneError::Gltf(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SceneError {}
