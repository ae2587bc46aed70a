//! Random numbers and the warps that turn them into directions and points. Every random number
//! comes from a counter-based generator keyed by (seed, pixel, sample, dimension), so a frame is
//! bit-identical across runs and thread counts.

mod alias;
pub mod chi2;
mod distribution2d;
mod hammersley;
mod rng;
mod sampler;
pub mod warp;

pub use alias::AliasTable;
pub use distribution2d::{DISTRIBUTION2D_WGSL, Distribution2D};
pub use hammersley::hammersley;
pub use rng::{RNG_WGSL, hash_key, unit_float};
pub use sampler::{PixelSampler, SAMPLER_WGSL, SamplerKind};
