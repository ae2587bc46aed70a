//! Built-in shapes, matching Mitsuba's conventions where it has them.

use std::collections::HashMap;

use glam::{Vec2, Vec3};

use super::Mesh;

/// The square [−1, 1]² in the plane z = 0, front normal +z (Mitsuba's "rectangle"). uv (0, 0)
/// at (−1, 1), u along +x and v down −y, so an image (row 0 at the top, glTF's convention)
/// stands upright on it.
pub fn quad() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let uvs = vec![Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];
    Mesh::new(positions, Some(vec![Vec3::Z; 4]), Some(uvs), vec![[0, 1, 2], [0, 2, 3]])
        .expect("the quad is a valid mesh")
}

/// The cube [−1, 1]³: 24 vertices (4 per face) so each face has its flat outward normal; each
/// face's uv covers [0, 1]² with v running against the face's second tangent (as `quad`).
pub fn cube() -> Mesh {
    let mut positions = Vec::with_capacity(24);
    let mut normals = Vec::with_capacity(24);
    let mut uvs = Vec::with_capacity(24);
    let mut triangles = Vec::with_capacity(12);
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            // Two tangent directions with u × v = n, so the corners below wind counter-clockwise.
            let mut u = Vec3::ZERO;
            u[(axis + 1) % 3] = 1.0;
            let v = n.cross(u);
            let base = positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push(n + a * u + b * v);
                normals.push(n);
                uvs.push(Vec2::new(0.5 * (a + 1.0), 0.5 * (1.0 - b)));
            }
            triangles.push([base, base + 1, base + 2]);
            triangles.push([base, base + 2, base + 3]);
        }
    }
    Mesh::new(positions, Some(normals), Some(uvs), triangles).expect("the cube is a valid mesh")
}

/// A UV sphere of the given radius centred at `center`, with `subdivisions` controlling the
/// tessellation: 4·2^s segments around and 2·2^s rings (s = 0 gives 4×2, s = 4 gives 64×32).
/// Normals are exact (position / radius); uv = (longitude φ/2π, colatitude θ/π) with v = 0 at
/// the +y pole and φ turning from +x towards −z: an equirectangular image wraps it upright,
/// and the tracer's analytic sphere has the same uv.
pub fn sphere(center: Vec3, radius: f32, subdivisions: u32) -> Mesh {
    let segments = 4u32 << subdivisions.min(8);
    let rings = segments / 2;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    for r in 0..=rings {
        let v = r as f32 / rings as f32;
        let theta = v * std::f32::consts::PI;
        for s in 0..=segments {
            let u = s as f32 / segments as f32;
            let phi = u * std::f32::consts::TAU;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            positions.push(center + radius * n);
            normals.push(n);
            uvs.push(Vec2::new(u, v));
        }
    }
    let row = segments + 1;
    let mut triangles = Vec::new();
    for r in 0..rings {
        for s in 0..segments {
            let (a, b, c, d) = (r * row + s, (r + 1) * row + s, (r + 1) * row + s + 1, r * row + s + 1);
            // The pole rows collapse to a point: skip their zero-area halves.
            if r != 0 {
                triangles.push([a, b, d]);
            }
            if r != rings - 1 {
                triangles.push([b, c, d]);
            }
        }
    }
    Mesh::new(positions, Some(normals), Some(uvs), triangles)
        .expect("the sphere is a valid mesh")
        .with_analytic_sphere(super::AnalyticSphere { center, radius })
}

/// The most levels `icosphere` takes: 20·4⁹ = 5.2 M triangles.
pub const MAX_ICOSPHERE_LEVELS: u32 = 9;

/// A geodesic sphere of `radius` about the origin: the icosahedron with every face split into
/// four `levels` times (20·4^levels triangles), the new vertices pushed out onto the sphere.
/// Vertices are shared, so the mesh is closed (watertight); normals are exact (position /
/// radius) and uvs zero. Unlike `sphere` it stays triangles in the tracer: a dense generated
/// mesh (the many-instances hard case, watertightness tests).
pub fn icosphere(radius: f32, levels: u32) -> Mesh {
    debug_assert!(levels <= MAX_ICOSPHERE_LEVELS, "{levels} levels");
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let corners = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ];
    let mut directions: Vec<Vec3> = corners.iter().map(|&(x, y, z)| Vec3::new(x, y, z).normalize()).collect();
    #[rustfmt::skip]
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ];
    for _ in 0..levels.min(MAX_ICOSPHERE_LEVELS) {
        // One midpoint per edge, shared by the edge's two faces.
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::with_capacity(faces.len() * 3 / 2);
        let mut split = Vec::with_capacity(faces.len() * 4);
        for [a, b, c] in faces {
            let mut midpoint = |i: u32, j: u32| {
                *midpoints.entry((i.min(j), i.max(j))).or_insert_with(|| {
                    directions.push((directions[i as usize] + directions[j as usize]).normalize());
                    directions.len() as u32 - 1
                })
            };
            let (ab, bc, ca) = (midpoint(a, b), midpoint(b, c), midpoint(c, a));
            split.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = split;
    }
    let positions = directions.iter().map(|&n| n * radius).collect();
    Mesh::new(positions, Some(directions), None, faces).expect("the icosphere is a valid mesh")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every face's winding must agree with its stored normal (front faces counter-clockwise).
    fn assert_winding_matches_normals(m: &Mesh) {
        for &[a, b, c] in m.triangles() {
            let p = m.positions();
            let face = (p[b as usize] - p[a as usize]).cross(p[c as usize] - p[a as usize]);
            assert!(face.length() > 0.0, "no degenerate faces");
            assert!(face.dot(m.normals()[a as usize]) > 0.0, "winding agrees with the normal");
        }
    }

    #[test]
    fn primitives_are_outward_and_correctly_wound() {
        assert_winding_matches_normals(&quad());
        assert_winding_matches_normals(&cube());
        let s = sphere(Vec3::ZERO, 2.0, 3);
        assert_winding_matches_normals(&s);
        assert_eq!(cube().positions().len(), 24);
        assert!((s.aabb().max - Vec3::splat(2.0)).abs().max_element() < 1e-5);
        let ico = icosphere(2.0, 3);
        assert_winding_matches_normals(&ico);
        assert_eq!(ico.triangles().len(), 20 * 4usize.pow(3));
        // Euler's formula for a closed genus-0 mesh: V − E + F = 2, E = 3F/2.
        assert_eq!(ico.positions().len(), 2 + ico.triangles().len() / 2);
        assert!(ico.analytic_sphere().is_none(), "traced as triangles");
    }

    #[test]
    fn sphere_area_converges_to_four_pi_r_squared() {
        let s = sphere(Vec3::ZERO, 1.0, 5);
        let p = s.positions();
        let area: f32 = s
            .triangles()
            .iter()
            .map(|&[a, b, c]| 0.5 * (p[b as usize] - p[a as usize]).cross(p[c as usize] - p[a as usize]).length())
            .sum();
        // 128×64 facets inscribed in the sphere: area error O(h²) ≈ 0.1%.
        assert!((area / (4.0 * std::f32::consts::PI) - 1.0).abs() < 2e-3, "area {area}");
    }
}
