//! Built-in shapes, matching Mitsuba's conventions where it has them.

use glam::{Vec2, Vec3};

use super::Mesh;

/// The square [−1, 1]² in the plane z = 0, front normal +z (Mitsuba's "rectangle").
pub fn quad() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, -1.0, 0.0),
        Vec3::new(1.0, -1.0, 0.0),
        Vec3::new(1.0, 1.0, 0.0),
        Vec3::new(-1.0, 1.0, 0.0),
    ];
    let uvs = vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 1.0)];
    Mesh::new(positions, Some(vec![Vec3::Z; 4]), Some(uvs), vec![[0, 1, 2], [0, 2, 3]])
        .expect("the quad is a valid mesh")
}

/// The cube [−1, 1]³: 24 vertices (4 per face) so each face has its flat outward normal.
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
                uvs.push(Vec2::new(0.5 * (a + 1.0), 0.5 * (b + 1.0)));
            }
            triangles.push([base, base + 1, base + 2]);
            triangles.push([base, base + 2, base + 3]);
        }
    }
    Mesh::new(positions, Some(normals), Some(uvs), triangles).expect("the cube is a valid mesh")
}

/// A UV sphere of the given radius centred at `center`, with `subdivisions` controlling the
/// tessellation: 4·2^s segments around and 2·2^s rings (s = 0 gives 4×2, s = 4 gives 64×32).
/// Normals are exact (position / radius); uv = (longitude, latitude) in [0, 1]².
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
            uvs.push(Vec2::new(u, 1.0 - v));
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
