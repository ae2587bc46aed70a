//! Geometric helpers, thin over `glam`.

mod aabb;
mod frame;
mod frustum;
mod projection;

pub use aabb::Aabb;
pub use frame::ShadingFrame;
pub use frustum::Frustum;
pub use projection::{orthographic_reversed_z, perspective_reversed_z};
