// Light arriving at a surface point: the WGSL twin of `light/punctual.rs` (`incident`) and
// `light/area.rs` (`faces`, `polygon_projected_solid_angle`). `light/gpu.rs` writes the records.
// Needs `bsdf.wgsl` before it (TINY_LENGTH, `try_normalize`).

const LIGHT_POINT: u32 = 0u;
const LIGHT_SPOT: u32 = 1u;
const LIGHT_DIRECTIONAL: u32 = 2u;
// A light without shadow maps.
const NO_SHADOW: u32 = 0xffffffffu;

// 64 bytes (`light::gpu::write_punctual`).
struct Punctual {
    kind: u32,
    // Index of the light's maps in the shadow tables, or NO_SHADOW.
    shadow: u32,
    // The range as f32 bits (`PointLight::range`); 0 for none.
    range: u32,
    // 1: the Lambertian part alone (an environment map's sun, `PunctualSource::diffuse_only`).
    diffuse_only: u32,
    // xyz position; w = cos of the spot's inner angle.
    position: vec4<f32>,
    // xyz the unit direction the light shines (spot) or travels (directional); w = cos outer.
    direction: vec4<f32>,
    // Radiant intensity (point, spot) or irradiance (directional).
    power: vec4<f32>,
}

// 80 bytes: one emissive triangle; v0.w = 1 for two-sided emitters.
struct EmissiveTriangle {
    v0: vec4<f32>,
    v1: vec4<f32>,
    v2: vec4<f32>,
    radiance: vec4<f32>,
    normal: vec4<f32>,
}

// 16 bytes: one emissive mesh, its triangles `first .. first + count`.
struct Emitter {
    first: u32,
    count: u32,
    shadow: u32,
    pad: u32,
}

struct Incident {
    ok: bool,
    wi: vec3<f32>,
    irradiance: vec3<f32>,
}

fn smoothstep_edges(edge0: f32, edge1: f32, x: f32) -> f32 {
    if edge1 <= edge0 {
        return select(0.0, 1.0, x >= edge1);
    }
    let t = clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// `light::range_window`; range 0 stands for none.
fn range_window(distance: f32, range: f32) -> f32 {
    if range <= 0.0 {
        return 1.0;
    }
    let r = distance / range;
    return clamp(1.0 - r * r * r * r, 0.0, 1.0);
}

// `PunctualLight::incident`: not ok where the light sends nothing.
fn punctual_incident(l: Punctual, p: vec3<f32>) -> Incident {
    if l.kind == LIGHT_DIRECTIONAL {
        return Incident(true, -l.direction.xyz, l.power.rgb);
    }
    let d = l.position.xyz - p;
    let distance = length(d);
    if distance <= 0.0 {
        return Incident(false, vec3<f32>(0.0), vec3<f32>(0.0));
    }
    let wi = d / distance;
    var falloff = range_window(distance, bitcast<f32>(l.range));
    if l.kind == LIGHT_SPOT {
        falloff *= smoothstep_edges(l.direction.w, l.position.w, dot(-wi, l.direction.xyz));
    }
    if falloff <= 0.0 {
        return Incident(false, vec3<f32>(0.0), vec3<f32>(0.0));
    }
    return Incident(true, wi, l.power.rgb * falloff / (distance * distance));
}

// `EmissiveTriangle::faces`.
fn emitter_faces(t: EmissiveTriangle, p: vec3<f32>) -> bool {
    return t.v0.w != 0.0 || dot(p - t.v0.xyz, t.normal.xyz) > 0.0;
}

struct Projected {
    ok: bool,
    // ∫ cos θ dω over the part above the horizon (sr).
    value: f32,
    // Unit direction towards that part's centroid.
    wi: vec3<f32>,
}

// `polygon_projected_solid_angle` for a triangle: clip to the horizon of (p, n), then Lambert's
// formula ½ Σ θᵢ n·γᵢ.
fn polygon_projected_solid_angle(p: vec3<f32>, n: vec3<f32>, t: EmissiveTriangle) -> Projected {
    let none = Projected(false, 0.0, vec3<f32>(0.0));
    var polygon = array<vec3<f32>, 3>(t.v0.xyz, t.v1.xyz, t.v2.xyz);
    var clipped: array<vec3<f32>, 4>;
    var count = 0u;
    for (var i = 0u; i < 3u; i++) {
        let a = polygon[i] - p;
        let b = polygon[(i + 1u) % 3u] - p;
        let da = dot(n, a);
        let db = dot(n, b);
        if da >= 0.0 {
            clipped[count] = a;
            count++;
        }
        if (da >= 0.0) != (db >= 0.0) {
            clipped[count] = a + (b - a) * (da / (da - db));
            count++;
        }
    }
    if count < 3u {
        return none;
    }
    var sum = 0.0;
    var centroid = vec3<f32>(0.0);
    for (var i = 0u; i < count; i++) {
        let a = try_normalize(clipped[i]);
        let b = try_normalize(clipped[(i + 1u) % count]);
        if !a.ok || !b.ok {
            return none;
        }
        centroid += clipped[i];
        let cross_ab = cross(a.v, b.v);
        let sin_ab = length(cross_ab);
        if sin_ab > 0.0 {
            let theta = atan2(sin_ab, dot(a.v, b.v));
            sum += theta * dot(n, cross_ab / sin_ab);
        }
    }
    let direction = try_normalize(centroid);
    if !direction.ok {
        return none;
    }
    return Projected(true, 0.5 * abs(sum), direction.v);
}
