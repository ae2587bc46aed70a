//! World-space light data, extracted from the ECS once per frame (`SceneLights`), and the
//! radiometry that turns it into light arriving at a surface point. Plain Rust, shared by the
//! raster pass, the shadow pass and the tracer.

mod area;
pub mod cube_map;
mod emission;
mod environment;
pub mod gpu;
pub mod image_based;
mod punctual;
mod scene_lights;

pub use area::{EmissiveTriangle, polygon_projected_solid_angle};
pub use emission::{MAX_SUBDIVISIONS, mean_emission};
pub use environment::{
    ENVIRONMENT_FRAME_WGSL, ENVIRONMENT_WGSL, EnvironmentMap, EnvironmentSampling, MAP_WRAP, PlacedEnvironment,
    direction_to_uv, texel_direction, uv_to_direction,
};
pub use punctual::{Incident, PunctualLight, range_window};
pub use scene_lights::{Emitter, EmitterSphere, EmitterTriangle, Environment, PunctualEntry, SceneLights};
