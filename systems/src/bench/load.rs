//! `candela bench load FILE`: how long a file takes from disk to a world ready to render — a
//! glTF file imported and spawned with its camera and lights (`engine_for_scene_file`), a RON
//! scene loaded, or a PLY/OBJ mesh read into a `Mesh` — and the process's peak resident memory
//! after loading it (Linux's `VmHWM`; the process's own footprint, some 10 MiB, included). One
//! file per process, so the peak is that file's.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use super::{display_name, median};
use crate::Error;

#[derive(Clone, Debug)]
pub struct LoadBench {
    pub file: PathBuf,
    pub runs: usize,
}

#[derive(Clone, Debug, Serialize)]
pub struct LoadBenchResult {
    pub file: String,
    pub runs: usize,
    pub ms_median: f64,
    pub ms_min: f64,
    /// Triangles of every mesh asset loaded (instances counted once).
    pub triangles: usize,
    /// Peak resident memory of the process, MiB (`None` where /proc is not there).
    pub peak_mib: Option<f64>,
}

/// Loads `file` once; its triangle count.
fn load(file: &Path) -> Result<usize, Error> {
    let ext = file.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    if ext == "ply" || ext == "obj" {
        let mesh = candela_engine::mesh::load_mesh_file(file)
            .map_err(|e| Error::Invalid(format!("{}: {e}", file.display())))?;
        return Ok(mesh.triangles().len());
    }
    let engine = crate::engine_for_scene_file(file)?;
    let meshes = engine.world().resource::<candela_engine::assets::Assets<candela_engine::mesh::Mesh>>();
    Ok(meshes.iter().map(|(_, m)| m.triangles().len()).sum())
}

/// The process's peak resident set, MiB.
fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

pub fn run_load_bench(bench: &LoadBench) -> Result<LoadBenchResult, Error> {
    let mut times = Vec::with_capacity(bench.runs);
    let mut triangles = 0;
    for _ in 0..bench.runs.max(1) {
        let start = Instant::now();
        triangles = load(&bench.file)?;
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let ms_min = times.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(LoadBenchResult {
        file: display_name(&bench.file),
        runs: times.len(),
        ms_median: median(&mut times),
        ms_min,
        triangles,
        peak_mib: peak_mib(),
    })
}
