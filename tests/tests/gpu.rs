//! The wgpu backend, on every adapter present: parity with the CPU passes, the WGSL twins of
//! Rust math, determinism, failure handling. One test binary, so each adapter's device (and
//! llvmpipe's pipeline compilation) is made once.

#[path = "gpu/bsdf.rs"]
mod bsdf;
#[path = "gpu/environment.rs"]
mod environment;
#[path = "gpu/failures.rs"]
mod failures;
#[path = "gpu/frames.rs"]
mod frames;
#[path = "gpu/gltf.rs"]
mod gltf;
#[path = "gpu/image_based.rs"]
mod image_based;
#[path = "gpu/light_kernels.rs"]
mod light_kernels;
#[path = "gpu/parity.rs"]
mod parity;
#[path = "gpu/post.rs"]
mod post;
#[path = "gpu/random.rs"]
mod random;
#[path = "gpu/rng.rs"]
mod rng;
#[path = "gpu/scatter.rs"]
mod scatter;
#[path = "gpu/shadow_cases.rs"]
mod shadow_cases;
#[path = "gpu/shadow_filter.rs"]
mod shadow_filter;
#[path = "gpu/shadow_maps.rs"]
mod shadow_maps;
#[path = "gpu/textures.rs"]
mod textures;
#[path = "gpu/trace.rs"]
mod trace;
#[path = "gpu/vertex_pool.rs"]
mod vertex_pool;
#[path = "gpu/warp.rs"]
mod warp;
