use std::sync::OnceLock;

use glam::{Vec2, Vec3, Vec4};

use super::tangents::{fallback_tangents, mikktspace_tangents};
use crate::math::Aabb;

/// An indexed triangle mesh in its local frame. Front faces wind counter-clockwise seen from the
/// side their normal points to. Invariants (checked by `Mesh::new` and `with_uv1`): one normal
/// and one uv of each set per position, every index in range, every position finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    /// The second uv set (glTF's `TEXCOORD_1`, often a lightmap or occlusion atlas), if the
    /// source has one.
    uvs1: Option<Vec<Vec2>>,
    /// Whether uvs were given (else they are zero, and tangents cannot follow them).
    has_uvs: bool,
    /// Linear RGBA per vertex (glTF's `COLOR_0`, PLY's red, green, blue): they multiply the base
    /// colour.
    colors: Option<Vec<Vec4>>,
    /// Vertex tangents (`mesh::tangents`) the source gave.
    given_tangents: Option<Vec<Vec4>>,
    /// Else, made by MikkTSpace when first asked for (only normal maps need them).
    made_tangents: MadeTangents,
    triangles: Vec<[u32; 3]>,
    aabb: Aabb,
    /// The exact sphere this mesh tessellates, if any: the tracer intersects it analytically.
    analytic_sphere: Option<AnalyticSphere>,
    repairs: MeshRepairs,
}

/// Tangents made from the mesh's own data when first needed: a cache, so not part of what the
/// mesh is (two meshes are equal whether or not either has made them yet).
#[derive(Clone, Debug, Default)]
struct MadeTangents(OnceLock<Vec<Vec4>>);

impl PartialEq for MadeTangents {
    fn eq(&self, _: &MadeTangents) -> bool {
        true
    }
}

/// What `Mesh::new` found wrong in its input and worked around, for the numerical warnings of
/// `candela info` and the frame report.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshRepairs {
    /// Triangles with exactly zero area (a repeated vertex, collinear points): no pass draws them.
    pub zero_area_triangles: u64,
    /// Vertex normals that were zero or not finite, replaced by smooth normals.
    pub normals_replaced: u64,
}

impl MeshRepairs {
    /// (what, how many) for each kind of repair, in a fixed order.
    pub fn warnings(&self) -> [(&'static str, u64); 2] {
        [
            ("triangles with zero area (never drawn)", self.zero_area_triangles),
            ("vertex normals zero or not finite (replaced by smooth normals)", self.normals_replaced),
        ]
    }
}

/// A sphere in the mesh's local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnalyticSphere {
    pub center: Vec3,
    pub radius: f32,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshError {
    #[error("{what} has {got} entries but there are {positions} positions")]
    LengthMismatch { what: &'static str, got: usize, positions: usize },
    #[error("triangle {triangle} refers to vertex {index} but there are {positions} vertices")]
    IndexOutOfRange { triangle: usize, index: u32, positions: usize },
    #[error("vertex {0} has a non-finite coordinate")]
    NonFinite(usize),
    #[error("the mesh has no triangles")]
    Empty,
}

impl Mesh {
    /// Builds a mesh. Missing normals (`None`), and given ones that are zero or not finite, are
    /// computed as area-weighted smooth normals; missing uvs are zero.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Mesh, MeshError> {
        let n = positions.len();
        if triangles.is_empty() {
            return Err(MeshError::Empty);
        }
        if let Some(bad) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinite(bad));
        }
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(MeshError::IndexOutOfRange { triangle: t, index, positions: n });
            }
        }
        let zero_area_triangles = triangles
            .iter()
            .filter(|t| {
                let [a, b, c] = t.map(|i| positions[i as usize]);
                (b - a).cross(c - a) == Vec3::ZERO
            })
            .count() as u64;
        let mut repairs = MeshRepairs { zero_area_triangles, normals_replaced: 0 };
        let normals = match normals {
            Some(normals) if normals.len() != n => {
                return Err(MeshError::LengthMismatch { what: "normals", got: normals.len(), positions: n });
            }
            Some(normals) => {
                // A zero, NaN or infinite normal cannot shade: such vertices take the smooth normal
                // of the triangles around them instead, as if the file had given none.
                // A normal already unit (to 1e-6, f32's rounding of a normalised vector) keeps its
                // bits: normalising is not idempotent in floating point, and a mesh written out
                // and read back must come back the same.
                let unit = |v: Vec3| if (v.length_squared() - 1.0).abs() <= 1e-6 { v } else { v.normalize_or_zero() };
                let mut normals: Vec<Vec3> = normals.into_iter().map(unit).collect();
                repairs.normals_replaced = normals.iter().filter(|n| **n == Vec3::ZERO).count() as u64;
                if repairs.normals_replaced > 0 {
                    let smooth = smooth_normals(&positions, &triangles);
                    for (n, s) in normals.iter_mut().zip(smooth).filter(|(n, _)| **n == Vec3::ZERO) {
                        *n = s;
                    }
                }
                normals
            }
            None => smooth_normals(&positions, &triangles),
        };
        let has_uvs = uvs.is_some();
        let uvs = match uvs {
            Some(uvs) if uvs.len() != n => {
                return Err(MeshError::LengthMismatch { what: "uvs", got: uvs.len(), positions: n });
            }
            Some(uvs) => uvs,
            None => vec![Vec2::ZERO; n],
        };
        let aabb = Aabb::from_points(positions.iter().copied());
        Ok(Mesh {
            positions,
            normals,
            uvs,
            uvs1: None,
            has_uvs,
            colors: None,
            given_tangents: None,
            made_tangents: MadeTangents::default(),
            triangles,
            aabb,
            analytic_sphere: None,
            repairs,
        })
    }

    /// `Ok` when an attribute `what` has `len` entries, one per position.
    fn per_vertex(&self, what: &'static str, len: usize) -> Result<(), MeshError> {
        let positions = self.positions.len();
        if len == positions { Ok(()) } else { Err(MeshError::LengthMismatch { what, got: len, positions }) }
    }

    /// This mesh with a second uv set, one uv per position. A second set is data of the
    /// vertices, which an exact sphere's hits have none of: the mesh stops being traced as its
    /// analytic sphere (and its bounds become its vertices' again).
    pub fn with_uv1(mut self, uvs1: Vec<Vec2>) -> Result<Mesh, MeshError> {
        self.per_vertex("uv set 1", uvs1.len())?;
        self.uvs1 = Some(uvs1);
        self.analytic_sphere = None;
        self.aabb = Aabb::from_points(self.positions.iter().copied());
        Ok(self)
    }

    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }
    /// This mesh with the source's own tangents (xyz and the bitangent's sign, `mesh::tangents`),
    /// one per position; each is made perpendicular to its normal and unit.
    pub fn with_tangents(mut self, tangents: Vec<Vec4>) -> Result<Mesh, MeshError> {
        self.per_vertex("tangents", tangents.len())?;
        let fallback = fallback_tangents(&self.normals);
        let tangents = tangents
            .iter()
            .zip(&self.normals)
            .zip(fallback)
            .map(|((t, n), f)| {
                let along = (t.truncate() - *n * n.dot(t.truncate())).try_normalize();
                along.map_or(f, |a| a.extend(if t.w < 0.0 { -1.0 } else { 1.0 }))
            })
            .collect();
        self.given_tangents = Some(tangents);
        Ok(self)
    }

    /// This mesh with vertex colours (linear RGBA), one per position.
    pub fn with_colors(mut self, colors: Vec<Vec4>) -> Result<Mesh, MeshError> {
        self.per_vertex("colours", colors.len())?;
        self.colors = Some(colors);
        Ok(self)
    }

    /// The vertex colours, if the mesh has them.
    pub fn colors(&self) -> Option<&[Vec4]> {
        self.colors.as_deref()
    }

    /// Vertex `i`'s colour: white without colours.
    pub fn color(&self, i: usize) -> Vec4 {
        self.colors.as_ref().map_or(Vec4::ONE, |c| c[i])
    }

    /// The vertex tangents: the source's, else MikkTSpace's from uv set 0 (made on first call),
    /// else for a mesh without uvs any perpendicular.
    pub fn tangents(&self) -> &[Vec4] {
        if let Some(t) = &self.given_tangents {
            return t;
        }
        self.made_tangents.0.get_or_init(|| {
            if self.has_uvs {
                mikktspace_tangents(&self.positions, &self.normals, &self.uvs, &self.triangles)
            } else {
                fallback_tangents(&self.normals)
            }
        })
    }

    /// Uv set 0.
    pub fn uvs(&self) -> &[Vec2] {
        &self.uvs
    }
    /// Uv set 1, if the mesh has one.
    pub fn uvs1(&self) -> Option<&[Vec2]> {
        self.uvs1.as_deref()
    }
    /// Both uv sets of vertex `i` as renderers interpolate them (`uv_pair`).
    pub fn uv_pair(&self, i: usize) -> Vec4 {
        uv_pair(&self.uvs, self.uvs1.as_deref(), i)
    }
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    pub fn analytic_sphere(&self) -> Option<AnalyticSphere> {
        self.analytic_sphere
    }
    pub fn repairs(&self) -> MeshRepairs {
        self.repairs
    }

    /// Marks this mesh as the tessellation of an exact sphere (its bounds become the sphere's).
    pub fn with_analytic_sphere(mut self, sphere: AnalyticSphere) -> Mesh {
        self.aabb = Aabb { min: sphere.center - sphere.radius, max: sphere.center + sphere.radius };
        self.analytic_sphere = Some(sphere);
        self
    }

    /// Local-space bounds.
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }
}

/// Both uv sets of vertex `i`, (set 0, set 1) in xy and zw: what every renderer interpolates
/// across a triangle. Without a second set the first is repeated (a material reading set 1 of
/// such a mesh is refused when a scene spawns; code that builds worlds itself gets set 0).
pub fn uv_pair(uvs: &[Vec2], uvs1: Option<&[Vec2]>, i: usize) -> Vec4 {
    let (a, b) = (uvs[i], uvs1.map_or(uvs[i], |s| s[i]));
    Vec4::new(a.x, a.y, b.x, b.y)
}

/// Area-weighted vertex normals: the unnormalised face cross product is twice the area times
/// the unit normal, so summing it weights each face by its area.
fn smooth_normals(positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for &[a, b, c] in triangles {
        let (pa, pb, pc) = (positions[a as usize], positions[b as usize], positions[c as usize]);
        let face = (pb - pa).cross(pc - pa);
        for i in [a, b, c] {
            normals[i as usize] += face;
        }
    }
    normals.into_iter().map(|n| n.normalize_or_zero()).collect()
}

#[cfg(test)]
mod tests {
    use glam::Vec4Swizzles;

    use super::*;

    #[test]
    fn invalid_meshes_are_refused_with_reasons() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(Mesh::new(p.clone(), None, None, vec![]), Err(MeshError::Empty));
        assert!(matches!(
            Mesh::new(p.clone(), None, None, vec![[0, 1, 3]]),
            Err(MeshError::IndexOutOfRange { index: 3, .. })
        ));
        assert!(matches!(
            Mesh::new(p.clone(), Some(vec![Vec3::Z]), None, vec![[0, 1, 2]]),
            Err(MeshError::LengthMismatch { what: "normals", .. })
        ));
        let m = Mesh::new(p, None, None, vec![[0, 1, 2]]).unwrap();
        assert_eq!(m.normals()[0], Vec3::Z, "counter-clockwise in xy faces +z");
        assert!(matches!(
            m.clone().with_uv1(vec![Vec2::ZERO]),
            Err(MeshError::LengthMismatch { what: "uv set 1", .. })
        ));
    }

    /// A second uv set sits in zw beside the first; without one, the first is repeated. It ends
    /// the analytic sphere: the set is vertex data, which a sphere's exact hits have none of.
    #[test]
    fn the_second_uv_set_pairs_with_the_first() {
        let sphere = crate::mesh::sphere(Vec3::ZERO, 1.0, 1);
        let n = sphere.positions().len();
        assert_eq!(
            sphere.uv_pair(3),
            Vec4::new(sphere.uvs()[3].x, sphere.uvs()[3].y, sphere.uvs()[3].x, sphere.uvs()[3].y)
        );
        let second: Vec<Vec2> = (0..n).map(|i| Vec2::new(i as f32, -1.0)).collect();
        let two = sphere.clone().with_uv1(second).unwrap();
        assert_eq!(two.uv_pair(3).zw(), Vec2::new(3.0, -1.0));
        assert_eq!(two.uv_pair(3).xy(), sphere.uvs()[3]);
        assert!(sphere.analytic_sphere().is_some() && two.analytic_sphere().is_none());
    }
}
