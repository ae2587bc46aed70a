// Warps from the unit square: the WGSL twin of `sampling/warp.rs`, function for function (local
// frame, z up). Needs `bsdf.wgsl` before it (PI, FRAC_1_PI).

const TAU: f32 = 6.28318530717959;

// Shirley–Chiu concentric map.
fn square_to_disk(u: vec2<f32>) -> vec2<f32> {
    let p = 2.0 * u - vec2<f32>(1.0);
    if p.x == 0.0 && p.y == 0.0 {
        return vec2<f32>(0.0);
    }
    var r = p.y;
    var theta = PI / 2.0 - (PI / 4.0) * (p.x / p.y);
    if abs(p.x) > abs(p.y) {
        r = p.x;
        theta = (PI / 4.0) * (p.y / p.x);
    }
    return r * vec2<f32>(cos(theta), sin(theta));
}

fn square_to_cosine_hemisphere(u: vec2<f32>) -> vec3<f32> {
    let d = square_to_disk(u);
    return vec3<f32>(d, sqrt(max(1.0 - dot(d, d), 0.0)));
}

fn cosine_hemisphere_pdf(w: vec3<f32>) -> f32 {
    return max(w.z, 0.0) * FRAC_1_PI;
}

fn square_to_uniform_sphere(u: vec2<f32>) -> vec3<f32> {
    let z = 1.0 - 2.0 * u.x;
    let r = sqrt(max(1.0 - z * z, 0.0));
    let phi = TAU * u.y;
    return vec3<f32>(r * cos(phi), r * sin(phi), z);
}

fn square_to_uniform_cone(u: vec2<f32>, cos_max: f32) -> vec3<f32> {
    let z = 1.0 - u.x * (1.0 - cos_max);
    let r = sqrt(max(1.0 - z * z, 0.0));
    let phi = TAU * u.y;
    return vec3<f32>(r * cos(phi), r * sin(phi), z);
}

fn uniform_cone_pdf(cos_max: f32) -> f32 {
    return 1.0 / (TAU * (1.0 - cos_max));
}

fn square_to_triangle(u: vec2<f32>) -> vec2<f32> {
    let s = sqrt(u.x);
    return vec2<f32>(1.0 - s, u.y * s);
}
