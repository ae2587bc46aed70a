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
        // The test threads share each device: on GL one test at a time uses it, as wgpu's GL
        // backend panics when its context lock is held past 6 s by another thread.
        let _exclusive = gpu.exclusive();
        test(gpu);
    }
}

/// A device of its own on `shared`'s adapter (for a test that destroys it, or that needs
/// smaller `limits` than the adapter's), from a fresh wgpu instance.
pub fn own_device(shared: &GpuContext, limits: Option<wgpu::Limits>) -> Arc<GpuContext> {
    let adapter =
        gpu::adapters().into_iter().find(|a| AdapterSummary::of(a) == shared.summary).expect("the same adapter");
    let limits = limits.unwrap_or_else(|| adapter.limits());
    Arc::new(GpuContext::with_limits(adapter, limits).expect("a second device"))
}

/// Moves `engine` onto `gpu` (all cores for what stays on the CPU).
pub fn use_gpu(engine: &mut Engine, gpu: &Arc<GpuContext>) {
    engine.set_backend(Backend::wgpu(0, gpu.clone()).expect("the thread pool builds"));
}

/// Runs one compute entry point `main` of `source` over `invocations` threads (workgroups of
/// 64) with `inputs` bound as read-only storage buffers 0, 1, … of group 0 and a read-write
/// output buffer of `output_bytes` after them; returns the output. The harness through which
/// WGSL that mirrors Rust is compared with it.
pub fn run_compute(gpu: &GpuContext, source: &str, inputs: &[&[u8]], invocations: u32, output_bytes: u64) -> Vec<u8> {
    run_compute_with(gpu, (source, &[]), inputs, invocations, output_bytes)
}

/// `run_compute` with the shader's pipeline-overridable `constants` set.
pub fn run_compute_with(
    gpu: &GpuContext,
    (source, constants): (&str, &[(&str, f64)]),
    inputs: &[&[u8]],
    invocations: u32,
    output_bytes: u64,
) -> Vec<u8> {
    use wgpu::util::DeviceExt;
    let device = &gpu.device;
    let earlier = gpu.take_uncaptured();
    assert!(earlier.is_empty(), "errors before the harness ran: {earlier:?}");
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("harness"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("harness"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
        cache: None,
    });
    let buffers: Vec<wgpu::Buffer> = inputs
        .iter()
        .map(|bytes| {
            let mut data = bytes.to_vec();
            data.resize(data.len().max(16), 0);
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("input"),
                contents: &data,
                usage: wgpu::BufferUsages::STORAGE,
            })
        })
        .collect();
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("output"),
        size: output_bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("staging"),
        size: output_bytes,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry { binding: i as u32, resource: b.as_entire_binding() })
        .collect();
    entries.push(wgpu::BindGroupEntry { binding: inputs.len() as u32, resource: output.as_entire_binding() });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("harness"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups(invocations.div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, output_bytes);
    gpu.queue.submit([encoder.finish()]);
    let slice = staging.slice(..);
    slice.map_async(wgpu::MapMode::Read, |r| r.expect("the output maps"));
    gpu.wait().expect("the device finishes");
    let bytes = slice.get_mapped_range().expect("mapped").to_vec();
    staging.unmap();
    // An invalid kernel would otherwise leave the output zeroed, silently.
    let errors = gpu.take_uncaptured();
    assert!(errors.is_empty(), "the harness's kernel failed: {errors:?}");
    bytes
}

/// Little-endian f32s of a byte buffer.
pub fn f32s(bytes: &[u8]) -> Vec<f32> {
    bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
}
