// The trace pass on the GPU: one sample per pixel per dispatch, each invocation one pixel's
// path, added into the film's f32 batch sums (the host folds batches into its f64 film). The
// WGSL twin of `trace/integrators/path.rs` (and `direct`, its max_depth-2 case), with the
// camera of `trace/camera.rs` and the sample streams of `sampling/sampler.rs`.

const INTEGRATOR_PATH: u32 = 0u;
const INTEGRATOR_DIRECT: u32 = 1u;
// pbrt's ShadowEpsilon: shadow rays to a point stop 10⁻⁴ of the way short of it.
const SHADOW_END: f32 = 0.9999;

// 144 bytes (`trace::gpu::TraceParams`).
struct Params {
    origin: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    forward: vec4<f32>,
    // Perspective: tan of the half angles; orthographic: half extents in metres.
    half_extent: vec2<f32>,
    orthographic: u32,
    integrator: u32,
    width: u32,
    height: u32,
    // The sample index of this dispatch and the pass's samples per pixel (for stratification).
    sample: u32,
    spp: u32,
    seed: vec2<u32>,
    sampler: u32,
    max_depth: i32,
    rr_depth: u32,
    lights: u32,
    // The environment's light index, or NONE.
    environment: u32,
    instances: u32,
    tlas_root: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> nodes: array<Node>;
@group(0) @binding(2) var<storage, read> triangles: array<LeafTriangle>;
@group(0) @binding(3) var<storage, read> instances: array<Instance>;
// TLAS leaf order (instance indices), then per emitting instance its triangles' light indices.
@group(0) @binding(4) var<storage, read> lookup: array<u32>;
@group(0) @binding(5) var<storage, read> materials: array<Material>;
@group(0) @binding(6) var<storage, read> lights: array<TraceLight>;
// Per pixel: the batch's Σ L (xyz) and Σ L² (xyz).
@group(0) @binding(7) var<storage, read_write> film: array<vec4<f32>>;
// Bindings 8 and 12–14: the engine's texture pool's parts (`texture::gpu::pool_declarations`).
// The engine's vertex pool (`mesh/gpu.rs`), shared with the raster and shadow passes: indices
// (three per triangle, naming pool vertices), frames (per vertex the normal, then the tangent and
// bitangent sign) and uvs (per vertex both sets, `uv_pair`, then the vertex colour).
@group(0) @binding(9) var<storage, read> pool_indices: array<u32>;
@group(0) @binding(10) var<storage, read> pool_frames: array<vec4<f32>>;
@group(0) @binding(11) var<storage, read> pool_uvs: array<vec4<f32>>;
// The environment map's record and tables (`environment.wgsl`; four zero words without one).
@group(0) @binding(15) var<storage, read> environment_table: array<u32>;

fn environment_word(i: u32) -> u32 {
    return environment_table[i];
}

// The pool's vertices of triangle `prim` of an instance's mesh.
fn pool_triangle(instance: u32, prim: u32) -> vec3<u32> {
    let t = instances[instance].pool.x + prim;
    return vec3<u32>(pool_indices[3u * t], pool_indices[3u * t + 1u], pool_indices[3u * t + 2u]);
}

fn pool_normal(v: u32) -> vec3<f32> {
    return pool_frames[2u * v].xyz;
}

fn pool_tangent(v: u32) -> vec4<f32> {
    return pool_frames[2u * v + 1u];
}

fn pool_uv(v: u32) -> vec4<f32> {
    return pool_uvs[2u * v];
}

fn pool_color(v: u32) -> vec4<f32> {
    return pool_uvs[2u * v + 1u];
}

// `TraceMesh::uv_and_color`: both uv sets and the vertex colour at barycentrics b of the
// triangle with pool vertices v.
struct UvAndColor {
    uv: vec4<f32>,
    color: vec4<f32>,
}

fn pool_uv_and_color(v: vec3<u32>, b: vec3<f32>) -> UvAndColor {
    let uv = b.x * pool_uv(v.x) + b.y * pool_uv(v.y) + b.z * pool_uv(v.z);
    let color = b.x * pool_color(v.x) + b.y * pool_color(v.y) + b.z * pool_color(v.z);
    return UvAndColor(uv, color);
}

// --- Hit points (`TraceScene::interaction`) ---

struct Interaction {
    p: vec3<f32>,
    p_error: vec3<f32>,
    ng: vec3<f32>,
    ns: vec3<f32>,
    uv: vec4<f32>,
    // World-space tangent and bitangent sign (`mesh::tangents`).
    tangent: vec4<f32>,
    // The vertex colour (white without).
    color: vec4<f32>,
    // The point in its mesh's frame (solid textures).
    p_object: vec3<f32>,
    material: u32,
    instance: u32,
    prim: u32,
    // The leaf slot of a triangle hit (its vertices).
    slot: u32,
}

fn interaction(ray: Ray, hit: Hit) -> Interaction {
    var p_obj = vec3<f32>(0.0);
    var err_obj = vec3<f32>(0.0);
    var n_obj = vec3<f32>(0.0);
    var ns_obj = vec3<f32>(0.0);
    var uv = vec4<f32>(0.0);
    var t_obj = vec4<f32>(0.0);
    var color = vec4<f32>(1.0);
    var prim = 0u;
    if instances[hit.instance].is_sphere != 0u {
        let sphere = instances[hit.instance].sphere;
        let sp = sphere_point(local_ray(hit.instance, ray), hit.t, sphere.xyz, sphere.w);
        p_obj = sp.p;
        err_obj = sp.error;
        n_obj = (sp.p - sphere.xyz) / sphere.w;
        ns_obj = n_obj;
        uv = sphere_uv(n_obj).xyxy;
        // Along +u (∂n/∂φ), the bitangent up the image, as `TraceScene::interaction`.
        let along = try_normalize(vec3<f32>(n_obj.z, 0.0, -n_obj.x));
        t_obj = vec4<f32>(select(vec3<f32>(1.0, 0.0, 0.0), along.v, along.ok), 1.0);
    } else {
        let tri = triangles[hit.slot];
        let b = hit.b;
        p_obj = b.x * tri.v0.xyz + b.y * tri.v1.xyz + b.z * tri.v2.xyz;
        // pbrt-v4 §6.8.6: barycentric reconstruction error.
        err_obj = gamma(7.0) * (abs(b.x * tri.v0.xyz) + abs(b.y * tri.v1.xyz) + abs(b.z * tri.v2.xyz));
        n_obj = cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz);
        prim = bitcast<u32>(tri.v0.w);
        let v = pool_triangle(hit.instance, prim);
        ns_obj = b.x * pool_normal(v.x) + b.y * pool_normal(v.y) + b.z * pool_normal(v.z);
        let at = pool_uv_and_color(v, b);
        uv = at.uv;
        color = at.color;
        t_obj = b.x * pool_tangent(v.x) + b.y * pool_tangent(v.y) + b.z * pool_tangent(v.z);
    }
    let m = instances[hit.instance].world_from_object;
    let normal_matrix = instances[hit.instance].normal_matrix;
    let p = (m * vec4<f32>(p_obj, 1.0)).xyz;
    let p_error = transform_error(m, p_obj, err_obj);
    let ng = normalize_or_zero(normal_matrix * n_obj);
    let shading = try_normalize(normal_matrix * ns_obj);
    var ns = select(ng, shading.v, shading.ok);
    // Shading normals point to the geometric normal's side.
    if dot(ns, ng) < 0.0 {
        ns = -ns;
    }
    // A mirroring placement turns the bitangent around; the sign turns it back.
    let handedness = select(1.0, -1.0, determinant(mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz)) < 0.0);
    let tangent = vec4<f32>(normalize_or_zero((m * vec4<f32>(t_obj.xyz, 0.0)).xyz), t_obj.w * handedness);
    return Interaction(p, p_error, ng, ns, uv, tangent, color, p_obj, instances[hit.instance].material, hit.instance, prim, hit.slot);
}

// --- The integrator's helpers (`integrators/mod.rs`) ---

struct ShadingSide {
    ok: bool,
    frame: Frame,
    ng: vec3<f32>,
}

// `shading_frame`: the frame on wo's side; not ok at the back of a one-sided, opaque surface.
fn shading_frame(si: Interaction, m: Material, wo: vec3<f32>) -> ShadingSide {
    let front = dot(wo, si.ng) > 0.0;
    if surface_transmits(m) || front {
        return ShadingSide(true, frame_from_normal(si.ns), si.ng);
    }
    return ShadingSide(m.two_sided != 0u, frame_from_normal(-si.ns), -si.ng);
}

fn emitted(si: Interaction, m: Material, wo: vec3<f32>) -> vec3<f32> {
    if max(m.emission.r, max(m.emission.g, m.emission.b)) > 0.0 && (m.two_sided != 0u || dot(wo, si.ng) > 0.0) {
        return m.emission.rgb;
    }
    return vec3<f32>(0.0);
}

fn spawn(si: Interaction, w: vec3<f32>) -> Ray {
    return Ray(offset_origin(si.p, si.p_error, si.ng, w), w);
}

fn power_heuristic(a: f32, b: f32) -> f32 {
    let a2 = a * a;
    let b2 = b * b;
    if a2 + b2 == 0.0 {
        return 0.0;
    }
    if a2 > 3.0e38 {
        return 1.0;
    }
    return a2 / (a2 + b2);
}

fn allows(max_depth: i32, segments: u32) -> bool {
    return max_depth < 0 || i32(segments) <= max_depth;
}

fn is_finite3(v: vec3<f32>) -> bool {
    let exponent = bitcast<vec3<u32>>(v) & vec3<u32>(0x7f800000u);
    return all(exponent != vec3<u32>(0x7f800000u));
}

// `path::radiance`: next-event estimation, MIS with the power heuristic, Russian roulette.
fn path_radiance(first: Ray, sampler: ptr<function, PixelSampler>, max_depth: i32) -> vec3<f32> {
    var ray = first;
    var l = vec3<f32>(0.0);
    var beta = vec3<f32>(1.0);
    var prev_pdf = 0.0;
    var prev_delta = true;
    var prev_p = ray.origin;
    var eta_scale = 1.0;
    var segments = 1u;
    loop {
        let hit = scene_intersect(ray, T_FAR);
        if !hit.ok {
            if params.environment != NONE {
                let dir = normalize(ray.dir);
                var w = 1.0;
                if !prev_delta {
                    w = power_heuristic(prev_pdf, pdf_environment(dir));
                }
                l += beta * environment_radiance(dir) * w;
            }
            break;
        }
        var si = interaction(ray, hit);
        // Textures, then the vertex colour (`Material::at`).
        let m = tinted(material_at_hit(si), si.color);
        // A normal or bump map bends the shading normal (`TraceScene::material_at`).
        let mapped = mapped_direction(m);
        if mapped.w == 1.0 {
            si.ns = mapped_normal(si.ns, si.tangent, si.ng, mapped.xyz);
        }
        let bump = bump_gradient(m);
        if bump.w == 1.0 {
            si.ns = bumped_normal(si.ns, si.ng, surface_gradient(si, bump.z == 1.0, bump.xy));
        }
        let wo = -normalize(ray.dir);

        let le = emitted(si, m, wo);
        if any(le != vec3<f32>(0.0)) {
            var w = 1.0;
            if !prev_delta {
                w = power_heuristic(prev_pdf, pdf_emitter(si.instance, si.prim, prev_p, si.p, si.ng));
            }
            l += beta * le * w;
        }
        if !allows(max_depth, segments + 1u) {
            break;
        }
        let side = shading_frame(si, m, wo);
        if !side.ok {
            break;
        }
        let wo_local = to_local(side.frame, wo);

        // Next-event estimation: one light sample, weighted against BSDF sampling. The light
        // draws come first and always (two dimensions of the stream), as on the CPU.
        if !surface_is_delta(m) {
            let u_light = next_1d(sampler);
            let u = next_2d(sampler);
            let ls = sample_lights(si.p, u_light, u);
            if ls.ok {
                let wi_local = to_local(side.frame, ls.wi);
                let f = surface_eval_local(m, wo_local, wi_local) * abs(wi_local.z);
                if any(f != vec3<f32>(0.0)) && dot(ls.wi, side.ng) * wi_local.z > 0.0 {
                    let origin = offset_origin(si.p, si.p_error, si.ng, ls.wi);
                    var shadow = Ray(origin, ls.wi);
                    var t_max = T_FAR;
                    if ls.distance < T_FAR {
                        shadow = Ray(origin, si.p + ls.wi * ls.distance - origin);
                        t_max = SHADOW_END;
                    }
                    if !scene_occluded(shadow, t_max) {
                        var w = 1.0;
                        if !ls.delta {
                            w = power_heuristic(ls.pdf, surface_pdf_local(m, wo_local, wi_local));
                        }
                        l += beta * f * ls.radiance * (w / ls.pdf);
                    }
                }
            }
        }

        let u1 = next_1d(sampler);
        let u2 = next_2d(sampler);
        let bs = surface_sample_local(m, wo_local, u1, u2);
        if !bs.ok {
            break;
        }
        let wi = to_world(side.frame, bs.wi);
        if dot(wi, side.ng) * bs.wi.z <= 0.0 {
            break; // Shading and geometric normals disagree: the light leak is refused.
        }
        beta *= bs.weight;
        if all(beta == vec3<f32>(0.0)) {
            break;
        }
        if bs.eta != 1.0 {
            eta_scale *= bs.eta * bs.eta;
        }
        prev_pdf = bs.pdf;
        prev_delta = bs.delta;
        prev_p = si.p;
        ray = spawn(si, wi);
        segments += 1u;

        // Russian roulette (Mitsuba 3's rule): survive with q = min(max(β)·η², 0.95).
        if segments > params.rr_depth {
            let q = min(max(beta.x, max(beta.y, beta.z)) * eta_scale, 0.95);
            if next_1d(sampler) >= q {
                break;
            }
            beta /= q;
        }
    }
    return l;
}

// `TraceCamera::ray` through film position (u, v) ∈ [0, 1]², v down.
fn camera_ray(film_pos: vec2<f32>) -> Ray {
    let sx = (2.0 * film_pos.x - 1.0) * params.half_extent.x;
    let sy = -(2.0 * film_pos.y - 1.0) * params.half_extent.y;
    if params.orthographic != 0u {
        return Ray(params.origin.xyz + sx * params.right.xyz + sy * params.up.xyz, params.forward.xyz);
    }
    return Ray(params.origin.xyz, normalize(sx * params.right.xyz + sy * params.up.xyz + params.forward.xyz));
}

@compute @workgroup_size(8, 8)
fn trace_sample(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.width || id.y >= params.height {
        return;
    }
    let pixel = id.y * params.width + id.x;
    var sampler = pixel_sampler(params.sampler, params.seed, pixel, params.sample, params.spp);
    let jitter = next_2d(&sampler);
    let film_pos = vec2<f32>(
        (f32(id.x) + jitter.x) / f32(params.width),
        (f32(id.y) + jitter.y) / f32(params.height),
    );
    var max_depth = params.max_depth;
    if params.integrator == INTEGRATOR_DIRECT {
        max_depth = select(min(max_depth, 2), 2, max_depth < 0);
    }
    var l = path_radiance(camera_ray(film_pos), &sampler, max_depth);
    // A sample that went numerically wrong counts as zero, as on the CPU.
    if !is_finite3(l) {
        l = vec3<f32>(0.0);
    }
    film[2u * pixel] += vec4<f32>(l, 0.0);
    film[2u * pixel + 1u] += vec4<f32>(l * l, 0.0);
}

// --- Ray queries for tests and benchmarks: closest hit and occlusion of given rays ---

// Per ray: origin and t_max, then direction.
@group(0) @binding(16) var<storage, read> probe_rays: array<vec4<f32>>;
// Per ray: the bits of t (of −1: no hit), instance, triangle index, occluded before t_max (1/0).
@group(0) @binding(17) var<storage, read_write> probe_hits: array<vec4<u32>>;

@compute @workgroup_size(64)
fn probe(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = id.x + id.y * groups.x * 64u;
    if i >= arrayLength(&probe_hits) {
        return;
    }
    let ray = Ray(probe_rays[2u * i].xyz, probe_rays[2u * i + 1u].xyz);
    let t_max = probe_rays[2u * i].w;
    let hit = scene_intersect(ray, t_max);
    var out = vec4<u32>(bitcast<u32>(-1.0), 0u, 0u, 0u);
    if hit.ok {
        var prim = 0u;
        if instances[hit.instance].is_sphere == 0u {
            prim = bitcast<u32>(triangles[hit.slot].v0.w);
        }
        out = vec4<u32>(bitcast<u32>(hit.t), hit.instance, prim, 0u);
    }
    out.w = select(0u, 1u, scene_occluded(ray, t_max));
    probe_hits[i] = out;
}
