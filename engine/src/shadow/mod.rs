//! Shadow maps as data, and the lookups that read them: what the shadow pass writes and every
//! pass that shades reads (the CPU rasterizer now, the GPU twin's WGSL is tested against these
//! functions). `view` is one map's geometry and the exact ray behind each texel, `map` the
//! rendered depth and the frame's maps per light, `filter` the hard, PCF and PCSS lookups over
//! plain depth data. Rendering depth and fitting views to lights are the shadow pass's own.

mod filter;
pub mod gpu;
mod map;
mod view;

pub use filter::{LightShadow, MapLayout, cube_face};
pub use map::{DepthMap, DeviceDepth, MapKey, ShadowMaps, decode_depth, encode_depth};
pub use view::{ShadowProjection, ShadowView};
