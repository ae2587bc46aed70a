//! A mesh primitive as a `Mesh`: positions, normals, tangents, both uv sets and `COLOR_0`, from
//! float or (normalized) integer accessors; triangle lists, strips and fans, indexed or not.
//! Points and lines are skipped by name. Without normals a primitive is drawn flat, as glTF
//! asks: its triangles are split apart so that each vertex's normal is its face's. Tangents the
//! file lacks are made by MikkTSpace when a normal map first needs them (`Mesh::tangents`).

use glam::{Vec2, Vec3, Vec4};
use gltf::mesh::{Mode, Semantic};

use super::accessor::Buffers;
use super::error::{GltfError, element};
use super::report::GltfReport;
use crate::mesh::Mesh;

/// The triangles of `mode` over the index list `v` (glTF 2.0 §3.7.2.1's definitions: a strip's
/// triangle i is (vᵢ, vᵢ₊₁₊ᵢ﹪₂, vᵢ₊₂₋ᵢ﹪₂), a fan's (vᵢ₊₁, vᵢ₊₂, v₀)), or why not.
fn triangles(mode: Mode, v: &[u32]) -> Result<Vec<[u32; 3]>, String> {
    match mode {
        Mode::Triangles if !v.len().is_multiple_of(3) => {
            Err(format!("{} indices is not a whole number of triangles", v.len()))
        }
        Mode::Triangles => Ok(v.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()),
        Mode::TriangleStrip => {
            Ok((0..v.len().saturating_sub(2)).map(|i| [v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]]).collect())
        }
        Mode::TriangleFan => Ok((0..v.len().saturating_sub(2)).map(|i| [v[i + 1], v[i + 2], v[0]]).collect()),
        _ => Err(format!("mode {mode:?} is not triangles")),
    }
}

/// Whether a mode draws triangles (points and lines are skipped).
pub(super) fn draws_triangles(mode: Mode) -> bool {
    matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan)
}

/// Primitive `p` of `mesh` as a mesh.
pub(super) fn primitive(
    buffers: &Buffers,
    mesh: &gltf::Mesh,
    p: &gltf::Primitive,
    report: &mut GltfReport,
) -> Result<Mesh, GltfError> {
    let what = format!("{} primitive {}", element("mesh", mesh.index(), mesh.name()), p.index());
    let err = |message: String| GltfError::new(buffers.path, &what, message);
    // Validation has made sure POSITION is there.
    let position = p.get(&Semantic::Positions).ok_or_else(|| err("has no POSITION".into()))?;
    let (positions, _) = buffers.floats(&position, "POSITION", &[3])?;
    let positions: Vec<Vec3> = positions.chunks_exact(3).map(Vec3::from_slice).collect();
    let n = positions.len();
    // Every other attribute has one element per position.
    let attribute =
        |semantic: Semantic, name: &str, allowed: &[usize]| -> Result<Option<(Vec<f32>, usize)>, GltfError> {
            let Some(a) = p.get(&semantic) else { return Ok(None) };
            let (values, k) = buffers.floats(&a, name, allowed)?;
            if values.len() != n * k {
                let at = element("accessor", a.index(), a.name());
                return Err(GltfError::new(
                    buffers.path,
                    at,
                    format!("{name} has {} elements but POSITION has {n}", values.len() / k),
                ));
            }
            Ok(Some((values, k)))
        };
    let vec2s = |v: Vec<f32>| v.chunks_exact(2).map(Vec2::from_slice).collect::<Vec<_>>();
    let normals = attribute(Semantic::Normals, "NORMAL", &[3])?
        .map(|(v, _)| v.chunks_exact(3).map(Vec3::from_slice).collect::<Vec<_>>());
    let uv0 = attribute(Semantic::TexCoords(0), "TEXCOORD_0", &[2])?.map(|(v, _)| vec2s(v));
    let uv1 = attribute(Semantic::TexCoords(1), "TEXCOORD_1", &[2])?.map(|(v, _)| vec2s(v));
    let tangents = attribute(Semantic::Tangents, "TANGENT", &[4])?
        .map(|(v, _)| v.chunks_exact(4).map(Vec4::from_slice).collect::<Vec<_>>());
    // Colours are linear in glTF; RGB ones are opaque.
    let colors = attribute(Semantic::Colors(0), "COLOR_0", &[3, 4])?.map(|(v, k)| {
        v.chunks_exact(k)
            .map(|c| if k == 3 { Vec4::new(c[0], c[1], c[2], 1.0) } else { Vec4::from_slice(c) })
            .collect::<Vec<_>>()
    });
    for (semantic, _) in p.attributes() {
        let ignored = match &semantic {
            Semantic::TexCoords(k) if *k >= 2 => Some(format!("TEXCOORD_{k} (two uv sets are read)")),
            Semantic::Colors(k) if *k >= 1 => Some(format!("COLOR_{k} (COLOR_0 is read)")),
            Semantic::Joints(_) | Semantic::Weights(_) => Some("skin weights (skins are not supported)".into()),
            Semantic::Extras(name) => Some(format!("the application attribute {name}")),
            _ => None,
        };
        if let Some(ignored) = ignored {
            report.skip(format!("{what}: {ignored} ignored"));
        }
    }
    if p.morph_targets().len() > 0 {
        report.skip(format!("{what}: morph targets ignored (drawn at their base shape)"));
    }
    let indices = match p.indices() {
        Some(a) => {
            let indices = buffers.indices(&a)?;
            if let Some((i, &v)) = indices.iter().enumerate().find(|(_, v)| **v as usize >= n) {
                let at = element("accessor", a.index(), a.name());
                return Err(GltfError::new(
                    buffers.path,
                    at,
                    format!("index {i} is {v}, not below the vertex count {n}"),
                ));
            }
            indices
        }
        None => (0..n as u32).collect(),
    };
    let mut triangles = triangles(p.mode(), &indices).map_err(err)?;
    let mut attributes = Attributes { positions, normals, uv0, uv1, tangents, colors };
    if attributes.normals.is_none() {
        // Flat shading: unshared vertices, whose area-weighted normal is their one face's.
        attributes = attributes.split(&triangles);
        triangles = (0..triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    }
    attributes.mesh(triangles).map_err(|e| err(e.to_string()))
}

/// A primitive's vertex data before it becomes a mesh.
struct Attributes {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uv0: Option<Vec<Vec2>>,
    uv1: Option<Vec<Vec2>>,
    tangents: Option<Vec<Vec4>>,
    colors: Option<Vec<Vec4>>,
}

impl Attributes {
    /// Each triangle's own three vertices, in triangle order.
    fn split(self, triangles: &[[u32; 3]]) -> Attributes {
        fn corners<T: Copy>(values: &[T], triangles: &[[u32; 3]]) -> Vec<T> {
            triangles.iter().flatten().map(|&i| values[i as usize]).collect()
        }
        let each = |v: &Option<Vec<_>>| v.as_ref().map(|v| corners(v, triangles));
        Attributes {
            positions: corners(&self.positions, triangles),
            normals: self.normals.as_ref().map(|v| corners(v, triangles)),
            uv0: each(&self.uv0),
            uv1: each(&self.uv1),
            tangents: self.tangents.as_ref().map(|v| corners(v, triangles)),
            colors: self.colors.as_ref().map(|v| corners(v, triangles)),
        }
    }

    fn mesh(self, triangles: Vec<[u32; 3]>) -> Result<Mesh, crate::mesh::MeshError> {
        let mut mesh = Mesh::new(self.positions, self.normals, self.uv0, triangles)?;
        if let Some(uv1) = self.uv1 {
            mesh = mesh.with_uv1(uv1)?;
        }
        if let Some(colors) = self.colors {
            mesh = mesh.with_colors(colors)?;
        }
        if let Some(tangents) = self.tangents {
            mesh = mesh.with_tangents(tangents)?;
        }
        Ok(mesh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Strips alternate their winding so every triangle faces the same way; fans pivot on v₀.
    #[test]
    fn strips_and_fans_follow_the_specification() {
        let v = [0, 1, 2, 3, 4];
        assert_eq!(triangles(Mode::TriangleStrip, &v).unwrap(), vec![[0, 1, 2], [1, 3, 2], [2, 3, 4]]);
        assert_eq!(triangles(Mode::TriangleFan, &v).unwrap(), vec![[1, 2, 0], [2, 3, 0], [3, 4, 0]]);
        assert_eq!(triangles(Mode::Triangles, &v[..3]).unwrap(), vec![[0, 1, 2]]);
        assert!(triangles(Mode::Triangles, &v).is_err());
        assert!(triangles(Mode::TriangleStrip, &v[..2]).unwrap().is_empty());
    }
}
