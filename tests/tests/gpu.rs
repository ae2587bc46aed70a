//! The wgpu backend, on every adapter present: parity with the CPU passes, determinism,
//! failure handling. One test binary, so each adapter's device (and llvmpipe's pipeline
//! compilation) is made once.

#[path = "gpu/parity.rs"]
mod parity;
