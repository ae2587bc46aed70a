//! What can go wrong in `candela-systems`' library calls (render jobs, compare, sweep, the
//! benchmarks), as one enum: callers match on the kind, and every message names the file,
//! entity or option it is about. Errors inside a frame (a failed image write) are recorded by
//! the pass instead, so the frame and everything already computed survive.

use std::path::{Path, PathBuf};

use candela_engine::frame::PassId;
use candela_engine::image::ImageWriteError;
use candela_engine::mesh::MeshLoadError;
use candela_engine::scene::SceneError;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Mesh(#[from] MeshLoadError),
    #[error(transparent)]
    Image(#[from] ImageWriteError),
    #[error(transparent)]
    Backend(#[from] candela_engine::backend::BackendError),
    #[error("cannot start the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: the scene has no camera", .0.display())]
    NoCamera(PathBuf),
    #[error("{}: no camera is named '{name}'", scene.display())]
    NoSuchCamera { scene: PathBuf, name: String },
    /// A pass whose result was asked for did not run (the scene or the mode skips it).
    #[error("the {0} pass did not run")]
    PassDidNotRun(PassId),
    /// Passes of a frame failed (each message names its pass and what failed, e.g. a feature
    /// the chosen backend lacks): the frame is incomplete, so nothing is reported as its result.
    #[error("{}", .0.join("\n"))]
    Passes(Vec<String>),
    /// A frame's output pass failed to write some files (each message names its file).
    #[error("{}", .0.join("\n"))]
    Output(Vec<String>),
    /// The render's memory estimate (`memory::MemoryEstimate`) exceeds what the machine has.
    #[error(
        "this render needs about {} but {} are available; the largest part: {largest}",
        crate::memory::gib(*needed),
        crate::memory::gib(*available)
    )]
    OutOfMemory { needed: u64, available: u64, largest: String },
    #[error("cannot draw the plot: {0}")]
    Plot(String),
    /// A request that cannot be carried out as given: an option or knob value, or a
    /// combination of them; the message names it and what would be valid.
    #[error("{0}")]
    Invalid(String),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// For `map_err`: an I/O failure on `path`.
    pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
        move |source| Error::Io { path: path.to_path_buf(), source }
    }
}

impl Error {
    /// `Err(Passes)` if any pass of the frame `report` describes failed.
    pub fn from_report(report: &candela_engine::frame::FrameReport) -> Result<(), Error> {
        if report.errors.is_empty() { Ok(()) } else { Err(Error::Passes(report.errors.clone())) }
    }
}
