//! Geometric helpers, thin over `glam`.

mod aabb;
mod bump;
mod frame;
mod frustum;
mod jitter;
mod normal_map;
mod placement;
mod projection;

pub use aabb::Aabb;
pub use bump::{bumped_normal, dual_basis, plane_gradient};
pub use frame::ShadingFrame;
pub use frustum::Frustum;
pub use jitter::{JITTER_PERIOD, halton, jitter, jittered};
pub use normal_map::{HORIZON_COSINE, above_horizon, mapped_normal};
pub use placement::{flattens, mirrors, placed_winding};
pub use projection::{orthographic_reversed_z, perspective_reversed_z};
