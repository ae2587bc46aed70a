// Shadow-map lookups: the WGSL twin of `shadow/filter.rs` and `shadow/view.rs` — the same
// receiver-plane method, Hard/PCF/PCSS filters, bias model, cube-face continuation and cascade
// blending. The maps hold linear depth (metres along the map's view axis), not z/w, in one
// storage buffer, as the words of `encode_depth` (each map's texels, then its nearest depth);
// a lookup reads texels with plain loads and compares them itself, so nothing here depends on
// a depth buffer's format or a comparison sampler. `shadow/gpu.rs` writes the tables. Needs
// `bsdf.wgsl` before it, and storage globals named `shadow_lights`, `shadow_maps`,
// `shadow_depths` (u32) and `shadow_pattern` (vec2) from the shader using it.

const LAYOUT_SPOT: u32 = 0u;
const LAYOUT_CUBE: u32 = 1u;
const LAYOUT_CASCADES: u32 = 2u;
const FILTER_HARD: u32 = 0u;
const FILTER_PCF: u32 = 1u;
const FILTER_PCSS: u32 = 2u;
const PROJECTION_ORTHOGRAPHIC: u32 = 0u;
// The depth a texel without a caster reads as: the largest finite f32.
const NO_CASTER_DEPTH: f32 = 3.40282347e38;
// `filter::MAX_SLOPE`.
const MAX_SLOPE: f32 = 10.0;

// One light's maps and filter (`LightShadow`), 96 bytes.
struct ShadowLight {
    map_layout: u32,
    filter_kind: u32,
    first_map: u32,
    map_count: u32,
    first_tap: u32,
    taps: u32,
    // PCF's radius in texels.
    pcf_radius: f32,
    pad: u32,
    // Spot and cube: the light's position. Cascades: the light's travel direction.
    origin: vec4<f32>,
    // Cascades: the camera's eye (xyz) and the blend fraction (w).
    eye: vec4<f32>,
    // Cascades: the camera's forward axis.
    forward: vec4<f32>,
    // Constant, slope and normal bias (texels); w = the PCSS light size.
    bias: vec4<f32>,
}

// One depth map (`DepthMap` + `ShadowView`), 176 bytes. `present` is 0 for a face or cascade
// that saw no caster.
struct ShadowMap {
    present: u32,
    resolution: u32,
    offset: u32,
    projection: u32,
    view_from_world: mat4x4<f32>,
    world_from_view: mat4x4<f32>,
    // half size (orthographic) or tan of the half field of view; near; far; unused.
    params: vec4<f32>,
    // Cascades: the view depths this cascade covers, x .. y.
    range: vec4<f32>,
}

fn cube_face(d: vec3<f32>) -> u32 {
    let a = abs(d);
    if a.x >= a.y && a.x >= a.z {
        return select(1u, 0u, d.x >= 0.0);
    }
    if a.y >= a.z {
        return select(3u, 2u, d.y >= 0.0);
    }
    return select(5u, 4u, d.z >= 0.0);
}

fn transform_point(m: mat4x4<f32>, p: vec3<f32>) -> vec3<f32> {
    return (m * vec4<f32>(p, 1.0)).xyz;
}

fn transform_vector(m: mat4x4<f32>, v: vec3<f32>) -> vec3<f32> {
    return (m * vec4<f32>(v, 0.0)).xyz;
}

// `ShadowView::project`: map coordinates and linear depth; ok = false behind a perspective map.
struct MapPoint {
    ok: bool,
    xy: vec2<f32>,
    depth: f32,
}

fn map_project(m: ShadowMap, q: vec3<f32>) -> MapPoint {
    let depth = -q.z;
    if m.projection == PROJECTION_ORTHOGRAPHIC {
        return MapPoint(true, q.xy / m.params.x, depth);
    }
    if depth > 0.0 {
        return MapPoint(true, q.xy / (depth * m.params.x), depth);
    }
    return MapPoint(false, vec2<f32>(0.0), 0.0);
}

struct Ray {
    o: vec3<f32>,
    d: vec3<f32>,
}

fn map_ray(m: ShadowMap, xy: vec2<f32>) -> Ray {
    if m.projection == PROJECTION_ORTHOGRAPHIC {
        return Ray(vec3<f32>(xy * m.params.x, 0.0), vec3<f32>(0.0, 0.0, -1.0));
    }
    return Ray(vec3<f32>(0.0), vec3<f32>(xy * m.params.x, -1.0));
}

struct Depth {
    ok: bool,
    t: f32,
}

// `ShadowView::depth_on_plane`. Rust's finiteness test becomes a test of the denominator:
// WGSL may assume no infinities.
fn depth_on_plane(m: ShadowMap, xy: vec2<f32>, n: vec3<f32>, c: f32) -> Depth {
    let r = map_ray(m, xy);
    let nd = dot(n, r.d);
    if nd == 0.0 {
        return Depth(false, 0.0);
    }
    let t = (c - dot(n, r.o)) / nd;
    return Depth(t > 0.0, t);
}

struct Texel {
    ok: bool,
    i: u32,
    j: u32,
}

fn map_texel(m: ShadowMap, xy: vec2<f32>) -> Texel {
    let res = f32(m.resolution);
    let fx = (xy.x + 1.0) * 0.5 * res;
    let fy = (1.0 - xy.y) * 0.5 * res;
    if fx >= 0.0 && fy >= 0.0 && fx < res && fy < res {
        return Texel(true, u32(fx), u32(fy));
    }
    return Texel(false, 0u, 0u);
}

fn map_texel_clamped(m: ShadowMap, xy: vec2<f32>) -> Texel {
    let res = f32(m.resolution);
    let top = m.resolution - 1u;
    let i = min(u32(max((xy.x + 1.0) * 0.5 * res, 0.0)), top);
    let j = min(u32(max((1.0 - xy.y) * 0.5 * res, 0.0)), top);
    return Texel(true, i, j);
}

fn map_texel_center(m: ShadowMap, i: u32, j: u32) -> vec2<f32> {
    let res = f32(m.resolution);
    return vec2<f32>((f32(i) + 0.5) / res * 2.0 - 1.0, 1.0 - (f32(j) + 0.5) / res * 2.0);
}

fn map_texel_ndc(m: ShadowMap) -> f32 {
    return 2.0 / f32(m.resolution);
}

fn map_texel_world(m: ShadowMap, depth: f32) -> f32 {
    if m.projection == PROJECTION_ORTHOGRAPHIC {
        return 2.0 * m.params.x / f32(m.resolution);
    }
    return 2.0 * depth * m.params.x / f32(m.resolution);
}

// `map::decode_depth`, with "no caster" as the largest finite float.
fn decode_depth(word: u32) -> f32 {
    if word == 0u {
        return NO_CASTER_DEPTH;
    }
    return bitcast<f32>(0xffffffffu - word);
}

fn map_at(m: ShadowMap, i: u32, j: u32) -> f32 {
    return decode_depth(shadow_depths[m.offset + j * m.resolution + i]);
}

// The smallest depth the map holds (`DepthMap::nearest`), stored after its texels.
fn map_nearest(m: ShadowMap) -> f32 {
    return decode_depth(shadow_depths[m.offset + m.resolution * m.resolution]);
}

struct Plane {
    n: vec3<f32>,
    c: f32,
}

fn plane_in_view(m: ShadowMap, p: vec3<f32>, n: vec3<f32>) -> Plane {
    let nv = transform_vector(m.view_from_world, n);
    return Plane(nv, dot(nv, transform_point(m.view_from_world, p)));
}

// A lookup's fixed inputs (`filter::Lookup`).
struct Lookup {
    light: u32,
    p: vec3<f32>,
    n: vec3<f32>,
    home: u32,
    home_plane: Plane,
    center: vec2<f32>,
    depth: f32,
    texel: f32,
    texel_ndc: f32,
    bias: f32,
    // Whether taps that leave the home map continue in the neighbouring cube face.
    cube: bool,
}

// `Lookup::receiver_depth`.
fn receiver_depth(k: Lookup, m: ShadowMap, xy: vec2<f32>, plane: Plane) -> Depth {
    let d = depth_on_plane(m, xy, plane.n, plane.c);
    if !d.ok {
        return d;
    }
    let lateral = length(xy - k.center) / k.texel_ndc * k.texel;
    return Depth(abs(d.t - k.depth) <= MAX_SLOPE * lateral + k.bias, d.t);
}

const TAP_OFF_MAP: u32 = 0u;
const TAP_NO_RECEIVER: u32 = 1u;
const TAP_DEPTHS: u32 = 2u;

struct Tap {
    kind: u32,
    stored: f32,
    receiver: f32,
}

// `LightShadow::tap`: the comparison at the texel containing home-map point xy.
fn shadow_tap(k: Lookup, xy: vec2<f32>) -> Tap {
    let home = shadow_maps[k.home];
    let texel = map_texel(home, xy);
    if texel.ok {
        let centre = map_texel_center(home, texel.i, texel.j);
        let r = receiver_depth(k, home, centre, k.home_plane);
        if r.ok {
            return Tap(TAP_DEPTHS, map_at(home, texel.i, texel.j), r.t);
        }
        return Tap(TAP_NO_RECEIVER, 0.0, 0.0);
    }
    if !k.cube {
        return Tap(TAP_OFF_MAP, 0.0, 0.0);
    }
    let r = receiver_depth(k, home, xy, k.home_plane);
    if !r.ok {
        return Tap(TAP_NO_RECEIVER, 0.0, 0.0);
    }
    let ray = map_ray(home, xy);
    let world = transform_point(home.world_from_view, ray.o + r.t * ray.d);
    let light = shadow_lights[k.light];
    let face = light.first_map + cube_face(world - light.origin.xyz);
    let m = shadow_maps[face];
    if m.present == 0u {
        return Tap(TAP_OFF_MAP, 0.0, 0.0);
    }
    let f = map_project(m, transform_point(m.view_from_world, world));
    if !f.ok {
        return Tap(TAP_NO_RECEIVER, 0.0, 0.0);
    }
    let t = map_texel_clamped(m, f.xy);
    let plane = plane_in_view(m, k.p, k.n);
    let on_plane = depth_on_plane(m, map_texel_center(m, t.i, t.j), plane.n, plane.c);
    let receiver = select(f.depth, on_plane.t, on_plane.ok);
    return Tap(TAP_DEPTHS, map_at(m, t.i, t.j), receiver);
}

// `LightShadow::pcf`: the lit fraction of the light's tap pattern scaled to radius_ndc.
fn shadow_pcf(k: Lookup, radius_ndc: f32) -> f32 {
    let light = shadow_lights[k.light];
    var lit = 0u;
    var counted = 0u;
    let taps = select(light.taps, 1u, radius_ndc == 0.0);
    for (var t = 0u; t < taps; t++) {
        var offset = vec2<f32>(0.0);
        if radius_ndc != 0.0 {
            offset = shadow_pattern[light.first_tap + t] * radius_ndc;
        }
        let tap = shadow_tap(k, k.center + offset);
        if tap.kind == TAP_OFF_MAP {
            lit++;
            counted++;
        } else if tap.kind == TAP_DEPTHS {
            counted++;
            if tap.stored >= tap.receiver - k.bias {
                lit++;
            }
        }
    }
    if counted == 0u {
        return 1.0;
    }
    return f32(lit) / f32(counted);
}

struct Separation {
    ok: bool,
    value: f32,
}

// `LightShadow::blocker_separation`.
fn blocker_separation(k: Lookup, radius_ndc: f32, perspective: bool) -> Separation {
    let light = shadow_lights[k.light];
    var sum = 0.0;
    var count = 0u;
    for (var t = 0u; t < light.taps; t++) {
        let tap = shadow_tap(k, k.center + shadow_pattern[light.first_tap + t] * radius_ndc);
        if tap.kind == TAP_DEPTHS && tap.stored < tap.receiver - k.bias {
            if perspective {
                sum += (tap.receiver - tap.stored) / tap.stored;
            } else {
                sum += tap.receiver - tap.stored;
            }
            count++;
        }
    }
    if count == 0u {
        return Separation(false, 0.0);
    }
    return Separation(true, sum / f32(count));
}

// `LightShadow::filtered`: filtered visibility from home map `home`.
fn shadow_filtered(light_index: u32, home: u32, p_in: vec3<f32>, ng: vec3<f32>, to_light: vec3<f32>, cube: bool) -> f32 {
    let light = shadow_lights[light_index];
    let m = shadow_maps[home];
    let l = normalize_or_zero(to_light);
    let n = select(ng, -ng, dot(ng, l) < 0.0);
    let cos_l = max(dot(n, l), 1e-4);
    let tan_l = min(sqrt(max(1.0 - cos_l * cos_l, 0.0)) / cos_l, MAX_SLOPE);
    var projected = map_project(m, transform_point(m.view_from_world, p_in));
    if !projected.ok {
        return 1.0;
    }
    let texel = map_texel_world(m, projected.depth);
    var p = p_in;
    if light.bias.z > 0.0 {
        p += n * (light.bias.z * texel);
        projected = map_project(m, transform_point(m.view_from_world, p));
        if !projected.ok {
            return 1.0;
        }
    }
    let texel_ndc = map_texel_ndc(m);
    let k = Lookup(
        light_index,
        p,
        n,
        home,
        plane_in_view(m, p, n),
        projected.xy,
        projected.depth,
        texel,
        texel_ndc,
        texel * (light.bias.x + light.bias.y * tan_l),
        cube,
    );
    if light.filter_kind == FILTER_HARD {
        return shadow_pcf(k, 0.0);
    }
    if light.filter_kind == FILTER_PCF {
        return shadow_pcf(k, light.pcf_radius * texel_ndc);
    }
    let max_texels = f32(m.resolution) / 8.0;
    let perspective = m.projection != PROJECTION_ORTHOGRAPHIC;
    let light_size = light.bias.w;
    let nearest = max(map_nearest(m), m.params.y);
    var search_m = max(projected.depth - nearest, 0.0) * light_size;
    if perspective {
        search_m = 0.5 * light_size * max(projected.depth - nearest, 0.0) / nearest;
    }
    let search = clamp(search_m / texel, 1.0, max_texels);
    let separation = blocker_separation(k, search * texel_ndc, perspective);
    if !separation.ok {
        return 1.0;
    }
    var radius_m = separation.value * light_size;
    if perspective {
        radius_m = 0.5 * light_size * separation.value;
    }
    let radius = clamp(radius_m / texel, 0.5, max_texels);
    return shadow_pcf(k, radius * texel_ndc);
}

// `LightShadow::visibility`: the fraction of light `index` reaching p (geometric normal ng).
fn shadow_visibility(index: u32, p: vec3<f32>, ng: vec3<f32>) -> f32 {
    if index == NO_SHADOW {
        return 1.0;
    }
    let light = shadow_lights[index];
    if light.map_layout == LAYOUT_SPOT {
        if shadow_maps[light.first_map].present == 0u {
            return 1.0;
        }
        return shadow_filtered(index, light.first_map, p, ng, light.origin.xyz - p, false);
    }
    if light.map_layout == LAYOUT_CUBE {
        let home = light.first_map + cube_face(p - light.origin.xyz);
        if shadow_maps[home].present == 0u {
            return 1.0;
        }
        return shadow_filtered(index, home, p, ng, light.origin.xyz - p, true);
    }
    let z = dot(p - light.eye.xyz, light.forward.xyz);
    var i = light.map_count;
    for (var c = 0u; c < light.map_count; c++) {
        if z < shadow_maps[light.first_map + c].range.y {
            i = c;
            break;
        }
    }
    if i == light.map_count {
        return 1.0;
    }
    let cascade = shadow_maps[light.first_map + i];
    var v = 1.0;
    if cascade.present != 0u {
        v = shadow_filtered(index, light.first_map + i, p, ng, -light.origin.xyz, false);
    }
    let lo = cascade.range.x;
    let hi = cascade.range.y;
    let blend = light.eye.w;
    let start = hi - blend * (hi - lo);
    if blend > 0.0 && z > start {
        let f = (z - start) / (hi - start);
        var next = 1.0;
        if i + 1u < light.map_count && shadow_maps[light.first_map + i + 1u].present != 0u {
            next = shadow_filtered(index, light.first_map + i + 1u, p, ng, -light.origin.xyz, false);
        }
        return v + (next - v) * f;
    }
    return v;
}
