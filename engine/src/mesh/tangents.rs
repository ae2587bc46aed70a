//! Vertex tangents for normal maps: MikkTSpace (Mikkelsen 2008, `bevy_mikktspace`), the
//! convention normal-map bakers and glTF use, so a map baked elsewhere shades as it was baked.
//! A tangent is (t.xyz, w): the unit tangent along +u and the sign of the bitangent, b = w·(n × t),
//! which points up the image (−v: Candela's and glTF's v runs down it), the way a normal map's
//! green channel does; w = −1 where the uvs are mirrored. MikkTSpace's bitangent follows +v of
//! the uvs it is given, so it is given (u, 1 − v), as the tools that bake glTF maps (Blender's
//! v runs up) see them.

use glam::{Vec2, Vec3, Vec4};

/// What MikkTSpace reads and writes: one mesh's triangles, and a tangent per vertex.
struct Geometry<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    triangles: &'a [[u32; 3]],
    tangents: Vec<Vec4>,
}

impl bevy_mikktspace::Geometry for Geometry<'_> {
    fn num_faces(&self) -> usize {
        self.triangles.len()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.triangles[face][vert] as usize].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.triangles[face][vert] as usize].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.uvs[self.triangles[face][vert] as usize];
        [uv.x, 1.0 - uv.y]
    }
    /// MikkTSpace gives each triangle corner its tangent; corners of one vertex agree unless
    /// the vertex sits where the tangent frame splits (a uv seam a mesh did not split), and
    /// there the last corner's is kept, as Bevy does. A corner it finds none for (a
    /// degenerate triangle alone) keeps the fallback.
    fn set_tangent(&mut self, tangent: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        if let Some(t) = tangent {
            self.tangents[self.triangles[face][vert] as usize] = Vec4::from_array(t.tangent_encoded());
        }
    }
}

/// MikkTSpace tangents of a mesh with uvs; `fallback_tangents` where it finds none.
pub fn mikktspace_tangents(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], triangles: &[[u32; 3]]) -> Vec<Vec4> {
    let mut geometry = Geometry { positions, normals, uvs, triangles, tangents: fallback_tangents(normals) };
    // The crate's error type has no values: generation cannot fail.
    let _ = bevy_mikktspace::generate_tangents(&mut geometry);
    geometry.tangents
}

/// Tangents for a mesh without uvs (a normal map on it reads one texel everywhere): any unit
/// vector perpendicular to the normal, w = 1.
pub fn fallback_tangents(normals: &[Vec3]) -> Vec<Vec4> {
    normals.iter().map(|n| n.any_orthonormal_vector().extend(1.0)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the unit quad (u along +x, v down −y, normal +z) the tangent is +x and the bitangent
    /// +y, up the image (w = 1); with u mirrored the tangent is −x and the bitangent keeps its
    /// direction (w = −1).
    #[test]
    fn the_quads_tangent_runs_along_u_and_mirroring_flips_its_sign() {
        let quad = crate::mesh::quad();
        let t = mikktspace_tangents(quad.positions(), quad.normals(), quad.uvs(), quad.triangles());
        for (t, n) in t.iter().zip(quad.normals()) {
            assert!(t.truncate().abs_diff_eq(Vec3::X, 1e-6), "{t}");
            assert!(t.w == 1.0 && (t.w * n.cross(t.truncate())).abs_diff_eq(Vec3::Y, 1e-6), "{t}");
        }
        let mirrored: Vec<Vec2> = quad.uvs().iter().map(|uv| Vec2::new(1.0 - uv.x, uv.y)).collect();
        let m = mikktspace_tangents(quad.positions(), quad.normals(), &mirrored, quad.triangles());
        for (t, n) in m.iter().zip(quad.normals()) {
            assert!(t.truncate().abs_diff_eq(-Vec3::X, 1e-6), "{t}");
            assert!(t.w == -1.0 && (t.w * n.cross(t.truncate())).abs_diff_eq(Vec3::Y, 1e-6), "{t}");
        }
    }
}
