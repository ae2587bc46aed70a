// The equirectangular map's frame (`light::environment`'s `direction_to_uv` and
// `uv_to_direction`), binding-free: the tracer's environment table and the raster's image-based
// lighting both read maps through it. Needs the prelude.

// `direction_to_uv`.
fn environment_direction_to_uv(d: vec3<f32>) -> vec2<f32> {
    let phi = atan2(d.x, -d.z);
    let theta = atan2(length(d.xz), d.y);
    return vec2<f32>(0.5 + phi / (2.0 * PI), theta / PI);
}

// `uv_to_direction`: the direction (xyz) and its sin θ (w).
fn environment_uv_to_direction(uv: vec2<f32>) -> vec4<f32> {
    let phi = (uv.x - 0.5) * 2.0 * PI;
    let theta = uv.y * PI;
    let s = sin(theta);
    return vec4<f32>(s * sin(phi), cos(theta), -s * cos(phi), s);
}
