//! Area lights: emissive triangles with constant radiance, and Lambert's closed form for the
//! irradiance they give an unoccluded surface point.

use glam::Vec3;

/// One triangle of an emissive mesh, in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissiveTriangle {
    pub vertices: [Vec3; 3],
    /// Emitted radiance, W·sr⁻¹·m⁻².
    pub radiance: Vec3,
    /// Unit normal of the emitting (front) side.
    pub normal: Vec3,
    pub two_sided: bool,
}

impl EmissiveTriangle {
    /// The emitter for a world-space triangle of an emissive material; `None` if degenerate.
    /// The front (emitting) side is the one its counter-clockwise winding faces.
    pub fn new(vertices: [Vec3; 3], radiance: Vec3, two_sided: bool) -> Option<EmissiveTriangle> {
        let normal = (vertices[1] - vertices[0]).cross(vertices[2] - vertices[0]).try_normalize()?;
        Some(EmissiveTriangle { vertices, radiance, normal, two_sided })
    }

    pub fn area(&self) -> f32 {
        0.5 * (self.vertices[1] - self.vertices[0]).cross(self.vertices[2] - self.vertices[0]).length()
    }

    /// Whether a point can see the emitting side.
    pub fn faces(&self, p: Vec3) -> bool {
        self.two_sided || (p - self.vertices[0]).dot(self.normal) > 0.0
    }

    pub fn centroid(&self) -> Vec3 {
        (self.vertices[0] + self.vertices[1] + self.vertices[2]) / 3.0
    }
}

/// ∫ cosθ dω over the part of the polygon above the tangent plane of (p, n), in steradians:
/// the irradiance from a constant-radiance polygon is this times its radiance.
///
/// Lambert (1760): for unit vectors vᵢ from p to the vertices, the integral is
/// ½ Σᵢ θᵢ n·γᵢ with θᵢ = angle(vᵢ, vᵢ₊₁) and γᵢ = normalize(vᵢ × vᵢ₊₁). The formula holds only
/// for the part of the polygon above the horizon, so the polygon is clipped to the half-space
/// n·(q − p) ≥ 0 first. The sign of the sum follows the winding seen from p, so the magnitude is
/// returned. Also returns the clipped polygon's centroid direction (unit) for glossy lobes.
pub fn polygon_projected_solid_angle(p: Vec3, n: Vec3, polygon: &[Vec3; 3]) -> Option<(f32, Vec3)> {
    // Sutherland–Hodgman against one plane: a triangle becomes at most a quadrilateral.
    let mut clipped = [Vec3::ZERO; 4];
    let mut count = 0;
    for i in 0..3 {
        let (a, b) = (polygon[i] - p, polygon[(i + 1) % 3] - p);
        let (da, db) = (n.dot(a), n.dot(b));
        if da >= 0.0 {
            clipped[count] = a;
            count += 1;
        }
        if (da >= 0.0) != (db >= 0.0) {
            clipped[count] = a + (b - a) * (da / (da - db));
            count += 1;
        }
    }
    if count < 3 {
        return None;
    }
    let mut sum = 0.0;
    let mut centroid = Vec3::ZERO;
    for i in 0..count {
        let (a, b) = (clipped[i].try_normalize()?, clipped[(i + 1) % count].try_normalize()?);
        centroid += clipped[i];
        let cross = a.cross(b);
        let sin = cross.length();
        if sin > 0.0 {
            let theta = sin.atan2(a.dot(b));
            sum += theta * n.dot(cross / sin);
        }
    }
    let value = 0.5 * sum.abs();
    Some((value, centroid.try_normalize()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_triangle_matches_area_times_cosines_over_distance_squared() {
        // A tiny triangle of area A at distance d straight above: ∫cos dω ≈ A/d².
        let d = 10.0;
        let tri = [Vec3::new(0.0, 0.0, d), Vec3::new(0.01, 0.0, d), Vec3::new(0.0, 0.01, d)];
        let (value, dir) = polygon_projected_solid_angle(Vec3::ZERO, Vec3::Z, &tri).unwrap();
        let expected = 0.5 * 0.01 * 0.01 / (d * d);
        // Far-field approximation error is O((size/d)²) ≈ 1e-6, f32 round-off dominates.
        assert!((value / expected - 1.0).abs() < 1e-3, "{value} vs {expected}");
        assert!(dir.z > 0.999);
    }

    #[test]
    fn covering_the_whole_hemisphere_gives_pi() {
        // A huge triangle far wider than its height above p covers almost the whole hemisphere;
        // ∫cos dω over the hemisphere is π.
        let s = 1e4;
        let tri = [Vec3::new(-s, -s, 1.0), Vec3::new(3.0 * s, -s, 1.0), Vec3::new(-s, 3.0 * s, 1.0)];
        let (value, _) = polygon_projected_solid_angle(Vec3::ZERO, Vec3::Z, &tri).unwrap();
        assert!((value - std::f32::consts::PI).abs() < 2e-3, "{value}");
    }

    #[test]
    fn part_below_the_horizon_is_clipped_away() {
        // A vertical triangle straddling the tangent plane: only the upper half counts, and a
        // triangle wholly below gives nothing.
        let tri = [Vec3::new(-1.0, 1.0, -1.0), Vec3::new(1.0, 1.0, -1.0), Vec3::new(0.0, 1.0, 1.0)];
        let (value, _) = polygon_projected_solid_angle(Vec3::ZERO, Vec3::Z, &tri).unwrap();
        let upper = [Vec3::new(-0.5, 1.0, 0.0), Vec3::new(0.5, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0)];
        let (upper_value, _) = polygon_projected_solid_angle(Vec3::ZERO, Vec3::Z, &upper).unwrap();
        assert!((value - upper_value).abs() < 1e-6);
        let below = tri.map(|v| v - Vec3::new(0.0, 0.0, 2.0));
        assert!(polygon_projected_solid_angle(Vec3::ZERO, Vec3::Z, &below).is_none());
    }
}
