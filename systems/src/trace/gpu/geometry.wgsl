// Ray–primitive intersection and hit points: the WGSL twin of `trace/intersect.rs` (watertight
// triangles, the sphere quadratic, the slab test, pbrt-v4's error bounds and origin offsets)
// and of `TraceScene::interaction`.
//
// WGSL has no f64. Where the CPU decides in f64, this file decides as follows:
// - An exactly-zero edge function is not recomputed: zero counts as inside for every triangle
//   sharing the edge (their edge functions are exact negations of each other), so a ray through
//   a shared edge or vertex hits at least one of them — watertight, with ties resolved the same
//   way on every triangle.
// - `ahead_of_origin` (the sign of t within its error bound) is computed in double-f32
//   arithmetic: error-free sums (Knuth) and products (Dekker, with the split made by masking
//   mantissa bits, so no product is rounded and contraction into fma cannot change a result),
//   ~44 significant bits against f64's 53 — still ~10⁶ finer than the offset a spawned ray's
//   origin is moved off its surface by.
// - The sphere quadratic runs in f32 with the same stable algebra.

// Ray lengths stand in for ∞ with this (WGSL may assume no infinities).
const T_FAR: f32 = 1e30;
const HALF_EPSILON: f32 = 5.9604645e-8;

struct Ray {
    origin: vec3<f32>,
    dir: vec3<f32>,
}

// γ(n) = nε/(1 − nε), ε = 2⁻²⁴.
fn gamma(n: f32) -> f32 {
    let e = HALF_EPSILON * n;
    return e / (1.0 - e);
}

// `RayShear`: the permutation that makes the dominant axis z, and the shear.
struct Shear {
    k: vec3<u32>,
    s: vec3<f32>,
}

fn ray_shear(d: vec3<f32>) -> Shear {
    let a = abs(d);
    var kz = 2u;
    if a.x > a.y {
        if a.x > a.z {
            kz = 0u;
        }
    } else if a.y > a.z {
        kz = 1u;
    }
    var kx = (kz + 1u) % 3u;
    var ky = (kx + 1u) % 3u;
    if d[kz] < 0.0 {
        let swap = kx;
        kx = ky;
        ky = swap;
    }
    return Shear(vec3<u32>(kx, ky, kz), vec3<f32>(-d[kx] / d[kz], -d[ky] / d[kz], 1.0 / d[kz]));
}

struct TriangleHit {
    ok: bool,
    t: f32,
    b: vec3<f32>,
}

fn no_triangle_hit() -> TriangleHit {
    return TriangleHit(false, 0.0, vec3<f32>(0.0));
}

// `t_error_bound`.
fn t_error_bound(max_x: f32, max_y: f32, max_z: f32, max_along: f32, max_e: f32, inv_abs: f32) -> f32 {
    let delta_z = max_z * gamma(3.0);
    let delta_x = (max_x + max_along) * gamma(5.0);
    let delta_y = (max_y + max_along) * gamma(5.0);
    let delta_e = (max_x * gamma(2.0) * max_y + delta_y * max_x + delta_x * max_y) * 2.0;
    return (max_e * gamma(3.0) * max_z + delta_e * max_z + delta_z * max_e) * 3.0 * inv_abs;
}

// `intersect_triangle` (Woop, Benthin & Wald 2013), with the tie rule above.
fn intersect_triangle(ray: Ray, sh: Shear, p0: vec3<f32>, p1: vec3<f32>, p2: vec3<f32>, t_max: f32) -> TriangleHit {
    let r0 = p0 - ray.origin;
    let r1 = p1 - ray.origin;
    let r2 = p2 - ray.origin;
    let k = sh.k;
    let x = vec3<f32>(r0[k.x] + sh.s.x * r0[k.z], r1[k.x] + sh.s.x * r1[k.z], r2[k.x] + sh.s.x * r2[k.z]);
    let y = vec3<f32>(r0[k.y] + sh.s.y * r0[k.z], r1[k.y] + sh.s.y * r1[k.z], r2[k.y] + sh.s.y * r2[k.z]);
    let e0 = x[1] * y[2] - y[1] * x[2];
    let e1 = x[2] * y[0] - y[2] * x[0];
    let e2 = x[0] * y[1] - y[0] * x[1];
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return no_triangle_hit();
    }
    let det = e0 + e1 + e2;
    if det == 0.0 || abs(det) > 3.0e38 {
        return no_triangle_hit();
    }
    let z = vec3<f32>(sh.s.z * r0[k.z], sh.s.z * r1[k.z], sh.s.z * r2[k.z]);
    let t_scaled = e0 * z[0] + e1 * z[1] + e2 * z[2];
    var behind = t_scaled <= 0.0;
    var beyond = t_scaled > t_max * det;
    if det < 0.0 {
        behind = t_scaled >= 0.0;
        beyond = t_scaled < t_max * det;
    }
    if behind || beyond {
        return no_triangle_hit();
    }
    let inv = 1.0 / det;
    let t = t_scaled * inv;
    let az = abs(z);
    let max_z = max(az.x, max(az.y, az.z));
    let max_along = max_z * length(ray.dir);
    let ax = abs(x);
    let ay = abs(y);
    let max_x = max(ax.x, max(ax.y, ax.z));
    let max_y = max(ay.x, max(ay.y, ay.z));
    let max_e = max(abs(e0), max(abs(e1), abs(e2)));
    if t <= t_error_bound(max_x, max_y, max_z, max_along, max_e, abs(inv)) && !ahead_of_origin(ray, p0, p1, p2) {
        return no_triangle_hit();
    }
    return TriangleHit(true, t, vec3<f32>(e0 * inv, e1 * inv, e2 * inv));
}

// --- Double-f32 arithmetic for `ahead_of_origin`: a value is hi + lo (a vec2) ---

// a + b exactly (Knuth's TwoSum).
fn two_sum(a: f32, b: f32) -> vec2<f32> {
    let s = a + b;
    let bb = s - a;
    return vec2<f32>(s, (a - (s - bb)) + (b - bb));
}

// a = hi + lo with 12 significant bits each, by masking the low mantissa bits.
fn split_bits(a: f32) -> vec2<f32> {
    let hi = bitcast<f32>(bitcast<u32>(a) & 0xfffff000u);
    return vec2<f32>(hi, a - hi);
}

// a·b exactly (Dekker's TwoProduct): every partial product has at most 24 bits.
fn two_product(a: f32, b: f32) -> vec2<f32> {
    let p = a * b;
    let sa = split_bits(a);
    let sb = split_bits(b);
    let err = ((sa.x * sb.x - p) + sa.x * sb.y + sa.y * sb.x) + sa.y * sb.y;
    return vec2<f32>(p, err);
}

fn dd_add(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let s = two_sum(a.x, b.x);
    return two_sum(s.x, s.y + a.y + b.y);
}

fn dd_mul(a: vec2<f32>, b: vec2<f32>) -> vec2<f32> {
    let p = two_product(a.x, b.x);
    return two_sum(p.x, p.y + a.x * b.y + a.y * b.x);
}

fn dd_dot(a: array<vec2<f32>, 3>, b: array<vec2<f32>, 3>) -> vec2<f32> {
    return dd_add(dd_add(dd_mul(a[0], b[0]), dd_mul(a[1], b[1])), dd_mul(a[2], b[2]));
}

// b − a per axis, exactly.
fn dd_difference(b: vec3<f32>, a: vec3<f32>) -> array<vec2<f32>, 3> {
    return array<vec2<f32>, 3>(two_sum(b.x, -a.x), two_sum(b.y, -a.y), two_sum(b.z, -a.z));
}

// `ahead_of_origin`: whether the ray meets the triangle's plane ahead of its origin.
fn ahead_of_origin(ray: Ray, a: vec3<f32>, b: vec3<f32>, c: vec3<f32>) -> bool {
    let u = dd_difference(b, a);
    let v = dd_difference(c, a);
    let n = array<vec2<f32>, 3>(
        dd_add(dd_mul(u[1], v[2]), -dd_mul(u[2], v[1])),
        dd_add(dd_mul(u[2], v[0]), -dd_mul(u[0], v[2])),
        dd_add(dd_mul(u[0], v[1]), -dd_mul(u[1], v[0])),
    );
    let distance = dd_dot(n, dd_difference(ray.origin, a)).x;
    let d = array<vec2<f32>, 3>(vec2<f32>(ray.dir.x, 0.0), vec2<f32>(ray.dir.y, 0.0), vec2<f32>(ray.dir.z, 0.0));
    let approach = dd_dot(n, d).x;
    return distance != 0.0 && approach != 0.0 && (distance < 0.0) != (approach < 0.0);
}

// `intersect_sphere`: the nearest t in (t_min, t_max), or a negative value for none.
fn intersect_sphere(ray: Ray, center: vec3<f32>, radius: f32, t_min: f32, t_max: f32) -> f32 {
    let o = ray.origin - center;
    let d = ray.dir;
    let a = dot(d, d);
    let b = 2.0 * dot(o, d);
    let c = dot(o, o) - radius * radius;
    let closest = o - (dot(o, d) / a) * d;
    let disc = 4.0 * a * (radius * radius - dot(closest, closest));
    if disc < 0.0 || a == 0.0 {
        return -1.0;
    }
    let root = sqrt(disc);
    var q = -0.5 * (b + root);
    if b < 0.0 {
        q = -0.5 * (b - root);
    }
    var t0 = q / a;
    var t1 = q / a;
    if q != 0.0 {
        t1 = c / q;
    }
    if t0 > t1 {
        let swap = t0;
        t0 = t1;
        t1 = swap;
    }
    if t0 > t_min && t0 < t_max {
        return t0;
    }
    if t1 > t_min && t1 < t_max {
        return t1;
    }
    return -1.0;
}

// `safe_recip`.
fn safe_recip(d: vec3<f32>) -> vec3<f32> {
    let tiny = vec3<f32>(1e-30);
    let signed = select(tiny, -tiny, (bitcast<vec3<u32>>(d) & vec3<u32>(0x80000000u)) != vec3<u32>(0u));
    return 1.0 / select(d, signed, d == vec3<f32>(0.0));
}

// `intersect_aabb`: the entry distance, or a negative value for a miss.
fn intersect_aabb(origin: vec3<f32>, inv_dir: vec3<f32>, lo: vec3<f32>, hi: vec3<f32>, t_max: f32) -> f32 {
    let t0 = (lo - origin) * inv_dir;
    let t1 = (hi - origin) * inv_dir;
    let near = max(max(max(min(t0.x, t1.x), min(t0.y, t1.y)), min(t0.z, t1.z)), 0.0);
    let far = min(min(min(max(t0.x, t1.x), max(t0.y, t1.y)), max(t0.z, t1.z)), t_max) * (1.0 + 2.0 * gamma(3.0));
    return select(-1.0, near, near <= far);
}

fn next_up(v: f32) -> f32 {
    if v == 0.0 {
        return bitcast<f32>(1u);
    }
    let bits = bitcast<u32>(v);
    return bitcast<f32>(select(bits - 1u, bits + 1u, v > 0.0));
}

fn next_down(v: f32) -> f32 {
    return -next_up(-v);
}

// `offset_origin` (pbrt-v4 `OffsetRayOrigin`).
fn offset_origin(p: vec3<f32>, error: vec3<f32>, n: vec3<f32>, w: vec3<f32>) -> vec3<f32> {
    let d = dot(abs(n), error);
    var offset = d * n;
    if dot(w, n) < 0.0 {
        offset = -offset;
    }
    var po = p + offset;
    for (var i = 0u; i < 3u; i++) {
        if offset[i] > 0.0 {
            po[i] = next_up(po[i]);
        } else if offset[i] < 0.0 {
            po[i] = next_down(po[i]);
        }
    }
    return po;
}

// `transform_error` for an affine matrix.
fn transform_error(m: mat4x4<f32>, p: vec3<f32>, error: vec3<f32>) -> vec3<f32> {
    let a = mat3x3<f32>(abs(m[0].xyz), abs(m[1].xyz), abs(m[2].xyz));
    return (1.0 + gamma(3.0)) * (a * error) + gamma(3.0) * (a * abs(p) + abs(m[3].xyz));
}

// `sphere_point`: the hit reprojected onto the sphere, and its error bound.
struct SurfacePoint {
    p: vec3<f32>,
    error: vec3<f32>,
}

fn sphere_point(ray: Ray, t: f32, center: vec3<f32>, radius: f32) -> SurfacePoint {
    var p = (ray.origin + t * ray.dir) - center;
    p = p * (radius / length(p));
    return SurfacePoint(center + p, gamma(5.0) * abs(p) + gamma(1.0) * abs(center));
}
