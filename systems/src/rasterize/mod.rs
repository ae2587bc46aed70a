//! Rasterization kernels shared by every pass that rasterizes (`raster` for colour, `shadow` for
//! depth), so coverage, clipping and job order agree exactly between them and neither pass
//! imports the other: homogeneous clipping (`clip`), fixed-point edge functions with the
//! top-left fill rule (`edge`), the standard MSAA sample patterns (`msaa`) and the fixed-size
//! triangle jobs (`chunk`). Plain functions over plain data; the GPU backend's shaders mirror
//! them.

pub mod chunk;
pub mod clip;
pub mod edge;
pub mod msaa;
