//! Homogeneous clipping of triangles, before the perspective divide.
//!
//! Clip space (see `candela_engine::math::projection`): visible points satisfy −w ≤ x, y ≤ w and
//! 0 ≤ z ≤ w (reversed depth: z = w at the near plane). We clip against the near and far planes
//! exactly — a vertex behind the camera has w < 0 and must never be divided — and against a guard
//! band at |x|, |y| ≤ GUARD_BAND·w instead of the screen edges: triangles that cross the screen
//! edge but stay in the band are rasterized unclipped (the scissor to the screen is free in a
//! tiled rasterizer), and the band bounds the fixed-point coordinates (see `edge`).

use glam::Vec4;

/// Guard band half-width in NDC units: screen coordinates stay within [−1.5, 2.5] × the image
/// size, which the 8-bit-subpixel fixed-point range holds for images up to 16384 pixels.
pub const GUARD_BAND: f32 = 4.0;

/// Largest polygon clipping a triangle against 6 planes can produce (3 + 6).
pub const MAX_CLIPPED: usize = 9;

/// Anything linearly interpolable along a clipped edge, with its clip-space position.
pub trait ClipVertex: Copy {
    fn clip(&self) -> Vec4;
    fn lerp(&self, other: &Self, t: f32) -> Self;
}

const PLANES: usize = 6;

fn distance(c: Vec4, plane: usize) -> f32 {
    match plane {
        0 => c.w - c.z,              // near: z ≤ w
        1 => c.z,                    // far: z ≥ 0
        2 => c.x + GUARD_BAND * c.w, // left
        3 => GUARD_BAND * c.w - c.x, // right
        4 => c.y + GUARD_BAND * c.w, // bottom
        _ => GUARD_BAND * c.w - c.y, // top
    }
}

/// One bit per plane the point is outside of.
pub fn outcode(c: Vec4) -> u8 {
    (0..PLANES).fold(0, |code, p| if distance(c, p) < 0.0 { code | (1 << p) } else { code })
}

/// Sutherland–Hodgman against each plane the triangle crosses. Returns the number of polygon
/// vertices written to `out` (0 if nothing is left).
///
/// Watertightness: an edge shared by two triangles is walked in opposite directions by them, so
/// the intersection is always computed from the inside endpoint towards the outside one; both
/// triangles then produce bit-identical new vertices and no crack or overlap appears.
pub fn clip_triangle<V: ClipVertex>(tri: [V; 3], crossed: u8, out: &mut [V; MAX_CLIPPED]) -> usize {
    let mut a = [tri[0]; MAX_CLIPPED];
    a[..3].copy_from_slice(&tri);
    let mut b = [tri[0]; MAX_CLIPPED];
    let mut count = 3;
    for plane in 0..PLANES {
        if crossed & (1 << plane) == 0 {
            continue;
        }
        let mut n = 0;
        for i in 0..count {
            let (p, q) = (a[i], a[(i + 1) % count]);
            let (dp, dq) = (distance(p.clip(), plane), distance(q.clip(), plane));
            if dp >= 0.0 {
                b[n] = p;
                n += 1;
            }
            if (dp >= 0.0) != (dq >= 0.0) {
                b[n] = if dp >= 0.0 { p.lerp(&q, dp / (dp - dq)) } else { q.lerp(&p, dq / (dq - dp)) };
                n += 1;
            }
        }
        count = n;
        if count < 3 {
            return 0;
        }
        std::mem::swap(&mut a, &mut b);
    }
    out[..count].copy_from_slice(&a[..count]);
    count
}

/// A bare clip-space position (depth-only rendering: shadow maps).
impl ClipVertex for Vec4 {
    fn clip(&self) -> Vec4 {
        *self
    }
    fn lerp(&self, other: &Self, t: f32) -> Self {
        *self + (*other - *self) * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertex_behind_the_camera_is_clipped_to_the_near_plane() {
        // Two vertices in front (w > 0), one behind (w < 0, z > w).
        let tri = [Vec4::new(0.0, 0.0, 0.1, 1.0), Vec4::new(1.0, 0.0, 0.1, 1.0), Vec4::new(0.0, 1.0, 0.5, -1.0)];
        let crossed = tri.iter().fold(0, |c, v| c | outcode(*v));
        // Behind the camera (w < 0) is outside the near plane and, since the band scales with w,
        // outside the guard band too.
        assert_eq!(crossed & 1, 1, "the near plane is crossed");
        let mut out = [Vec4::ZERO; MAX_CLIPPED];
        let n = clip_triangle(tri, crossed, &mut out);
        assert!(n >= 3, "a polygon is left");
        for v in &out[..n] {
            assert!(v.w > 0.0 && v.z <= v.w + 1e-6, "every vertex in front: {v}");
        }
    }

    #[test]
    fn shared_edge_gets_identical_new_vertices_from_both_sides() {
        let (p, q) = (Vec4::new(0.3, -0.2, 0.2, 1.0), Vec4::new(-0.1, 0.4, 0.9, -0.7));
        let mut out1 = [Vec4::ZERO; MAX_CLIPPED];
        let mut out2 = [Vec4::ZERO; MAX_CLIPPED];
        let n1 = clip_triangle([p, q, Vec4::new(1.0, 1.0, 0.3, 1.0)], 1, &mut out1);
        let n2 = clip_triangle([q, p, Vec4::new(-1.0, -1.0, 0.3, 1.0)], 1, &mut out2);
        // q is clipped away, p survives in both; exactly one more vertex (the cut of the shared
        // edge) must appear bit-identically in both outputs.
        let common = out1[..n1].iter().filter(|v| **v != p && out2[..n2].contains(v)).count();
        assert_eq!(common, 1, "bit-identical intersection on the shared edge");
    }
}
