//! What the wgpu tests share: every adapter on the machine, one device each per test binary
//! (llvmpipe compiles pipelines per process, so one binary holds the GPU tests and its devices
//! are made once), and the rule for a machine with none.
//!
//! `CANDELA_REQUIRE_GPU` unset: a test with no adapter prints why and passes. `=1`: a missing
//! adapter fails. `=vulkan,gl` (what CI sets): each named API must have an adapter, so CI
//! proves both lavapipe and llvmpipe ran.

use std::sync::{Arc, OnceLock};

use candela_engine::Engine;
use candela_engine::backend::{AdapterSummary, Backend, GpuContext, gpu};

/// The devices of this test binary, one per adapter found, made on first use.
pub fn devices() -> &'static [Arc<GpuContext>] {
    static DEVICES: OnceLock<Vec<Arc<GpuContext>>> = OnceLock::new();
    DEVICES.get_or_init(|| {
        let devices: Vec<Arc<GpuContext>> = gpu::adapters()
            .into_iter()
            .map(|a| {
                let summary = AdapterSummary::of(&a);
                Arc::new(GpuContext::new(a).unwrap_or_else(|e| panic!("{summary}: {e}")))
            })
            .collect();
        check_required(&devices);
        devices
    })
}

fn check_required(devices: &[Arc<GpuContext>]) {
    let Ok(required) = std::env::var("CANDELA_REQUIRE_GPU") else { return };
    let apis: Vec<&str> = devices.iter().map(|d| d.summary.api.as_str()).collect();
    match required.as_str() {
        "" | "0" => {}
        "1" => assert!(!devices.is_empty(), "CANDELA_REQUIRE_GPU=1 but wgpu found no adapter"),
        list => {
            for api in list.split(',').map(str::trim) {
                assert!(apis.contains(&api), "CANDELA_REQUIRE_GPU={list}: no {api} adapter (found {apis:?})");
            }
        }
    }
}

/// Runs `test` once per device; with none, says so (the requirement check has already failed
/// the test where an adapter is required).
pub fn on_every_adapter(name: &str, mut test: impl FnMut(&Arc<GpuContext>)) {
    let devices = devices();
    if devices.is_empty() {
        println!("{name}: skipped, wgpu found no adapter (set CANDELA_REQUIRE_GPU=1 to fail instead)");
    }
    for gpu in devices {
        println!("{name}: on {}", gpu.summary);
        test(gpu);
    }
}

/// Moves `engine` onto `gpu` (all cores for what stays on the CPU).
pub fn use_gpu(engine: &mut Engine, gpu: &Arc<GpuContext>) {
    engine.set_backend(Backend::wgpu(0, gpu.clone()).expect("the thread pool builds"));
}
