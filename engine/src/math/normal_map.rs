//! The one shading-normal rule for normal maps (and, below the horizon, bump maps: `bump`), in every renderer (WGSL twin `mapped_normal` in
//! `prelude.wgsl`): a tangent-space direction m from the map becomes m.x·T + m.y·B + m.z·N in
//! the frame of the interpolated normal N, its tangent T (the vertex tangent made perpendicular
//! to N) and bitangent B = w·(N × T) (`mesh::tangents`).
//!
//! **Below the horizon.** A mapped normal can point under the surface the triangle is (its
//! geometric normal ng): a steep map on a curved mesh, or a map baked for other geometry. Such
//! a normal is turned towards ng, keeping its azimuth about ng, until its cosine with ng is
//! `HORIZON_COSINE` (one pointing straight in becomes ng), so every shading normal faces out of
//! the surface's side. That alone does not keep light from
//! leaking: the integrators' own rule does, which accepts a direction only where the geometric
//! and shading normals agree on its side (`trace/integrators`), and the rasterizer lights only
//! light arriving on the geometric normal's side.

use glam::{Vec3, Vec4};

/// The least cosine of a mapped normal with the geometric normal: 0.01, about 0.6° above the
/// geometric horizon (any positive value keeps the normal on the surface's side; this one moves
/// only normals within a degree of it or below).
pub const HORIZON_COSINE: f32 = 0.01;

/// The shading normal for the map's tangent-space direction `mapped` (unit) at a point with
/// interpolated unit normal `n`, vertex tangent `tangent` and unit geometric normal `ng` on
/// `n`'s side.
pub fn mapped_normal(n: Vec3, tangent: Vec4, ng: Vec3, mapped: Vec3) -> Vec3 {
    let t = (tangent.truncate() - n * n.dot(tangent.truncate())).try_normalize().unwrap_or(n.any_orthonormal_vector());
    // The sign alone: an interpolated w is less than 1 in size where a triangle's corners
    // disagree (a seam MikkTSpace split one vertex of).
    let b = if tangent.w < 0.0 { -n.cross(t) } else { n.cross(t) };
    above_horizon((t * mapped.x + b * mapped.y + n * mapped.z).try_normalize().unwrap_or(n), ng)
}

/// The unit shading normal `m` kept above the geometric horizon of `ng` (the rule above, for
/// normal and bump maps alike).
pub fn above_horizon(m: Vec3, ng: Vec3) -> Vec3 {
    let height = m.dot(ng);
    if height >= HORIZON_COSINE {
        return m;
    }
    let Some(side) = (m - ng * height).try_normalize() else { return ng };
    side * (1.0 - HORIZON_COSINE * HORIZON_COSINE).sqrt() + ng * HORIZON_COSINE
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The map's +z is the normal itself; +x leans along the tangent, +y along the bitangent,
    /// whose side the tangent's sign picks; a direction under the geometric horizon comes out
    /// just above it.
    #[test]
    fn the_map_is_read_in_the_normals_frame() {
        let (n, t) = (Vec3::Z, Vec4::new(1.0, 0.0, 0.3, 1.0));
        assert!(mapped_normal(n, t, n, Vec3::Z).abs_diff_eq(n, 1e-6));
        let lean = Vec3::new(0.6, 0.0, 0.8);
        assert!(mapped_normal(n, t, n, lean).abs_diff_eq(Vec3::new(0.6, 0.0, 0.8), 1e-6));
        let up = Vec3::new(0.0, 0.6, 0.8);
        assert!(mapped_normal(n, t, n, up).abs_diff_eq(Vec3::new(0.0, 0.6, 0.8), 1e-6));
        assert!(mapped_normal(n, t.truncate().extend(-1.0), n, up).abs_diff_eq(Vec3::new(0.0, -0.6, 0.8), 1e-6));
        let under = mapped_normal(n, t, n, Vec3::new(0.8, 0.0, -0.6));
        // 1e-6: a few f32 ULP of the cone's construction (derived: one square root and two
        // products of unit terms); x > 0.99: the lean keeps its azimuth, so x = √(1 − 0.01²).
        assert!((under.dot(n) - HORIZON_COSINE).abs() < 1e-6 && under.x > 0.99 && under.y == 0.0, "{under}");
        assert_eq!(mapped_normal(n, t, n, -Vec3::Z), n);
    }
}
