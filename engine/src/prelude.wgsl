// The prelude every Candela shader starts with (`engine::wgsl::PRELUDE`): constants and helpers
// that mirror glam and std (`try_normalize`, `powi`, Rec.709 luminance, the shading frame of
// `math::ShadingFrame`), shared by the BSDFs, lights, shadows, textures, tone mapping and the
// passes.
//
// WGSL may assume no infinities or NaNs: where Rust relies on `try_normalize` rejecting a zero
// or denormal length, this code asks for a length above TINY_LENGTH instead (1/TINY_LENGTH is
// finite), and powers of zero are returned as zero before `pow` (which is exp2·log2) sees them.

const PI: f32 = 3.14159265358979;
const FRAC_1_PI: f32 = 0.318309886183791;
const TINY_LENGTH: f32 = 1e-30;

fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// glam's `try_normalize`, as (ok, unit vector).
struct Unit {
    ok: bool,
    v: vec3<f32>,
}

fn try_normalize(v: vec3<f32>) -> Unit {
    let len = length(v);
    if len > TINY_LENGTH {
        return Unit(true, v / len);
    }
    return Unit(false, vec3<f32>(0.0));
}

fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    return try_normalize(v).v;
}

// x^n for a small integer n by repeated products, as Rust's `powi`.
fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    return x2 * x2 * x;
}

fn pow_nonnegative(x: f32, p: f32) -> f32 {
    if x <= 0.0 {
        return 0.0;
    }
    return pow(x, p);
}

// `math::ShadingFrame::from_normal` (Duff et al. 2017); the sign of n.z is read from its bits so
// that −0 picks the same branch as Rust's `copysign`.
struct Frame {
    s: vec3<f32>,
    t: vec3<f32>,
    n: vec3<f32>,
}

fn frame_from_normal(n: vec3<f32>) -> Frame {
    let sign = select(1.0, -1.0, (bitcast<u32>(n.z) & 0x80000000u) != 0u);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    let s = vec3<f32>(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    let t = vec3<f32>(b, sign + n.y * n.y * a, -n.y);
    return Frame(s, t, n);
}

fn to_local(f: Frame, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(v, f.s), dot(v, f.t), dot(v, f.n));
}

fn to_world(f: Frame, v: vec3<f32>) -> vec3<f32> {
    return f.s * v.x + f.t * v.y + f.n * v.z;
}


// `math::mapped_normal`: the shading normal for a normal map's tangent-space direction `mapped`
// at a point with interpolated unit normal n, vertex tangent (xyz, bitangent sign) and unit
// geometric normal ng on n's side; never within HORIZON_COSINE of ng's horizon.
const HORIZON_COSINE: f32 = 0.01;

fn mapped_normal(n: vec3<f32>, tangent: vec4<f32>, ng: vec3<f32>, mapped: vec3<f32>) -> vec3<f32> {
    let along = try_normalize(tangent.xyz - n * dot(n, tangent.xyz));
    let t = select(frame_from_normal(n).t, along.v, along.ok);
    let b = select(1.0, -1.0, tangent.w < 0.0) * cross(n, t);
    let lean = try_normalize(t * mapped.x + b * mapped.y + n * mapped.z);
    return above_horizon(select(n, lean.v, lean.ok), ng);
}

// `math::above_horizon`: the unit shading normal m kept above ng's horizon.
fn above_horizon(m: vec3<f32>, ng: vec3<f32>) -> vec3<f32> {
    let height = dot(m, ng);
    if height >= HORIZON_COSINE {
        return m;
    }
    let side = try_normalize(m - ng * height);
    if !side.ok {
        return ng;
    }
    return side.v * sqrt(1.0 - HORIZON_COSINE * HORIZON_COSINE) + ng * HORIZON_COSINE;
}

// `math::dual_basis`: g1, g2 in the plane of e1, e2 with gi·ej = δij; ok false where they are
// parallel.
struct DualBasis {
    ok: bool,
    g1: vec3<f32>,
    g2: vec3<f32>,
}

fn dual_basis(e1: vec3<f32>, e2: vec3<f32>) -> DualBasis {
    let a = dot(e1, e1);
    let b = dot(e1, e2);
    let c = dot(e2, e2);
    let det = a * c - b * b;
    if !(det > 0.0) {
        return DualBasis(false, vec3<f32>(0.0), vec3<f32>(0.0));
    }
    return DualBasis(true, (e1 * c - e2 * b) / det, (e2 * a - e1 * b) / det);
}

// `math::plane_gradient`: the gradient in the plane of e1, e2 of a linear function changing by
// d1 along e1 and d2 along e2 (zero where they are parallel).
fn plane_gradient(e1: vec3<f32>, e2: vec3<f32>, d1: f32, d2: f32) -> vec3<f32> {
    let basis = dual_basis(e1, e2);
    return select(vec3<f32>(0.0), basis.g1 * d1 + basis.g2 * d2, basis.ok);
}

// `math::bumped_normal`: the shading normal n displaced by a height with surface gradient
// (times the map's scale) `gradient`, kept above ng's horizon.
fn bumped_normal(n: vec3<f32>, ng: vec3<f32>, gradient: vec3<f32>) -> vec3<f32> {
    let along = gradient - n * dot(n, gradient);
    let bumped = try_normalize(n - along);
    return above_horizon(select(n, bumped.v, bumped.ok), ng);
}
