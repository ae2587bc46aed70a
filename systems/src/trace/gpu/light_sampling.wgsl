// Sampling one light for next-event estimation: the WGSL twin of `trace/lights.rs`' `Light`.
// Emissive triangles uniformly by area, spheres by the cone they subtend, delta lights
// directly, a constant environment uniformly over the sphere. Reads no binding (the scene's
// table over the lights is `light_table.wgsl`'s, which also draws an environment map). Needs `lights.wgsl` (punctual arrival),
// `warp.wgsl` and `geometry.wgsl` (the sphere's intersection).

const LIGHT_TRIANGLE: u32 = 0u;
const LIGHT_SPHERE: u32 = 1u;
const LIGHT_PUNCTUAL: u32 = 2u;
const LIGHT_ENVIRONMENT: u32 = 3u;
// Drawn by `light_table.wgsl` from the environment table (`environment.wgsl`), not here.
const LIGHT_ENVIRONMENT_MAP: u32 = 4u;
const UNIFORM_SPHERE_PDF: f32 = 0.0795774715459477;

// 160 bytes (`trace::gpu::scene::write_light`). The slots by kind:
//   triangle:    an `EmissiveTriangle`: a, b, c the vertices (a.w = 1: two-sided), d radiance,
//                e unit normal
//   sphere:      a centre and radius, d radiance
//   punctual:    a `Punctual`: a its kind (bits), b position and cos inner, c direction and
//                cos outer, d power
//   environment: d radiance (a map: its mean radiance)
// uvs: a textured emitter triangle's corner uv sets (`mesh::uv_pair`), in a, b, c's order.
struct TraceLight {
    // kind, a textured emitter's material (else NONE), alias bin, unused
    header: vec4<u32>,
    // probability of keeping this bin, pmf of this light, area (triangles), unused
    table: vec4<f32>,
    a: vec4<f32>,
    b: vec4<f32>,
    c: vec4<f32>,
    d: vec4<f32>,
    e: vec4<f32>,
    uvs: array<vec4<f32>, 3>,
}

struct LightSample {
    ok: bool,
    wi: vec3<f32>,
    // T_FAR for directional and environment light.
    distance: f32,
    radiance: vec3<f32>,
    pdf: f32,
    delta: bool,
    // On a textured emitter (header.y ≠ NONE): the uv sets at the sampled point, where the
    // emission is read (`sample_lights`); radiance is the triangle's mean until then.
    uv: vec4<f32>,
}

fn no_light_sample() -> LightSample {
    return LightSample(false, vec3<f32>(0.0), 0.0, vec3<f32>(0.0), 0.0, false, vec4<f32>(0.0));
}

// `cone`: (cos θmax, 1 − cos θmax) of the cone a sphere subtends from p; not ok from inside or
// on the sphere (see `lights.rs` for the 10⁻⁵ band).
struct Cone {
    ok: bool,
    cos_max: f32,
    one_minus_cos: f32,
}

fn sphere_cone(p: vec3<f32>, center: vec3<f32>, radius: f32) -> Cone {
    let d = center - p;
    let sin2 = radius * radius / dot(d, d);
    if sin2 >= 1.0 - 1e-5 {
        return Cone(false, 0.0, 0.0);
    }
    let cos_max = sqrt(1.0 - sin2);
    return Cone(true, cos_max, sin2 / (1.0 + cos_max));
}

// `Light::sample`: a point or direction on light `l` seen from p (pdf without the light's
// selection). Reads no binding, so it is tested against Rust on random lights.
fn sample_light(l: TraceLight, p: vec3<f32>, u: vec2<f32>) -> LightSample {
    switch l.header.x {
        case LIGHT_TRIANGLE: {
            let b = square_to_triangle(u);
            let q = (1.0 - b.x - b.y) * l.a.xyz + b.x * l.b.xyz + b.y * l.c.xyz;
            let d = q - p;
            let dist2 = dot(d, d);
            let distance = sqrt(dist2);
            if distance == 0.0 {
                return no_light_sample();
            }
            let wi = d / distance;
            let cos_light = -dot(wi, l.e.xyz);
            if (l.a.w == 0.0 && cos_light <= 0.0) || cos_light == 0.0 {
                return no_light_sample();
            }
            let pdf = dist2 / (abs(cos_light) * l.table.z);
            if pdf > 3.0e38 {
                return no_light_sample();
            }
            let uv = (1.0 - b.x - b.y) * l.uvs[0] + b.x * l.uvs[1] + b.y * l.uvs[2];
            return LightSample(true, wi, distance, l.d.rgb, pdf, false, uv);
        }
        case LIGHT_SPHERE: {
            let center = l.a.xyz;
            let radius = l.a.w;
            let cone = sphere_cone(p, center, radius);
            if !cone.ok {
                return no_light_sample();
            }
            let frame = frame_from_normal(normalize(center - p));
            let z = 1.0 - u.x * cone.one_minus_cos;
            let r = sqrt(max(1.0 - z * z, 0.0));
            let phi = 2.0 * PI * u.y;
            let wi = to_world(frame, vec3<f32>(r * cos(phi), r * sin(phi), z));
            var distance = intersect_sphere(Ray(p, wi), center, radius, 0.0, T_FAR);
            if distance < 0.0 {
                distance = length(center - p);
            }
            return LightSample(true, wi, distance, l.d.rgb, 1.0 / (2.0 * PI * cone.one_minus_cos), false, vec4<f32>(0.0));
        }
        case LIGHT_PUNCTUAL: {
            let punctual = Punctual(bitcast<u32>(l.a.x), NO_SHADOW, bitcast<u32>(l.a.z), 0u, l.b, l.c, l.d);
            let incident = punctual_incident(punctual, p);
            if !incident.ok {
                return no_light_sample();
            }
            var distance = T_FAR;
            if punctual.kind != LIGHT_DIRECTIONAL {
                distance = length(punctual.position.xyz - p);
            }
            return LightSample(true, incident.wi, distance, incident.irradiance, 1.0, true, vec4<f32>(0.0));
        }
        default: {
            return LightSample(true, square_to_uniform_sphere(u), T_FAR, l.d.rgb, UNIFORM_SPHERE_PDF, false, vec4<f32>(0.0));
        }
    }
}

// `Light::pdf_point`: the density with which `sample_light` picks point q (normal n) of
// emitter `l` from p.
fn light_pdf_point(l: TraceLight, p: vec3<f32>, q: vec3<f32>, n: vec3<f32>) -> f32 {
    if l.header.x == LIGHT_TRIANGLE {
        let d = q - p;
        let c = abs(dot(normalize_or_zero(d), n));
        if c == 0.0 {
            return 0.0;
        }
        return dot(d, d) / (c * l.table.z);
    }
    if l.header.x == LIGHT_SPHERE {
        let cone = sphere_cone(p, l.a.xyz, l.a.w);
        if cone.ok {
            return 1.0 / (2.0 * PI * cone.one_minus_cos);
        }
    }
    return 0.0;
}
