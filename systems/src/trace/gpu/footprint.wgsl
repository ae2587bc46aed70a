// Texture footprints for the GPU tracer: the WGSL twin of `trace/footprint.rs` (pbrt-v4's
// camera-approximated differentials, scaled by max(1/8, 1/√spp)) and of
// `TraceScene::uv_differential` and `surface_gradient`.

// `TraceCamera::film_position`: the film position whose ray passes through p (ok false behind a
// pinhole).
struct FilmPosition {
    ok: bool,
    film: vec2<f32>,
}

fn film_position(p: vec3<f32>) -> FilmPosition {
    let d = p - params.origin.xyz;
    var x = dot(d, params.right.xyz);
    var y = dot(d, params.up.xyz);
    if params.orthographic == 0u {
        let z = dot(d, params.forward.xyz);
        if z <= 0.0 {
            return FilmPosition(false, vec2<f32>(0.5));
        }
        x /= z;
        y /= z;
    }
    return FilmPosition(true, vec2<f32>(0.5 + 0.5 * x / params.half_extent.x, 0.5 - 0.5 * y / params.half_extent.y));
}

// One pixel step's ray met with the plane through p with normal n, minus p, scaled.
fn footprint_step(film: vec2<f32>, offset: vec2<f32>, p: vec3<f32>, n: vec3<f32>, scale: f32) -> vec3<f32> {
    let ray = camera_ray(film + offset);
    let denom = dot(ray.dir, n);
    if abs(denom) < 1e-12 {
        return vec3<f32>(0.0);
    }
    let t = dot(p - ray.origin, n) / denom;
    return (ray.origin + ray.dir * t - p) * scale;
}

// `TraceScene::uv_differential`: how the hit's uvs (both sets) move when its point moves by dp.
fn uv_differential(si: Interaction, dp: vec3<f32>) -> vec4<f32> {
    let inst = instances[si.instance];
    if inst.is_sphere != 0u {
        let s = inst.sphere;
        let n = ((inst.object_from_world * vec4<f32>(si.p, 1.0)).xyz - s.xyz) / s.w;
        let dn = (inst.object_from_world * vec4<f32>(dp, 0.0)).xyz / s.w;
        let around = n.x * n.x + n.z * n.z;
        if around < 1e-12 {
            return vec4<f32>(0.0);
        }
        let du = (n.z * dn.x - n.x * dn.z) / (around * 6.28318530717959);
        let dv = -dn.y / (sqrt(around) * PI);
        return vec4<f32>(du, dv, du, dv);
    }
    let edges = hit_edges(si);
    let basis = dual_basis(edges.e1, edges.e2);
    if !basis.ok {
        return vec4<f32>(0.0);
    }
    return edges.d1 * dot(basis.g1, dp) + edges.d2 * dot(basis.g2, dp);
}

// `TraceScene::hit_edges`: a triangle hit's edges placed in the world, and the uv pairs'
// differences along them.
struct HitEdges {
    e1: vec3<f32>,
    e2: vec3<f32>,
    d1: vec4<f32>,
    d2: vec4<f32>,
}

fn hit_edges(si: Interaction) -> HitEdges {
    let m = instances[si.instance].world_from_object;
    let tri = triangles[si.slot];
    let v = pool_triangle(si.instance, si.prim);
    let uv0 = pool_uv(v.x);
    return HitEdges(
        (m * vec4<f32>(tri.v1.xyz - tri.v0.xyz, 0.0)).xyz,
        (m * vec4<f32>(tri.v2.xyz - tri.v0.xyz, 0.0)).xyz,
        pool_uv(v.y) - uv0,
        pool_uv(v.z) - uv0,
    );
}

// `TraceScene::surface_gradient`: the world gradient along the surface of a function whose
// gradient in uv set 0 (or 1, where `second`) is g: `plane_gradient` on a triangle, the change
// along each world axis on a sphere.
fn surface_gradient(si: Interaction, second: bool, g: vec2<f32>) -> vec3<f32> {
    if instances[si.instance].is_sphere != 0u {
        var out = vec3<f32>(0.0);
        for (var axis = 0u; axis < 3u; axis++) {
            var dp = vec3<f32>(0.0);
            dp[axis] = 1.0;
            let duv = uv_differential(si, dp);
            out[axis] = dot(g, select(duv.xy, duv.zw, second));
        }
        return out;
    }
    let edges = hit_edges(si);
    let d1 = select(edges.d1.xy, edges.d1.zw, second);
    let d2 = select(edges.d2.xy, edges.d2.zw, second);
    return plane_gradient(edges.e1, edges.e2, dot(g, d1), dot(g, d2));
}

// `Material::at` through `TraceScene::material_at`: the hit's material with its textures read
// at the hit's footprint.
fn material_at_hit(si: Interaction) -> Material {
    let m = materials[si.material];
    if !is_textured(m) {
        return m;
    }
    let scale = max(1.0 / sqrt(f32(max(params.spp, 1u))), 0.125);
    let film = film_position(si.p).film;
    let pixel = vec2<f32>(1.0 / f32(params.width), 1.0 / f32(params.height));
    let dpdx = footprint_step(film, vec2<f32>(pixel.x, 0.0), si.p, si.ng, scale);
    let dpdy = footprint_step(film, vec2<f32>(0.0, pixel.y), si.p, si.ng, scale);
    return material_at(m, si.uv, uv_differential(si, dpdx), uv_differential(si, dpdy), si.p_object);
}

// `sphere_uv`: the uv of a unit-sphere direction, as `mesh::sphere` lays it out.
fn sphere_uv(n: vec3<f32>) -> vec2<f32> {
    var phi = atan2(-n.z, n.x);
    if phi < 0.0 {
        phi += 6.28318530717959;
    }
    return vec2<f32>(phi / 6.28318530717959, acos(clamp(n.y, -1.0, 1.0)) / PI);
}
