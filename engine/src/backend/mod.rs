//! Where passes run. The CPU backend is a rayon thread pool of a chosen size; passes install it
//! so `--threads N` bounds every parallel loop. (The wgpu backend joins it later.)

use std::sync::Arc;

use bevy_ecs::resource::Resource;

#[derive(Resource, Clone, Debug)]
pub struct CpuBackend {
    pool: Arc<rayon::ThreadPool>,
}

impl CpuBackend {
    /// `threads = 0` picks rayon's default (one per logical core).
    pub fn new(threads: usize) -> Result<CpuBackend, rayon::ThreadPoolBuildError> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
        Ok(CpuBackend { pool: Arc::new(pool) })
    }

    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Runs `f` inside the pool: rayon calls within use its threads.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        self.pool.install(f)
    }
}
