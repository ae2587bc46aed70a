//! Where passes run. `Backend` is a closed set: the CPU, a rayon thread pool of a chosen size
//! that passes install so `--threads N` bounds every parallel loop, and wgpu, a device on one
//! adapter beside such a pool. Every pass's `PassInfo::backends` lists where it has an
//! implementation, and the frame plan says which one runs it: a pass with no GPU implementation
//! runs on the pool of a wgpu backend.

mod cpu;
pub mod gpu;
mod readback;

use std::sync::Arc;

use bevy_ecs::resource::Resource;

pub use cpu::CpuBackend;
pub use gpu::{AdapterSummary, DeviceState, GpuContext, GpuError, GpuExclusive};
pub use readback::Readback;

/// The backend the frame's passes run on.
#[derive(Resource, Clone, Debug)]
pub enum Backend {
    Cpu(CpuBackend),
    Wgpu { cpu: CpuBackend, gpu: Arc<GpuContext> },
}

/// Which backend a run asks for (`--backend`, a scene's `backend:`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
pub enum BackendChoice {
    #[default]
    Cpu,
    Wgpu,
    /// A hardware GPU if one is found, else the CPU.
    Auto,
}

impl BackendChoice {
    pub fn from_name(name: &str) -> Option<BackendChoice> {
        match name {
            "cpu" => Some(BackendChoice::Cpu),
            "wgpu" => Some(BackendChoice::Wgpu),
            "auto" => Some(BackendChoice::Auto),
            _ => None,
        }
    }
}

/// A backend made for a choice, and what the choice came to (for `auto`: the fallback, said).
#[derive(Debug)]
pub struct ChosenBackend {
    pub backend: Backend,
    /// Set when `auto` fell back to the CPU: why.
    pub note: Option<String>,
}

impl Backend {
    /// The CPU backend on `threads` threads (0: one per logical core).
    pub fn cpu(threads: usize) -> Result<Backend, rayon::ThreadPoolBuildError> {
        Ok(Backend::Cpu(CpuBackend::new(threads)?))
    }

    /// The wgpu backend on `gpu`, with a pool of `threads` for the passes that stay on the CPU.
    pub fn wgpu(threads: usize, gpu: Arc<GpuContext>) -> Result<Backend, rayon::ThreadPoolBuildError> {
        Ok(Backend::Wgpu { cpu: CpuBackend::new(threads)?, gpu })
    }

    /// The backend `choice` names: `wgpu` on the preferred adapter (hardware first) or an error,
    /// `auto` on a hardware GPU or else the CPU with a note.
    pub fn choose(choice: BackendChoice, threads: usize) -> Result<ChosenBackend, BackendError> {
        let threads_failed = |e: rayon::ThreadPoolBuildError| BackendError::Threads(e.to_string());
        let cpu = || Backend::cpu(threads).map_err(threads_failed);
        let on = |gpu: GpuContext| {
            let backend = Backend::wgpu(threads, Arc::new(gpu)).map_err(threads_failed)?;
            Ok(ChosenBackend { backend, note: None })
        };
        match choice {
            BackendChoice::Cpu => Ok(ChosenBackend { backend: cpu()?, note: None }),
            BackendChoice::Wgpu => on(GpuContext::any()?),
            BackendChoice::Auto => match GpuContext::hardware() {
                Some(Ok(mut gpu)) => {
                    gpu.adapts = true;
                    on(gpu)
                }
                Some(Err(e)) => Ok(ChosenBackend {
                    backend: cpu()?,
                    note: Some(format!("--backend auto: the hardware GPU failed ({e}); running on the CPU")),
                }),
                None => Ok(ChosenBackend {
                    backend: cpu()?,
                    note: Some("--backend auto: no hardware GPU was found; running on the CPU".into()),
                }),
            },
        }
    }

    /// The GPU device, on the wgpu backend.
    pub fn gpu(&self) -> Option<&Arc<GpuContext>> {
        match self {
            Backend::Cpu(_) => None,
            Backend::Wgpu { gpu, .. } => Some(gpu),
        }
    }

    /// The thread pool that CPU work runs on (every backend has one: passes without a GPU
    /// implementation, and the host side of those with one, run there).
    pub fn cpu_pool(&self) -> &CpuBackend {
        match self {
            Backend::Cpu(cpu) | Backend::Wgpu { cpu, .. } => cpu,
        }
    }

    pub fn threads(&self) -> usize {
        self.cpu_pool().threads()
    }

    /// Runs `f` inside the CPU pool: rayon calls within use its threads.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.cpu_pool().install(f)
    }

    pub fn kind(&self) -> BackendKind {
        match self {
            Backend::Cpu(_) => BackendKind::Cpu,
            Backend::Wgpu { .. } => BackendKind::Wgpu,
        }
    }
}

impl std::fmt::Display for Backend {
    /// `cpu`, or `wgpu on <adapter>`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Backend::Cpu(_) => f.write_str("cpu"),
            Backend::Wgpu { gpu, .. } => write!(f, "wgpu on {}", gpu.summary),
        }
    }
}

/// Which backend, without its state: what plans and reports record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    Cpu,
    Wgpu,
}

impl BackendKind {
    pub const fn name(self) -> &'static str {
        match self {
            BackendKind::Cpu => "cpu",
            BackendKind::Wgpu => "wgpu",
        }
    }
}

impl std::fmt::Display for BackendKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a backend could not be made.
#[derive(Debug, thiserror::Error)]
pub enum BackendError {
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error("the thread pool could not be built: {0}")]
    Threads(String),
}
