//! Ray–primitive intersection that never lies: watertight triangles (Woop, Benthin & Wald 2013),
//! a numerically stable sphere quadratic, a NaN-free slab test, and pbrt-v4's floating-point
//! error bounds for offsetting new ray origins off the surface.

use std::ops::{Add, Mul};

use glam::{Vec3, Vec3A, Vec4};

/// A ray o + t·d; d need not be unit length (object-space rays keep world t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub origin: Vec3,
    pub dir: Vec3,
}

/// γ(n) = n·ε/(1 − n·ε), the bound on relative error after n rounded operations (ε = 2⁻²⁴).
pub fn gamma(n: i32) -> f32 {
    let e = f32::EPSILON * 0.5 * n as f32;
    e / (1.0 - e)
}

/// The ray's precomputed shear for the watertight test.
#[derive(Clone, Copy, Debug)]
pub struct RayShear {
    k: [usize; 3],
    /// A 16-byte vector, stored and reloaded whole when splatted for the packet test (three
    /// scalar stores read back as one vector would defeat store forwarding; the profile showed a
    /// stall there, though the render time did not measurably change).
    shear: Vec3A,
}

impl RayShear {
    pub fn new(dir: Vec3) -> RayShear {
        let a = dir.abs();
        let kz = if a.x > a.y {
            if a.x > a.z { 0 } else { 2 }
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        // Keep the winding: swapping two axes flips the triangle's orientation.
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        RayShear { k: [kx, ky, kz], shear: Vec3A::new(-dir[kx] / dir[kz], -dir[ky] / dir[kz], 1.0 / dir[kz]) }
    }
}

/// A triangle hit: distance and barycentrics (b0, b1, b2) of the vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    pub t: f32,
    pub b: [f32; 3],
}

/// Watertight ray–triangle test: the ray is sheared so it points down +z from the origin, then
/// the edge functions of the projected triangle decide coverage; edges and vertices shared by
/// two triangles are never missed by both. Exactly-zero edge functions are recomputed in f64,
/// as the paper prescribes. Degenerate triangles never hit.
pub fn intersect_triangle(ray: &Ray, shear: &RayShear, p: [Vec3; 3], t_max: f32) -> Option<TriangleHit> {
    let [kx, ky, kz] = shear.k;
    let s = shear.shear;
    let rel = p.map(|v| v - ray.origin);
    let x = rel.map(|v| v[kx] + s.x * v[kz]);
    let y = rel.map(|v| v[ky] + s.y * v[kz]);
    let mut e0 = x[1] * y[2] - y[1] * x[2];
    let mut e1 = x[2] * y[0] - y[2] * x[0];
    let mut e2 = x[0] * y[1] - y[0] * x[1];
    if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
        let (x, y) = (x.map(|v| v as f64), y.map(|v| v as f64));
        e0 = (x[1] * y[2] - y[1] * x[2]) as f32;
        e1 = (x[2] * y[0] - y[2] * x[0]) as f32;
        e2 = (x[0] * y[1] - y[0] * x[1]) as f32;
    }
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let z = rel.map(|v| s.z * v[kz]);
    let t_scaled = e0 * z[0] + e1 * z[1] + e2 * z[2];
    // t = t_scaled/det must be positive (same signs) and within t_max.
    let behind = if det < 0.0 { t_scaled >= 0.0 } else { t_scaled <= 0.0 };
    if behind || beyond(det, t_scaled, t_max) {
        return None;
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    // pbrt-v4 §6.8.7: t must be conservatively positive given the error in the sheared
    // coordinates, or a ray leaving a surface could hit it again. Within the bound the sign
    // of t is decided exactly instead (`ahead_of_origin`).
    let max_z = z.iter().fold(0f32, |m, v| m.max(v.abs()));
    let max_along = max_z * ray.dir.length();
    let max_x = x.iter().fold(0f32, |m, v| m.max(v.abs()));
    let max_y = y.iter().fold(0f32, |m, v| m.max(v.abs()));
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    if t <= t_error_bound(max_x, max_y, max_z, max_along, max_e, inv.abs()) && !ahead_of_origin(ray, p) {
        return None;
    }
    Some(TriangleHit { t, b: [e0 * inv, e1 * inv, e2 * inv] })
}

/// Whether the ray meets the triangle's plane ahead of its origin, decided in f64: the plane's
/// normal and the origin's offset from it are exact there for f32 inputs (products of two f32
/// are exact in f64; what rounding is left is ~10⁻¹⁶ relative), so the sign of t is exact
/// unless the origin lies on the plane to 10⁻¹⁶.
///
/// pbrt's bound on t's error rejects every hit nearer than it, which is ~10⁻⁷ of the
/// triangle's size: a path bouncing off one wall of a closed box within a few micrometres of
/// the next wall missed that wall and left the box (the contact leak of
/// `scenes/hard/camera_inside_box.ron`). Rays leave surfaces from origins moved off them by
/// their error bounds (`offset_origin`), so the surface just left is behind the origin exactly,
/// and a true hit on a neighbour is ahead: this test tells them apart where the bound cannot.
///
/// The offset is made in world space (with the instance transform's error in the bound) and
/// this test runs in the mesh's frame, after the ray's origin was transformed back, which
/// rounds once more; a margin for that (γ3 of the magnitudes, ~4·10⁻⁷) was tried and brought
/// an escape back (bounces land that close to the next wall), so there is none. What guards
/// it: no ray leaving a surface re-hits it under a 10⁵ translation or a 10⁻⁴ scale
/// (`scene::tests::rays_leaving_a_surface_never_hit_it_again_far_away_or_tiny`), and the
/// furnaces and the Cornell box against Mitsuba hold.
fn ahead_of_origin(ray: &Ray, p: [Vec3; 3]) -> bool {
    let [a, b, c] = p.map(|v| v.as_dvec3());
    let n = (b - a).cross(c - a);
    let distance = n.dot(ray.origin.as_dvec3() - a);
    let approach = n.dot(ray.dir.as_dvec3());
    // t = −distance/approach > 0.
    distance != 0.0 && approach != 0.0 && (distance < 0.0) != (approach < 0.0)
}

/// Whether t = t_scaled/det (det ≠ 0) lies past `t_max`, decided without the division (the
/// scalar test, and a packet lane rechecked against a t_max lowered since its test).
#[inline]
fn beyond(det: f32, t_scaled: f32, t_max: f32) -> bool {
    if det < 0.0 { t_scaled < t_max * det } else { t_scaled > t_max * det }
}

/// pbrt-v4's bound on the rounding error of the watertight test's t (§6.8.7), from the largest
/// magnitudes of the sheared coordinates and edge functions, |1/det|, and `max_along`: the
/// largest sheared z as a unit-length direction would give it (z'·|d|). One expression for the
/// scalar test and the four-lane packet test, so both decide alike to the bit.
///
/// The error of x' = x + S_x·z is γ5·(|x| + |S_x·z|) ≤ γ5·(|x| + |z|) with z the unscaled
/// offset (|S_x| ≤ 1 on the dominant axis; pbrt-v3 §3.9.6). pbrt's code takes the scaled
/// z' = z/d_z there, an over-estimate by 1/|d_z| ∈ [1, √3] for a unit direction — but an
/// instance's object-space direction is not unit: under a scale of 10⁴, |d| = 10⁻⁴ and the
/// bound grew 10⁴-fold, rejecting true hits near the ray's origin (a floor seen from a camera
/// above its edge went missing). z'·|d| is pbrt's value for the unit direction, so a ray in a
/// unit-scale frame is decided exactly as before, and any scale decides alike.
#[inline]
fn t_error_bound<T>(max_x: T, max_y: T, max_z: T, max_along: T, max_e: T, inv_abs: T) -> T
where
    T: Copy + Add<Output = T> + Mul<Output = T> + Mul<f32, Output = T>,
{
    let delta_z = max_z * gamma(3);
    let delta_x = (max_x + max_along) * gamma(5);
    let delta_y = (max_y + max_along) * gamma(5);
    let delta_e = (max_x * gamma(2) * max_y + delta_y * max_x + delta_x * max_y) * 2.0;
    (max_e * gamma(3) * max_z + delta_e * max_z + delta_z * max_e) * 3.0 * inv_abs
}

/// Triangles per `TrianglePacket`: the lanes of a `Vec4`.
pub const PACKET_LANES: usize = 4;

/// Four triangles' vertices in structure-of-arrays form: `v[vertex][axis]`, one triangle per
/// lane. Padding lanes are all-zero triangles, which never hit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrianglePacket {
    v: [[Vec4; 3]; 3],
}

impl TrianglePacket {
    /// The vertices of the triangle in `lane`.
    #[inline]
    pub fn triangle(&self, lane: usize) -> [Vec3; 3] {
        self.v.map(|vertex| Vec3::new(vertex[0][lane], vertex[1][lane], vertex[2][lane]))
    }
}

/// `triangles` in packets of four, in order (triangle i is lane i % 4 of packet i / 4).
pub fn triangle_packets(triangles: &[[Vec3; 3]]) -> Vec<TrianglePacket> {
    triangles
        .chunks(PACKET_LANES)
        .map(|chunk| {
            let mut p = TrianglePacket::default();
            for (lane, tri) in chunk.iter().enumerate() {
                for (vertex, v) in tri.iter().enumerate() {
                    for axis in 0..3 {
                        p.v[vertex][axis][lane] = v[axis];
                    }
                }
            }
            p
        })
        .collect()
}

/// A ray prepared for `TrianglePacket` tests: its origin and shear splatted across the lanes once
/// per ray instead of once per packet.
#[derive(Clone, Copy, Debug)]
pub struct PacketRay {
    k: [usize; 3],
    origin: [Vec4; 3],
    shear: [Vec4; 3],
    /// |d|, for the error bound (`t_error_bound`'s `max_along`).
    length: Vec4,
}

impl RayShear {
    pub fn packet_ray(&self, ray: &Ray) -> PacketRay {
        PacketRay {
            k: self.k,
            origin: self.k.map(|axis| Vec4::splat(ray.origin[axis])),
            shear: [self.shear.x, self.shear.y, self.shear.z].map(Vec4::splat),
            length: Vec4::splat(ray.dir.length()),
        }
    }
}

/// The watertight test of one ray against the four lanes of a packet.
#[derive(Clone, Copy, Debug)]
pub struct PacketHits {
    /// Lanes that `intersect_triangle` accepts with the `t_max` the packet was tested with.
    pub hits: u32,
    /// Lanes with an exactly-zero edge function: `intersect_triangle` decides those in f64.
    pub undecided: u32,
    /// Lanes whose t lies within its error bound: hits only if `ahead_of_origin` says so
    /// (`near_hit`), as in `intersect_triangle`.
    pub near: u32,
    det: [f32; 4],
    t_scaled: [f32; 4],
    t: [f32; 4],
    b: [[f32; 4]; 3],
}

impl PacketRay {
    /// `intersect_triangle` for the `lanes` (a bit mask) of `packet` at once, with its exact
    /// operations in its order, so every decided lane gets the same answer and the same bits.
    /// Other lanes (a leaf's padding) are neither hits nor undecided.
    #[inline]
    pub fn intersect(&self, packet: &TrianglePacket, t_max: f32, lanes: u32) -> PacketHits {
        let [kx, ky, kz] = self.k;
        let [ox, oy, oz] = self.origin;
        let [sx, sy, sz] = self.shear;
        let sheared = |vertex: usize| {
            let v = &packet.v[vertex];
            let z = v[kz] - oz;
            ((v[kx] - ox) + sx * z, (v[ky] - oy) + sy * z, sz * z)
        };
        let (x0, y0, z0) = sheared(0);
        let (x1, y1, z1) = sheared(1);
        let (x2, y2, z2) = sheared(2);
        let e0 = x1 * y2 - y1 * x2;
        let e1 = x2 * y0 - y2 * x0;
        let e2 = x0 * y1 - y0 * x1;
        let zero = Vec4::ZERO;
        let undecided = (e0.cmpeq(zero) | e1.cmpeq(zero) | e2.cmpeq(zero)).bitmask() & lanes;
        // Some edge function below zero and some above (a NaN one makes det NaN, rejected below).
        let mixed = e0.min(e1).min(e2).cmplt(zero) & e0.max(e1).max(e2).cmpgt(zero);
        // Most packets end here, the ray passing beside all their triangles: the rest of the
        // test costs as much again.
        if (!mixed).bitmask() & lanes | undecided == 0 {
            return PacketHits::NONE;
        }
        let det = e0 + e1 + e2;
        let t_scaled = e0 * z0 + e1 * z1 + e2 * z2;
        let limit = Vec4::splat(t_max) * det;
        let negative = det.cmplt(zero) & (t_scaled.cmpge(zero) | t_scaled.cmplt(limit));
        let positive = det.cmpgt(zero) & (t_scaled.cmple(zero) | t_scaled.cmpgt(limit));
        let rejected = mixed | negative | positive | det.cmpeq(zero) | !det.is_finite_mask();
        // The bound on t below costs as much again.
        if (!rejected).bitmask() & lanes | undecided == 0 {
            return PacketHits::NONE;
        }
        let inv = Vec4::ONE / det;
        let t = t_scaled * inv;
        let max_z = z0.abs().max(z1.abs()).max(z2.abs());
        let max_along = max_z * self.length;
        let max_x = x0.abs().max(x1.abs()).max(x2.abs());
        let max_y = y0.abs().max(y1.abs()).max(y2.abs());
        let max_e = e0.abs().max(e1.abs()).max(e2.abs());
        let too_close = t.cmple(t_error_bound(max_x, max_y, max_z, max_along, max_e, inv.abs()));
        PacketHits {
            hits: (!(rejected | too_close)).bitmask() & lanes & !undecided,
            undecided,
            near: (too_close & !rejected).bitmask() & lanes & !undecided,
            det: det.to_array(),
            t_scaled: t_scaled.to_array(),
            t: t.to_array(),
            b: [e0 * inv, e1 * inv, e2 * inv].map(|b| b.to_array()),
        }
    }
}

impl PacketHits {
    const NONE: PacketHits =
        PacketHits { hits: 0, undecided: 0, near: 0, det: [0.0; 4], t_scaled: [0.0; 4], t: [0.0; 4], b: [[0.0; 4]; 3] };

    /// A `near` lane's hit: `intersect_triangle`'s exact sign test on the packet's own t, so no
    /// lane is tested twice (each ray leaving a surface meets its own triangle here).
    #[inline]
    pub fn near_hit(&self, lane: usize, t_max: f32, ray: &Ray, triangle: [Vec3; 3]) -> Option<TriangleHit> {
        if ahead_of_origin(ray, triangle) { self.within(lane, t_max) } else { None }
    }

    /// The hit in `lane` (one of `hits`) if it is still within a `t_max` lowered since the test:
    /// the scalar test's range check with the new bound.
    #[inline]
    pub fn within(&self, lane: usize, t_max: f32) -> Option<TriangleHit> {
        (!beyond(self.det[lane], self.t_scaled[lane], t_max))
            .then(|| TriangleHit { t: self.t[lane], b: self.b.map(|b| b[lane]) })
    }
}

/// Ray–sphere in f64 with the stable form of the quadratic (pbrt-v4 §6.8.4: the discriminant
/// from the distance of the centre to the ray, the roots as q/a and c/q). Returns the nearest
/// t in (t_min, t_max).
pub fn intersect_sphere(ray: &Ray, center: Vec3, radius: f32, t_min: f32, t_max: f32) -> Option<f32> {
    let o = ray.origin.as_dvec3() - center.as_dvec3();
    let d = ray.dir.as_dvec3();
    let r = radius as f64;
    let a = d.length_squared();
    let b = 2.0 * o.dot(d);
    let c = o.length_squared() - r * r;
    let closest = o - (o.dot(d) / a) * d;
    let disc = 4.0 * a * (r * r - closest.length_squared());
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let q = if b < 0.0 { -0.5 * (b - root) } else { -0.5 * (b + root) };
    let (mut t0, mut t1) = (q / a, if q != 0.0 { c / q } else { q / a });
    if t0 > t1 {
        std::mem::swap(&mut t0, &mut t1);
    }
    [t0, t1].into_iter().map(|t| t as f32).find(|&t| t > t_min && t < t_max)
}

/// A sphere hit point reprojected onto the surface and its error bound (pbrt-v4: γ5·|p|).
pub fn sphere_point(ray: &Ray, t: f32, center: Vec3, radius: f32) -> (Vec3, Vec3) {
    let p = (ray.origin + t * ray.dir).as_dvec3() - center.as_dvec3();
    let p = (p * (radius as f64 / p.length())).as_vec3();
    let error = gamma(5) * p.abs();
    (center + p, error + gamma(1) * center.abs())
}

/// 1/d per component, with zero components replaced by ±10⁻³⁰ first (sign kept), so the slab
/// test never forms 0·∞ = NaN for a ray lying in a slab's plane: the product is then 0 or a huge
/// finite number of the right sign, and plain SIMD min/max stay exact.
pub fn safe_recip(d: Vec3) -> Vec3 {
    let fix = |c: f32| if c == 0.0 { 1e-30f32.copysign(c) } else { c };
    Vec3::new(fix(d.x), fix(d.y), fix(d.z)).recip()
}

/// The slab test against [min, max] with `safe_recip` of the direction. The far distance is
/// widened by 2γ(3) so rounding never culls a true hit (pbrt-v4 §6.1.2).
#[inline]
pub fn intersect_aabb(origin: Vec3A, inv_dir: Vec3A, min: Vec3A, max: Vec3A, t_max: f32) -> Option<f32> {
    let t0 = (min - origin) * inv_dir;
    let t1 = (max - origin) * inv_dir;
    let near = t0.min(t1).max_element().max(0.0);
    let far = t0.max(t1).min_element().min(t_max) * (1.0 + 2.0 * gamma(3));
    (near <= far).then_some(near)
}

/// Moves a surface point off the surface along its geometric normal by its error bound, on the
/// side `w` leaves to, then rounds away from the surface so the offset survives rounding
/// (pbrt-v4 `OffsetRayOrigin`).
pub fn offset_origin(p: Vec3, error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(error);
    let mut offset = d * n;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = next_up(po[i]);
        } else if offset[i] < 0.0 {
            po[i] = next_down(po[i]);
        }
    }
    po
}

fn next_up(v: f32) -> f32 {
    if v.is_infinite() && v > 0.0 {
        return v;
    }
    let v = if v == -0.0 { 0.0 } else { v };
    let bits = v.to_bits();
    f32::from_bits(if v >= 0.0 { bits + 1 } else { bits - 1 })
}

fn next_down(v: f32) -> f32 {
    -next_up(-v)
}

/// Error bound of a point transformed by an affine matrix (pbrt-v4 `Transform` on `Point3fi`):
/// the carried error grows by (1 + γ3)·|M|, and the transform adds γ3·(|M|·|p| + |t|).
pub fn transform_error(m: &glam::Mat4, p: Vec3, error: Vec3) -> Vec3 {
    let abs = glam::Mat3::from_cols(m.x_axis.truncate().abs(), m.y_axis.truncate().abs(), m.z_axis.truncate().abs());
    (1.0 + gamma(3)) * (abs * error) + gamma(3) * (abs * p.abs() + m.w_axis.truncate().abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hit(o: Vec3, d: Vec3, p: [Vec3; 3]) -> Option<TriangleHit> {
        let ray = Ray { origin: o, dir: d };
        intersect_triangle(&ray, &RayShear::new(d), p, f32::INFINITY)
    }

    #[test]
    fn the_packet_test_gives_the_scalar_tests_answers_and_bits() {
        // Pseudo-random triangles (some degenerate, some sharing the ray's vertex hits) and rays,
        // with finite and infinite t_max: every lane the packet decides matches the scalar test
        // exactly, hits bit for bit; only exactly-zero edge functions are left to the scalar test.
        let r = |i: u32| (hash(i) as f32 / u32::MAX as f32) * 4.0 - 2.0;
        let (mut hits, mut undecided) = (0, 0);
        for n in 0..4000u32 {
            let tris: Vec<[Vec3; 3]> = (0..4)
                .map(|k| {
                    let b = n * 40 + k * 10;
                    let v = |j: u32| Vec3::new(r(b + 3 * j), r(b + 3 * j + 1), r(b + 3 * j + 2));
                    if k == 3 && n % 5 == 0 { [v(0), v(0), v(1)] } else { [v(0), v(1), v(2)] }
                })
                .collect();
            let packet = triangle_packets(&tris)[0];
            let origin = Vec3::new(r(n * 7 + 1), r(n * 7 + 2), r(n * 7 + 3)) * 2.0;
            // Aim at a vertex now and then: the exactly-on-edge cases.
            let target = if n % 7 == 0 { tris[0][0] } else { Vec3::new(r(n * 11), r(n * 11 + 1), r(n * 11 + 2)) };
            let ray = Ray { origin, dir: target - origin };
            let shear = RayShear::new(ray.dir);
            let t_max = if n % 2 == 0 { f32::INFINITY } else { 1.0 };
            let tested = shear.packet_ray(&ray).intersect(&packet, t_max, 0b1111);
            // A lane mask (a leaf's last packet) leaves the other lanes out and no others.
            let lanes = 1 + n % 15;
            let masked = shear.packet_ray(&ray).intersect(&packet, t_max, lanes);
            assert_eq!(
                (masked.hits, masked.undecided, masked.near),
                (tested.hits & lanes, tested.undecided & lanes, tested.near & lanes),
                "ray {n}"
            );
            for (lane, tri) in tris.iter().enumerate() {
                assert_eq!(packet.triangle(lane), *tri);
                let scalar = intersect_triangle(&ray, &shear, *tri, t_max);
                if tested.undecided & (1 << lane) != 0 {
                    undecided += 1;
                    continue;
                }
                let packed = if tested.near & (1 << lane) != 0 {
                    tested.near_hit(lane, t_max, &ray, *tri)
                } else {
                    (tested.hits & (1 << lane) != 0).then(|| tested.within(lane, t_max).unwrap())
                };
                assert_eq!(packed, scalar, "ray {n}, lane {lane}");
                if let Some(h) = scalar {
                    hits += 1;
                    // A lowered bound is checked as the scalar test would check it.
                    let lower = h.t * 0.999;
                    assert_eq!(tested.within(lane, lower), intersect_triangle(&ray, &shear, *tri, lower));
                }
            }
        }
        assert!(hits > 400, "{hits} hits exercised");
        // The degenerate lanes (800) and rays aimed at a vertex (~570) leave edge functions at zero.
        assert!(undecided > 0 && undecided < 2000, "{undecided} lanes left to the scalar test");
    }

    fn hash(i: u32) -> u32 {
        let mut x = i.wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
        x ^= x >> 16;
        x = x.wrapping_mul(0x7FEB_352D);
        x ^= x >> 15;
        x = x.wrapping_mul(0x846C_A68B);
        x ^ (x >> 16)
    }

    #[test]
    fn triangle_hits_inside_misses_outside_and_degenerates_never_hit() {
        let tri = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let h = hit(Vec3::new(0.0, 0.0, 2.0), -Vec3::Z, tri).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        assert!((h.b.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert!(hit(Vec3::new(2.0, 0.0, 2.0), -Vec3::Z, tri).is_none());
        assert!(hit(Vec3::new(0.0, 0.0, -2.0), -Vec3::Z, tri).is_none(), "behind the origin");
        let degenerate = [Vec3::ZERO, Vec3::X, 2.0 * Vec3::X];
        for d in [Vec3::Y, -Vec3::Z, Vec3::new(0.5, -1.0, 0.0)] {
            assert!(hit(Vec3::new(0.5, 1.0, 0.0), d, degenerate).is_none());
        }
    }

    /// An instance's object-space ray has the direction's length of 1/scale; the hit must not
    /// depend on it (t scales by the inverse). The ray starts just outside the triangle's
    /// edge, where a bound that grew with 1/|d| rejected the hit (the scaled-scene test's
    /// missing floor).
    #[test]
    fn the_hit_does_not_depend_on_the_direction_s_length() {
        let quad = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0)];
        let (o, d) = (Vec3::new(0.9, -1.000_000_1, 0.583_333_4), Vec3::new(-0.075, 0.106, -0.104));
        let reference = hit(o, d, quad).expect("the unit-scale ray hits");
        for scale in [1e-5f32, 1e-4, 1e-2, 1e2, 1e4, 1e5] {
            let scaled = hit(o, d * scale, quad).unwrap_or_else(|| panic!("direction × {scale}: no hit"));
            // Tolerance: rounding of t_scaled/det at different magnitudes, a few ulps.
            assert!((scaled.t * scale / reference.t - 1.0).abs() < 1e-5, "× {scale}: {}", scaled.t * scale);
            let shear = RayShear::new(d * scale);
            let ray = Ray { origin: o, dir: d * scale };
            let tested = shear.packet_ray(&ray).intersect(&triangle_packets(&[quad])[0], f32::INFINITY, 1);
            assert_eq!(tested.hits | tested.undecided | tested.near, 1, "× {scale}: the packet test disagrees");
        }
    }

    #[test]
    fn rays_through_shared_edges_and_vertices_hit_at_least_one_triangle() {
        // Two triangles sharing the diagonal of a square; rays exactly along the diagonal.
        let (a, b, c, d) =
            (Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        for i in 0..=100 {
            let s = i as f32 / 100.0 * 0.999 + 0.0005;
            let o = Vec3::new(s + 0.3, s - 0.2, 3.0);
            let dir = Vec3::new(s, s, 0.0) - o;
            let hits = [[a, b, c], [a, c, d]].iter().filter(|t| hit(o, dir, **t).is_some()).count();
            assert!(hits >= 1, "ray to ({s}, {s}) slipped through the shared edge");
        }
    }

    #[test]
    fn sphere_hits_are_stable_far_from_the_origin_and_at_small_scale() {
        for (c, scale) in [(Vec3::new(1e5, -3e4, 2e5), 1.0f32), (Vec3::ZERO, 1e-4), (Vec3::new(3.0, 1.0, -2.0), 1e4)] {
            let r = 0.5 * scale;
            let ray = Ray { origin: c + Vec3::new(0.0, 0.0, 10.0 * scale), dir: -Vec3::Z };
            let t = intersect_sphere(&ray, c, r, 0.0, f32::INFINITY).unwrap();
            assert!((t - 9.5 * scale).abs() <= 1e-3 * scale.max(1.0) * 100.0, "scale {scale}: {t}");
            let (p, err) = sphere_point(&ray, t, c, r);
            // The reprojected point lies on the sphere up to its own error bound.
            let distance = (p.as_dvec3() - c.as_dvec3()).length();
            assert!(
                (distance - r as f64).abs() <= err.as_dvec3().length() + 1e-12,
                "scale {scale}: off by {}",
                distance - r as f64
            );
        }
    }

    #[test]
    fn slab_test_handles_zero_direction_components_without_nan() {
        let (min, max) = (Vec3::ZERO, Vec3::ONE);
        // Origin exactly on a slab plane with a zero direction component: 0·∞.
        let o = Vec3::new(0.0, 0.5, -1.0);
        let d = Vec3::new(0.0, 0.0, 1.0);
        let a = |v: Vec3| Vec3A::from(v);
        let t = intersect_aabb(a(o), a(safe_recip(d)), a(min), a(max), f32::INFINITY);
        assert_eq!(t, Some(1.0));
        let miss = intersect_aabb(a(Vec3::new(2.0, 0.5, -1.0)), a(safe_recip(d)), a(min), a(max), f32::INFINITY);
        assert!(miss.is_none());
        let inside = intersect_aabb(a(Vec3::splat(0.5)), a(safe_recip(Vec3::X)), a(min), a(max), f32::INFINITY);
        assert_eq!(inside, Some(0.0));
        // Negative zero and an origin on the far plane: still no NaN.
        let edge =
            intersect_aabb(a(Vec3::new(1.0, 0.5, -1.0)), a(safe_recip(Vec3::new(-0.0, 0.0, 1.0))), a(min), a(max), 5.0);
        assert_eq!(edge, Some(1.0));
    }
}
