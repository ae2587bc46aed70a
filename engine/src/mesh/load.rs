//! PLY and OBJ loading through maintained crates (`ply-rs-bw`, `tobj`). Polygons are fanned into
//! triangles; missing normals become area-weighted smooth normals.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};
use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{Property, PropertyAccess, PropertyAccessResult};

use super::{Mesh, MeshError};
use crate::texture::ColorSpace;

#[derive(Debug, thiserror::Error)]
pub enum MeshLoadError {
    #[error("{path}: cannot open: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: not a readable PLY file: {message}")]
    Ply { path: PathBuf, message: String },
    #[error("{path}: not a readable OBJ file: {message}")]
    Obj { path: PathBuf, message: String },
    #[error("{path}: {source}")]
    Invalid { path: PathBuf, source: MeshError },
    #[error("{path}: unknown mesh file extension (expected .ply or .obj)")]
    UnknownFormat { path: PathBuf },
}

/// Loads a `.ply` or `.obj` file (chosen by extension, case-insensitive).
pub fn load_mesh_file(path: &Path) -> Result<Mesh, MeshLoadError> {
    format_of(path)?;
    let bytes = std::fs::read(path).map_err(|source| MeshLoadError::Io { path: path.to_owned(), source })?;
    read_mesh(path, &bytes)
}

/// The mesh in `bytes`, in the format `path`'s extension names (`path` also names the file in
/// errors). What `load_mesh_file` does after reading the file; the fuzz targets call it.
pub fn read_mesh(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshLoadError> {
    match format_of(path)? {
        MeshFormat::Ply => read_ply(path, bytes),
        MeshFormat::Obj => read_obj(path, bytes),
    }
}

enum MeshFormat {
    Ply,
    Obj,
}

fn format_of(path: &Path) -> Result<MeshFormat, MeshLoadError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("ply") => Ok(MeshFormat::Ply),
        Some("obj") => Ok(MeshFormat::Obj),
        _ => Err(MeshLoadError::UnknownFormat { path: path.to_owned() }),
    }
}

#[derive(Default)]
struct PlyVertex {
    position: Vec3,
    normal: Vec3,
    uv: Vec2,
    /// RGBA as read: RGB as 8-bit codes (display values, sRGB-decoded below) or floats (linear);
    /// alpha in [0, 1] (8-bit codes divided by 255 here).
    color: Vec4,
    color_bytes: bool,
    has_normal: bool,
    has_uv: bool,
    has_color: bool,
}

fn scalar(p: &Property) -> Option<f32> {
    Some(match *p {
        Property::Float(v) => v,
        Property::Double(v) => v as f32,
        Property::Char(v) => v as f32,
        Property::UChar(v) => v as f32,
        Property::Short(v) => v as f32,
        Property::UShort(v) => v as f32,
        Property::Int(v) => v as f32,
        Property::UInt(v) => v as f32,
        _ => return None,
    })
}

impl PropertyAccess for PlyVertex {
    fn new() -> Self {
        PlyVertex::default()
    }
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        let Some(v) = scalar(&property) else {
            return PropertyAccessResult::Ignored;
        };
        match name {
            "x" => self.position.x = v,
            "y" => self.position.y = v,
            "z" => self.position.z = v,
            "nx" | "ny" | "nz" => {
                self.has_normal = true;
                match name {
                    "nx" => self.normal.x = v,
                    "ny" => self.normal.y = v,
                    _ => self.normal.z = v,
                }
            }
            "u" | "s" | "texture_u" => (self.uv.x, self.has_uv) = (v, true),
            "v" | "t" | "texture_v" => (self.uv.y, self.has_uv) = (v, true),
            "red" | "green" | "blue" | "alpha" => {
                let channel = ["red", "green", "blue", "alpha"].iter().position(|c| *c == name).expect("a colour");
                if !self.has_color {
                    self.color = Vec4::new(0.0, 0.0, 0.0, 1.0);
                }
                let bytes = matches!(property, Property::UChar(_));
                self.color[channel] = if channel == 3 && bytes { v / 255.0 } else { v };
                self.color_bytes = bytes;
                self.has_color = true;
            }
            _ => return PropertyAccessResult::Ignored,
        }
        PropertyAccessResult::Set
    }
}

#[derive(Default)]
struct PlyFace {
    indices: Vec<i64>,
}

impl PropertyAccess for PlyFace {
    fn new() -> Self {
        PlyFace::default()
    }
    fn set_property(&mut self, name: &str, property: Property) -> PropertyAccessResult {
        if name != "vertex_indices" && name != "vertex_index" {
            return PropertyAccessResult::Ignored;
        }
        self.indices = match property {
            Property::ListChar(v) => v.into_iter().map(i64::from).collect(),
            Property::ListUChar(v) => v.into_iter().map(i64::from).collect(),
            Property::ListShort(v) => v.into_iter().map(i64::from).collect(),
            Property::ListUShort(v) => v.into_iter().map(i64::from).collect(),
            Property::ListInt(v) => v.into_iter().map(i64::from).collect(),
            Property::ListUInt(v) => v.into_iter().map(i64::from).collect(),
            _ => return PropertyAccessResult::UnsupportedType,
        };
        PropertyAccessResult::Set
    }
}

/// Any element we do not use (e.g. edges) is read and dropped so the payload stays in sync.
struct Ignored;
impl PropertyAccess for Ignored {
    fn new() -> Self {
        Ignored
    }
}

fn read_ply(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshLoadError> {
    let ply_error =
        |e: ply_rs_bw::parser::ParseError| MeshLoadError::Ply { path: path.to_owned(), message: e.to_string() };
    let mut reader = Reader::new(bytes);
    let header = Parser::<PlyVertex>::new().read_header(&mut reader).map_err(ply_error)?;
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for element in header.elements.values() {
        match element.name.as_str() {
            "vertex" => {
                vertices = Parser::<PlyVertex>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(ply_error)?;
            }
            "face" => {
                faces = Parser::<PlyFace>::new()
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(ply_error)?;
            }
            _ => {
                Parser::<Ignored>::new().read_payload_for_element(&mut reader, element, &header).map_err(ply_error)?;
            }
        }
    }
    let mut triangles = Vec::with_capacity(faces.len());
    for (f, face) in faces.iter().enumerate() {
        let index = |i: i64| {
            u32::try_from(i).map_err(|_| MeshLoadError::Ply {
                path: path.to_owned(),
                message: format!("face {f} has the negative or huge vertex index {i}"),
            })
        };
        if face.indices.len() < 3 {
            continue; // A point or an edge: nothing to draw.
        }
        let first = index(face.indices[0])?;
        for pair in face.indices[1..].windows(2) {
            triangles.push([first, index(pair[0])?, index(pair[1])?]);
        }
    }
    let normals = vertices.iter().all(|v| v.has_normal).then(|| vertices.iter().map(|v| v.normal).collect());
    let uvs = vertices.iter().all(|v| v.has_uv).then(|| vertices.iter().map(|v| v.uv).collect());
    let positions = vertices.iter().map(|v| v.position).collect();
    let invalid = |source| MeshLoadError::Invalid { path: path.to_owned(), source };
    let mesh = Mesh::new(positions, normals, uvs, triangles).map_err(invalid)?;
    if !vertices.iter().all(|v| v.has_color) {
        return Ok(mesh);
    }
    // 8-bit colours are display (sRGB) values, as PLY writers store them; alpha is linear.
    let linear = |v: &PlyVertex| {
        if !v.color_bytes {
            return v.color;
        }
        let code = |x: f32| ColorSpace::Srgb.decode8(x as u8);
        Vec4::new(code(v.color.x), code(v.color.y), code(v.color.z), v.color.w)
    };
    mesh.with_colors(vertices.iter().map(linear).collect()).map_err(invalid)
}

fn read_obj(path: &Path, bytes: &[u8]) -> Result<Mesh, MeshLoadError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| MeshLoadError::Obj { path: path.to_owned(), message: format!("not UTF-8 text: {e}") })?;
    super::obj_lines::check_lines(path, text)?;
    let options = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    // Materials (`mtllib`) are not read: a mesh's material comes from the scene.
    let (models, _materials) =
        tobj::load_obj_buf(&mut std::io::BufReader::new(bytes), &options, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| MeshLoadError::Obj { path: path.to_owned(), message: e.to_string() })?;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    let mut triangles = Vec::new();
    // A file may mix `v`, `v/vt`, `v//vn` and `v/vt/vn` faces; tobj then returns normals or uvs
    // for only some vertices (shorter arrays that no longer line up with the positions). An
    // attribute counts only where every vertex of every model has it; otherwise normals are
    // computed and uvs are zero, as for a file without them.
    let complete =
        |m: &tobj::Model, per_vertex: usize, len: usize| len > 0 && len * 3 == m.mesh.positions.len() * per_vertex;
    let all_have_normals = models.iter().all(|m| complete(m, 3, m.mesh.normals.len()));
    let all_have_uvs = models.iter().all(|m| complete(m, 2, m.mesh.texcoords.len()));
    for model in &models {
        let mesh = &model.mesh;
        let base = positions.len() as u32;
        positions.extend(mesh.positions.chunks_exact(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        if all_have_normals {
            normals.extend(mesh.normals.chunks_exact(3).map(|n| Vec3::new(n[0], n[1], n[2])));
        }
        if all_have_uvs {
            uvs.extend(mesh.texcoords.chunks_exact(2).map(|t| Vec2::new(t[0], t[1])));
        }
        triangles.extend(mesh.indices.chunks_exact(3).map(|t| [base + t[0], base + t[1], base + t[2]]));
    }
    Mesh::new(positions, all_have_normals.then_some(normals), all_have_uvs.then_some(uvs), triangles)
        .map_err(|source| MeshLoadError::Invalid { path: path.to_owned(), source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_ply_quad_is_fanned_and_obj_triangle_loads() {
        let dir = std::env::temp_dir().join(format!("candela-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ply = dir.join("quad.ply");
        std::fs::write(
            &ply,
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
             element face 1\nproperty list uchar int vertex_indices\nend_header\n\
             0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
        )
        .unwrap();
        let m = load_mesh_file(&ply).unwrap();
        assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.normals()[0], Vec3::Z);

        let obj = dir.join("tri.obj");
        std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        assert_eq!(load_mesh_file(&obj).unwrap().triangles().len(), 1);

        let bad = dir.join("bad.ply");
        std::fs::write(&bad, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\nnot-a-number\n")
            .unwrap();
        assert!(matches!(load_mesh_file(&bad), Err(MeshLoadError::Ply { .. })));
        assert!(matches!(load_mesh_file(&dir.join("x.stl")), Err(MeshLoadError::UnknownFormat { .. })));
    }

    /// PLY's 8-bit colours are display values (sRGB-decoded: 188 reads 0.5029), alpha codes
    /// over 255; float colours are linear as they are; a mesh without them is white.
    #[test]
    fn ply_vertex_colours_are_read_linear() {
        let dir = std::env::temp_dir().join(format!("candela-mesh-colour-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let header = |kind: &str, alpha: bool| {
            format!(
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                 property {kind} red\nproperty {kind} green\nproperty {kind} blue\n{}\
                 element face 1\nproperty list uchar int vertex_indices\nend_header\n",
                if alpha { format!("property {kind} alpha\n") } else { String::new() }
            )
        };
        let bytes = dir.join("bytes.ply");
        std::fs::write(
            &bytes,
            header("uchar", true) + "0 0 0 188 0 255 51\n1 0 0 0 0 0 255\n0 1 0 255 255 255 0\n3 0 1 2\n",
        )
        .unwrap();
        let m = load_mesh_file(&bytes).unwrap();
        let c = m.colors().expect("colours");
        assert!((c[0].x - 0.502886).abs() < 1e-5 && c[0].y == 0.0 && c[0].z == 1.0 && c[0].w == 0.2, "{}", c[0]);
        let floats = dir.join("floats.ply");
        std::fs::write(&floats, header("float", false) + "0 0 0 0.25 0.5 2\n1 0 0 0 0 0\n0 1 0 1 1 1\n3 0 1 2\n")
            .unwrap();
        assert_eq!(load_mesh_file(&floats).unwrap().color(0), Vec4::new(0.25, 0.5, 2.0, 1.0));
        assert_eq!(crate::mesh::quad().color(2), Vec4::ONE);
    }
}
