// Shadow depth on the GPU: the twin of `shadow/cpu.rs`. The GPU's rasterizer decides coverage
// (both faces), and each covered texel stores where its own ray (`ShadowView::ray`) meets the
// caster triangle's plane, computed in view space from the triangle's unsnapped vertices —
// linear depth in metres, as on the CPU, so `filter.wgsl` and `filter.rs` read the same kind
// of map.
//
// The nearest depth per texel is kept by an atomic maximum on 0xffffffff − bits(t) in a storage
// buffer: positive floats order as their bit patterns do, so this is the exact minimum of t,
// with 0 (the cleared buffer) meaning no caster (`shadow::encode_depth`). No float render
// target is needed, which llvmpipe's GL lacks; the hardware depth test (reversed Z) only spares
// work behind nearer casters. `nearest_depth` then keeps the map's nearest depth in the word
// after its texels, where `filter.wgsl` reads it: the map never leaves the device.

struct ShadowView {
    clip_from_world: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
    // x: half size (orthographic) or tan of the half field of view; y: 0 orthographic,
    // 1 perspective; z: texels per side.
    params: vec4<f32>,
}

@group(0) @binding(0) var<uniform> view: ShadowView;
@group(1) @binding(0) var<storage, read> positions: array<f32>;
@group(1) @binding(1) var<storage, read> indices: array<u32>;
// A caster's placement, and its material (x) where it has a cut-out (`cutout.wgsl`).
struct Caster {
    world_from_local: mat4x4<f32>,
    material: vec4<u32>,
}
@group(2) @binding(0) var<uniform> caster: Caster;
@group(0) @binding(1) var<storage, read_write> depths: array<atomic<u32>>;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    // The triangle's plane in view space, n·q = c (n unit).
    @location(0) @interpolate(flat) plane: vec4<f32>,
}

fn corner(triangle: u32, k: u32) -> vec3<f32> {
    let i = indices[3u * triangle + k];
    let local = vec3<f32>(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
    return (caster.world_from_local * vec4<f32>(local, 1.0)).xyz;
}

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32) -> VertexOut {
    return caster_vertex(vertex);
}

fn caster_vertex(vertex: u32) -> VertexOut {
    let triangle = vertex / 3u;
    let world = corner(triangle, vertex % 3u);
    let q0 = (view.view_from_world * vec4<f32>(corner(triangle, 0u), 1.0)).xyz;
    let q1 = (view.view_from_world * vec4<f32>(corner(triangle, 1u), 1.0)).xyz;
    let q2 = (view.view_from_world * vec4<f32>(corner(triangle, 2u), 1.0)).xyz;
    let normal = cross(q1 - q0, q2 - q0);
    let len = length(normal);
    var out: VertexOut;
    out.clip = view.clip_from_world * vec4<f32>(world, 1.0);
    if len <= 0.0 {
        // Degenerate: no plane, no shadow (the CPU skips it). Sent outside the clip volume.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        out.plane = vec4<f32>(0.0);
        return out;
    }
    let n = normal / len;
    out.plane = vec4<f32>(n, dot(n, q0));
    return out;
}

@fragment
fn fs_main(in: VertexOut) {
    store_depth(in.clip, in.plane);
}

// Keeps the nearest depth where the texel at `clip` meets the caster's `plane`.
fn store_depth(clip: vec4<f32>, plane: vec4<f32>) {
    // The texel centre's map point (`ShadowView::texel_center`) and its ray.
    let res = view.params.z;
    let xy = vec2<f32>(clip.x / res * 2.0 - 1.0, 1.0 - clip.y / res * 2.0);
    var o = vec3<f32>(xy * view.params.x, 0.0);
    var d = vec3<f32>(0.0, 0.0, -1.0);
    if view.params.y != 0.0 {
        o = vec3<f32>(0.0);
        d = vec3<f32>(xy * view.params.x, -1.0);
    }
    let nd = dot(plane.xyz, d);
    if nd == 0.0 {
        discard;
    }
    let t = (plane.w - dot(plane.xyz, o)) / nd;
    if t <= 0.0 {
        discard;
    }
    let texel = u32(clip.y) * u32(res) + u32(clip.x);
    atomicMax(&depths[texel], 0xffffffffu - bitcast<u32>(t));
}

var<workgroup> group_nearest: atomic<u32>;

// The map's nearest depth: the maximum word over the texels, into word resolution². Each
// invocation folds a strided run of words, each workgroup its invocations, then one atomic per
// workgroup.
@compute @workgroup_size(256)
fn nearest_depth(
    @builtin(global_invocation_id) id: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let texels = u32(view.params.z) * u32(view.params.z);
    let stride = groups.x * 256u;
    var best = 0u;
    for (var i = id.x; i < texels; i += stride) {
        best = max(best, atomicLoad(&depths[i]));
    }
    atomicMax(&group_nearest, best);
    workgroupBarrier();
    if local == 0u {
        atomicMax(&depths[texels], atomicLoad(&group_nearest));
    }
}
