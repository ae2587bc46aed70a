//! World-space light data, extracted from the ECS each frame, and the radiometry that turns it
//! into light arriving at a surface point. Plain Rust: the raster pass uses it now and the tracer
//! reuses it.

mod area;
mod punctual;

pub use area::{EmissiveTriangle, polygon_projected_solid_angle};
pub use punctual::{Incident, PunctualLight};
