// The raster pass on the GPU: the twin of `raster/cpu` (vertex.rs, assemble.rs' flat colour,
// tile.rs' shading, shade.rs' lighting). Prepended at build time: bsdf.wgsl, lights.wgsl,
// filter.wgsl, texture.wgsl and the per-light kernels of `raster/lighting.wgsl` (see
// `gpu/shader.rs`).
//
// Vertices are pulled from storage buffers by index rather than fed as vertex attributes, so
// each vertex knows its whole triangle: the flat colour (lit at the centroid with the plane's
// normal, as the CPU's assembly does) and the geometric normal (for shadow lookups) go to the
// fragment stage as flat attributes of the exact same values.

// Pipeline specialisations (`pipeline::Features`): code a frame does not need is compiled out.
// On llvmpipe an unused but inlined shadow lookup alone triples the fragment stage's time
// (measured: dragon 1024², 4.3 s against 1.2 s a frame), and llvmpipe inlines every call.
override SHADOWS: bool = true;
override AREA_LIGHTS: bool = true;
// Whether any draw lights per vertex (Gouraud) or per triangle (flat).
override VERTEX_LIGHTING: bool = true;
// Whether the frame writes TAA's motion vectors.
override MOTION: bool = true;
// Whether any drawn material has a texture.
override TEXTURES: bool = true;
// Whether any drawn material has an alpha cut-out.
override CUTOUTS: bool = true;
// Whether an environment map lights the view (image-based lighting, `image_based.wgsl`).
override IMAGE_BASED: bool = true;

struct View {
    clip_from_world: mat4x4<f32>,
    // Last frame's unjittered projection and this frame's (TAA motion vectors).
    prev_clip_from_world: mat4x4<f32>,
    unjittered_clip_from_world: mat4x4<f32>,
    // xyz: the eye's position (w = 1) or the direction towards the camera (w = 0, orthographic).
    eye: vec4<f32>,
    // Ambient radiance (rgb); w = the power of two the output is scaled by (`output_scale`).
    ambient: vec4<f32>,
    // x: punctual lights, y: emitters; z, w: the film's width and height.
    counts: vec4<u32>,
}

struct Draw {
    world_from_local: mat4x4<f32>,
    prev_world_from_local: mat4x4<f32>,
    // The inverse transpose of the upper 3×3 (columns), for normals.
    normal_matrix: mat3x3<f32>,
    material: u32,
    // 1 when the placement mirrors (windings reverse, as `math::placed_winding`).
    mirrored: u32,
}

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var<storage, read> materials: array<Material>;
@group(0) @binding(2) var<storage, read> punctual: array<Punctual>;
@group(0) @binding(3) var<storage, read> emitters: array<Emitter>;
@group(0) @binding(4) var<storage, read> emissive: array<EmissiveTriangle>;
@group(0) @binding(5) var<storage, read> shadow_lights: array<ShadowLight>;
@group(0) @binding(6) var<storage, read> shadow_maps: array<ShadowMap>;
@group(0) @binding(7) var<storage, read> shadow_depths: array<u32>;
@group(0) @binding(8) var<storage, read> shadow_pattern: array<vec2<f32>>;
@group(0) @binding(13) var<uniform> ibl: ImageBased;
// Bindings 9–12: the texture pool's parts (`texture::gpu::pool_declarations`).

// One mesh: positions as packed xyz triples, frames (per vertex the normal, then the tangent and
// bitangent sign), indices three per triangle, uvs as two vec4s a vertex: both sets
// (`mesh::uv_pair`: set 0 in xy, set 1 in zw), then the vertex colour (white without).
@group(1) @binding(0) var<storage, read> positions: array<f32>;
@group(1) @binding(1) var<storage, read> frames: array<vec4<f32>>;
@group(1) @binding(2) var<storage, read> indices: array<u32>;
@group(1) @binding(3) var<storage, read> uvs: array<vec4<f32>>;

@group(2) @binding(0) var<uniform> draw: Draw;

fn mesh_position(i: u32) -> vec3<f32> {
    return vec3<f32>(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
}

fn mesh_uv(i: u32) -> vec4<f32> {
    return uvs[2u * i];
}

fn mesh_color(i: u32) -> vec4<f32> {
    return uvs[2u * i + 1u];
}

fn mesh_normal(i: u32) -> vec3<f32> {
    return frames[2u * i].xyz;
}

fn mesh_tangent(i: u32) -> vec4<f32> {
    return frames[2u * i + 1u];
}

// The outgoing direction towards the viewer (`Eye`).
fn towards_eye(p: vec3<f32>) -> vec3<f32> {
    if view.eye.w == 0.0 {
        return view.eye.xyz;
    }
    return normalize_or_zero(view.eye.xyz - p);
}

// `Lighting::radiance`: outgoing radiance at p (unit shading normal n, plane normal ng, the
// surface's curvature for refraction of the map, the position's change per pixel step along x
// and y for a sun's glint).
fn radiance(m: Material, p: vec3<f32>, n: vec3<f32>, ng: vec3<f32>, curvature: f32, dpx: vec3<f32>, dpy: vec3<f32>) -> vec3<f32> {
    let wo = towards_eye(p);
    var l = m.emission.rgb + view.ambient.rgb * ambient_albedo(m) * m.emission.w;
    if IMAGE_BASED && ibl.info.x != 0u {
        l += ibl_reflected(ibl, m, n, wo, curvature, m.emission.w, dpx, dpy);
    }
    for (var i = 0u; i < view.counts.x; i++) {
        let light = punctual[i];
        let reflected = punctual_reflected(m, p, n, wo, light);
        if any(reflected != vec3<f32>(0.0)) {
            var visible = 1.0;
            if SHADOWS {
                visible = shadow_visibility(light.shadow, p, ng);
            }
            l += reflected * visible;
        }
    }
    if AREA_LIGHTS && dot(n, wo) > 0.0 {
        for (var e = 0u; e < view.counts.y; e++) {
            let emitter = emitters[e];
            var unoccluded = vec3<f32>(0.0);
            for (var t = emitter.first; t < emitter.first + emitter.count; t++) {
                unoccluded += area_reflected(m, p, n, wo, emissive[t]);
            }
            if any(unoccluded != vec3<f32>(0.0)) {
                var visible = 1.0;
                if SHADOWS {
                    visible = shadow_visibility(emitter.shadow, p, ng);
                }
                l += unoccluded * visible;
            }
        }
    }
    return l;
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(perspective, centroid) world: vec3<f32>,
    @location(1) @interpolate(perspective, centroid) normal: vec3<f32>,
    @location(2) @interpolate(perspective, centroid) color: vec3<f32>,
    @location(3) @interpolate(perspective, centroid) prev_world: vec3<f32>,
    @location(4) @interpolate(flat) flat_color: vec3<f32>,
    @location(5) @interpolate(flat) geometric_normal: vec3<f32>,
    // The triangle's centroid: a point of its plane, and where flat shading lights it.
    @location(6) @interpolate(flat) centroid: vec3<f32>,
    // The uv, at the pixel centre like `clip` (the footprint's derivatives need both there),
    // and the centroid's (flat shading reads textures once, there).
    @location(7) uv: vec4<f32>,
    @location(8) @interpolate(flat) centroid_uv: vec4<f32>,
    // The world-space tangent and bitangent sign, for normal maps (at the pixel centre, as uv).
    @location(9) tangent: vec4<f32>,
    // The vertex colour, and the centroid's for flat shading.
    @location(10) tint: vec4<f32>,
    @location(11) @interpolate(flat) centroid_tint: vec4<f32>,
    // The position in the mesh's frame, and the centroid's, for solid textures.
    @location(12) object: vec3<f32>,
    @location(13) @interpolate(flat) centroid_object: vec3<f32>,
    // The triangle's curvature (`shade::triangle_curvature`).
    @location(14) @interpolate(flat) curvature: f32,
}

// `shade::triangle_curvature`: the mean normal curvature along the edges.
fn triangle_curvature(p: array<vec3<f32>, 3>, n: array<vec3<f32>, 3>) -> f32 {
    var sum = 0.0;
    var edges = 0.0;
    for (var i = 0u; i < 3u; i++) {
        let j = (i + 1u) % 3u;
        let d = p[j] - p[i];
        let length2 = dot(d, d);
        if length2 > 0.0 {
            sum += dot(n[j] - n[i], d) / length2;
            edges += 1.0;
        }
    }
    return select(0.0, sum / edges, edges > 0.0);
}

fn placed(i: u32) -> vec3<f32> {
    return (draw.world_from_local * vec4<f32>(mesh_position(i), 1.0)).xyz;
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    let triangle = vertex / 3u;
    var corner = vertex % 3u;
    var first = array<u32, 3>(0u, 1u, 2u);
    if draw.mirrored != 0u {
        first = array<u32, 3>(0u, 2u, 1u);
    }
    let ids = array<u32, 3>(
        indices[3u * triangle + first[0]],
        indices[3u * triangle + first[1]],
        indices[3u * triangle + first[2]],
    );
    let id = ids[corner];
    let m = materials[draw.material];
    let corners = array<vec3<f32>, 3>(placed(ids[0]), placed(ids[1]), placed(ids[2]));
    let a = corners[0];
    let b = corners[1];
    let c = corners[2];
    let world = corners[corner];
    let normals = array<vec3<f32>, 3>(
        normalize_or_zero(draw.normal_matrix * mesh_normal(ids[0])),
        normalize_or_zero(draw.normal_matrix * mesh_normal(ids[1])),
        normalize_or_zero(draw.normal_matrix * mesh_normal(ids[2])),
    );
    let normal = normals[corner];
    var out: VertexOut;
    out.clip = view.clip_from_world * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = normal;
    out.prev_world = world;
    if MOTION {
        out.prev_world = (draw.prev_world_from_local * vec4<f32>(mesh_position(id), 1.0)).xyz;
    }
    let plane = normalize_or_zero(cross(b - a, c - a));
    out.geometric_normal = plane;
    out.centroid = (a + b + c) / 3.0;
    out.curvature = triangle_curvature(corners, normals);
    out.uv = mesh_uv(id);
    // Tangents run along the surface; a mirroring placement turns the bitangent around, which
    // the sign turns back (`raster::cpu::vertex::world_tangent`).
    let t = mesh_tangent(id);
    let handedness = select(1.0, -1.0, draw.mirrored != 0u);
    out.tangent = vec4<f32>(normalize_or_zero((draw.world_from_local * vec4<f32>(t.xyz, 0.0)).xyz), t.w * handedness);
    out.centroid_uv = (mesh_uv(ids[0]) + mesh_uv(ids[1]) + mesh_uv(ids[2])) / 3.0;
    out.tint = mesh_color(id);
    out.centroid_tint = (mesh_color(ids[0]) + mesh_color(ids[1]) + mesh_color(ids[2])) / 3.0;
    out.object = mesh_position(id);
    out.centroid_object = (mesh_position(ids[0]) + mesh_position(ids[1]) + mesh_position(ids[2])) / 3.0;
    out.color = vec3<f32>(0.0);
    out.flat_color = vec3<f32>(0.0);
    // One call of `radiance` per stage: llvmpipe inlines every call site, and each one costs
    // seconds of pipeline compilation.
    if VERTEX_LIGHTING && m.shading != SHADING_PHONG {
        // Gouraud: per-vertex lighting knows no face, the vertex normal stands in for the plane.
        // Flat: the front face lit at the centroid with the plane's normal, as the CPU's
        // assembly does (a two-sided back face is lit in the fragment stage).
        var at = world;
        var n = normal;
        var uv = out.uv;
        var tint = out.tint;
        var object = out.object;
        if m.shading == SHADING_FLAT {
            at = out.centroid;
            n = plane;
            uv = out.centroid_uv;
            tint = out.centroid_tint;
            object = out.centroid_object;
        }
        // Textures are read where the lighting is: at the vertex, or the centroid (point
        // lookups, as the CPU's vertex stage and assembly); then the vertex colour.
        var here = m;
        if TEXTURES && is_textured(m) {
            here = material_at(m, uv, vec4<f32>(0.0), vec4<f32>(0.0), object);
        }
        here = tinted(here, tint);
        // A lone vertex has no curvature to refract by (a thin slab), nor has a flat triangle.
        let lit = radiance(here, at, n, n, 0.0, vec3<f32>(0.0), vec3<f32>(0.0));
        out.color = lit;
        out.flat_color = lit;
    }
    return out;
}

struct FragmentOut {
    @location(0) color: vec4<f32>,
    @location(1) motion: vec2<f32>,
}

fn to_pixels(clip: vec4<f32>) -> vec2<f32> {
    let ndc = clip.xy / clip.w;
    return vec2<f32>((ndc.x + 1.0) * 0.5 * f32(view.counts.z), (1.0 - ndc.y) * 0.5 * f32(view.counts.w));
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> FragmentOut {
    // The uv footprint from the triangle's analytic gradients, as `tile.rs`' `surface_uv`:
    // q = 1/w and uv·q are affine in screen space, so their differences across the pixel quad
    // are their exact derivatives, and ∂uv/∂x = (∂(uv q)/∂x − uv ∂q/∂x)/q. Taken first, in
    // uniform control flow, as derivatives must be.
    let q = in.clip.w;
    let duv_dx = (dpdxFine(in.uv * q) - in.uv * dpdxFine(q)) / q;
    let duv_dy = (dpdyFine(in.uv * q) - in.uv * dpdyFine(q)) / q;
    // The world position's, the same way: with the uv ones, a bump map's gradient along the
    // surface (`tile.rs` takes it from the triangle's edges; a pixel's steps span its plane too).
    let dworld_dx = (dpdxFine(in.world * q) - in.world * dpdxFine(q)) / q;
    let dworld_dy = (dpdyFine(in.world * q) - in.world * dpdyFine(q)) / q;
    var m = materials[draw.material];
    if !front && m.two_sided == 0u {
        discard;
    }
    // The alpha test (`material::cutout`), at the pixel centre, before the depth write (a
    // discarding shader's fragments write depth only if kept). A blended surface is composited
    // instead, by its alpha, in the blending pipeline.
    let blends = CUTOUTS && m.cutout.z != 0.0;
    if CUTOUTS && !blends && is_cut(m, in.uv, in.tint) {
        discard;
    }
    var alpha = 1.0;
    if blends {
        alpha = alpha_at(m, in.uv, in.tint);
    }
    let ng = in.geometric_normal;
    var color: vec3<f32>;
    if m.shading == SHADING_GOURAUD {
        color = in.color;
    } else if m.shading == SHADING_FLAT && front {
        color = in.flat_color;
    } else {
        // The interpolated position, put back on the triangle's plane: attribute interpolation
        // (llvmpipe's centroid interpolation measurably so) leaves it off the plane by more
        // than the shadow lookups' receiver-plane test tolerates, which showed as acne along
        // edges under MSAA.
        var p = in.world - ng * dot(in.world - in.centroid, ng);
        // Normals that cancel where they are interpolated leave the plane's normal.
        let interpolated = try_normalize(in.normal);
        var n = select(ng, interpolated.v, interpolated.ok);
        var g = ng;
        var uv = in.uv;
        var dx = duv_dx;
        var dy = duv_dy;
        var tint = in.tint;
        var object = in.object;
        var curvature = in.curvature;
        if m.shading == SHADING_FLAT {
            curvature = 0.0;
            // A two-sided flat triangle seen from behind: lit at its centroid, facing the eye.
            p = in.centroid;
            n = -ng;
            g = -ng;
            uv = in.centroid_uv;
            tint = in.centroid_tint;
            object = in.centroid_object;
            dx = vec4<f32>(0.0);
            dy = vec4<f32>(0.0);
        } else if !front {
            n = -n;
        }
        if TEXTURES && is_textured(m) {
            m = material_at(m, uv, dx, dy, object);
            // A normal or bump map bends the per-pixel normal (`tile.rs`' `shade`).
            let side = select(ng, -ng, dot(ng, n) < 0.0);
            let mapped = mapped_direction(m);
            if mapped.w == 1.0 && m.shading == SHADING_PHONG {
                n = mapped_normal(n, in.tangent, side, mapped.xyz);
            }
            let bump = bump_gradient(m);
            if bump.w == 1.0 && m.shading == SHADING_PHONG {
                let second = bump.z == 1.0;
                let along_x = dot(bump.xy, select(duv_dx.xy, duv_dx.zw, second));
                let along_y = dot(bump.xy, select(duv_dy.xy, duv_dy.zw, second));
                n = bumped_normal(n, side, plane_gradient(dworld_dx, dworld_dy, along_x, along_y));
            }
        }
        m = tinted(m, tint);
        color = radiance(m, p, n, g, curvature, dworld_dx, dworld_dy);
    }
    var out: FragmentOut;
    out.color = vec4<f32>(color * view.ambient.w, alpha);
    let motion = to_pixels(view.unjittered_clip_from_world * vec4<f32>(in.world, 1.0))
        - to_pixels(view.prev_clip_from_world * vec4<f32>(in.prev_world, 1.0));
    out.motion = motion;
    return out;
}
