//! # candela-engine
//!
//! The data model and runtime of Candela: ECS components (transforms, cameras, lights, mesh and
//! material handles), typed asset stores, RON scene loading, the per-frame schedule with its plan
//! and report, and the linear film. This crate knows nothing of passes: `candela-systems`
//! registers them as plugins.
//!
//! Conventions (see `DESIGN.md`): right-handed, +Y up, cameras look down −Z; column vectors;
//! radians in code, degrees in RON; linear Rec.709 radiometric RGB; pixel (x, y) covers
//! [x, x+1) × [y, y+1) with row 0 at the top.

pub mod assets;
pub mod backend;
pub mod components;
pub mod frame;
pub mod gltf;
pub mod gpu_bytes;
pub mod image;
pub mod light;
pub mod material;
pub mod math;
pub mod mesh;
pub mod sampling;
pub mod scene;
pub mod shadow;
pub mod texture;
pub mod wgsl;

pub use frame::{Engine, FrameReport, FrameSet, Plugin, SceneFeatures};
