// What one light reflects from a surface point towards the eye: the WGSL twin of
// `raster/lighting.rs`' kernels, binding-free (the lights are arguments), so they are tested
// against Rust on random materials, lights and points. `raster.wgsl` loops over its light
// tables with them. Needs `bsdf.wgsl` and `lights.wgsl` before it.

// `punctual_reflected`: radiance light `l` reflects from p (unit shading normal n) towards wo,
// before its shadow; zero where it sends nothing to p or arrives from below the surface. A
// light marked `diffuse_only` (an environment map's sun) lights the Lambertian part alone.
fn punctual_reflected(m: Material, p: vec3<f32>, n: vec3<f32>, wo: vec3<f32>, l: Punctual) -> vec3<f32> {
    let incident = punctual_incident(l, p);
    if !incident.ok {
        return vec3<f32>(0.0);
    }
    let cos_i = dot(n, incident.wi);
    let diffuse_only = l.diffuse_only != 0u;
    if cos_i <= 0.0 || (diffuse_only && dot(n, wo) <= 0.0) {
        return vec3<f32>(0.0);
    }
    if diffuse_only {
        return diffuse_brdf(m) * incident.irradiance * cos_i;
    }
    return surface_eval(m, n, wo, incident.wi) * incident.irradiance * cos_i;
}

// `area_reflected`: radiance the emissive triangle reflects from p towards wo, unoccluded
// (Lambert's polygon formula; the glossy part towards the lit part's centroid).
fn area_reflected(m: Material, p: vec3<f32>, n: vec3<f32>, wo: vec3<f32>, tri: EmissiveTriangle) -> vec3<f32> {
    if !emitter_faces(tri, p) {
        return vec3<f32>(0.0);
    }
    let projected = polygon_projected_solid_angle(p, n, tri);
    if !projected.ok {
        return vec3<f32>(0.0);
    }
    return (diffuse_brdf(m) + glossy_eval(m, n, wo, projected.wi)) * tri.radiance.rgb * projected.value;
}
