//! Where passes run. `Backend` is a closed set: today the CPU, a rayon thread pool of a chosen
//! size that passes install so `--threads N` bounds every parallel loop. The wgpu backend joins
//! as a second variant; every pass's `PassInfo::backends` lists where it has an implementation,
//! and the frame plan says which one runs it.

mod cpu;

use bevy_ecs::resource::Resource;

pub use cpu::CpuBackend;

/// The backend the frame's passes run on.
#[derive(Resource, Clone, Debug)]
pub enum Backend {
    Cpu(CpuBackend),
}

impl Backend {
    /// The CPU backend on `threads` threads (0: one per logical core).
    pub fn cpu(threads: usize) -> Result<Backend, rayon::ThreadPoolBuildError> {
        Ok(Backend::Cpu(CpuBackend::new(threads)?))
    }

    /// The thread pool that CPU work runs on (every backend has one: passes without a GPU
    /// implementation, and the host side of those with one, run there).
    pub fn cpu_pool(&self) -> &CpuBackend {
        match self {
            Backend::Cpu(cpu) => cpu,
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
        }
    }
}

/// Which backend, without its state: what plans and reports record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    Cpu,
}

impl BackendKind {
    pub const fn name(self) -> &'static str {
        match self {
            BackendKind::Cpu => "cpu",
        }
    }
}

impl std::fmt::Display for BackendKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
