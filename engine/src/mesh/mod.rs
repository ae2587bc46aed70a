//! Triangle meshes: the data, the built-in primitives and the file loaders.

pub mod gpu;
mod load;
mod obj_lines;
mod primitives;
mod tangents;
mod triangle_mesh;

pub use load::{MeshLoadError, load_mesh_file, read_mesh};
pub use primitives::{MAX_ICOSPHERE_LEVELS, cube, icosphere, quad, sphere};
pub use triangle_mesh::{AnalyticSphere, Mesh, MeshError, MeshRepairs, uv_pair};
