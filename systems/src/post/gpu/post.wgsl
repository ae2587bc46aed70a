// FXAA and TAA on the GPU: the twins of `post/fxaa.rs`, `post/taa.rs` and `post/pixels.rs`,
// over films held as arrays of vec4 (rgb, unused w). Prepended: bsdf.wgsl (luminance),
// tonemap.wgsl.

struct Params {
    width: u32,
    height: u32,
    tonemap: u32,
    // TAA: frames resolved before.
    frames: u32,
    exposure: f32,
    // TAA: the new frame's least weight.
    blend: f32,
    pad0: f32,
    pad1: f32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> film: array<vec4<f32>>;
// FXAA: per-pixel luma (written by `luma_main`). TAA: unused.
@group(0) @binding(2) var<storage, read_write> lumas: array<f32>;
// TAA: the history and the motion vectors (pixels).
@group(0) @binding(3) var<storage, read> history: array<vec4<f32>>;
@group(0) @binding(4) var<storage, read> motion: array<vec2<f32>>;
@group(0) @binding(5) var<storage, read_write> out: array<vec4<f32>>;

// Dispatches are rows of at most 65535 workgroups of 64 (`post/gpu/mod.rs`).
fn pixel_index(id: vec3<u32>, groups: vec3<u32>) -> u32 {
    return id.x + id.y * groups.x * 64u;
}

fn clamped(x: i32, y: i32) -> u32 {
    let cx = clamp(x, 0, i32(params.width) - 1);
    let cy = clamp(y, 0, i32(params.height) - 1);
    return u32(cy) * params.width + u32(cx);
}

fn luma_at(x: i32, y: i32) -> f32 {
    return lumas[clamped(x, y)];
}

// `Image::sample`, bilinear at continuous pixel coordinates (centres at +0.5).
fn sample_luma(p: vec2<f32>) -> f32 {
    let q = p - 0.5;
    let f = q - floor(q);
    let x0 = i32(floor(q.x));
    let y0 = i32(floor(q.y));
    let top = luma_at(x0, y0) * (1.0 - f.x) + luma_at(x0 + 1, y0) * f.x;
    let bottom = luma_at(x0, y0 + 1) * (1.0 - f.x) + luma_at(x0 + 1, y0 + 1) * f.x;
    return top * (1.0 - f.y) + bottom * f.y;
}

// `Image::sample` of the film, or with `from_history` of TAA's history.
fn sample_rgb(p: vec2<f32>, from_history: bool) -> vec3<f32> {
    let q = p - 0.5;
    let f = q - floor(q);
    let x0 = i32(floor(q.x));
    let y0 = i32(floor(q.y));
    let corners = array<u32, 4>(clamped(x0, y0), clamped(x0 + 1, y0), clamped(x0, y0 + 1), clamped(x0 + 1, y0 + 1));
    var c: array<vec3<f32>, 4>;
    for (var k = 0u; k < 4u; k++) {
        c[k] = select(film[corners[k]].rgb, history[corners[k]].rgb, from_history);
    }
    let top = c[0] * (1.0 - f.x) + c[1] * f.x;
    let bottom = c[2] * (1.0 - f.x) + c[3] * f.x;
    return top * (1.0 - f.y) + bottom * f.y;
}

// `fxaa::luma`: the perceptual luma of the displayed pixel.
@compute @workgroup_size(64)
fn luma_main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = pixel_index(id, groups);
    if i >= params.width * params.height {
        return;
    }
    lumas[i] = srgb_encode(luminance(display_rgb(film[i].rgb, params.exposure, params.tonemap)));
}

const EDGE_THRESHOLD: f32 = 0.125;
const EDGE_THRESHOLD_MIN: f32 = 0.03125;
const FXAA_SUBPIXEL: f32 = 0.75;

// The walk along the edge: distance reached and the luma difference at its end.
struct Walk {
    distance: f32,
    end: f32,
}

fn walk_edge(start: vec2<f32>, along: vec2<f32>, direction: f32, local_average: f32, gradient: f32) -> Walk {
    var steps = array<f32, 12>(1.0, 1.0, 1.0, 1.0, 1.0, 1.5, 2.0, 2.0, 2.0, 2.0, 4.0, 8.0);
    var distance = 0.0;
    var end = 0.0;
    for (var k = 0u; k < 12u; k++) {
        distance += steps[k];
        end = sample_luma(start + along * (direction * distance)) - local_average;
        if abs(end) >= gradient {
            break;
        }
    }
    return Walk(distance, end);
}

// `fxaa::fxaa_pixel`.
@compute @workgroup_size(64)
fn fxaa_main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = pixel_index(id, groups);
    if i >= params.width * params.height {
        return;
    }
    let x = i32(i % params.width);
    let y = i32(i / params.width);
    let m = luma_at(x, y);
    let n = luma_at(x, y - 1);
    let s = luma_at(x, y + 1);
    let e = luma_at(x + 1, y);
    let w = luma_at(x - 1, y);
    let lmax = max(max(max(max(m, n), s), e), w);
    let lmin = min(min(min(min(m, n), s), e), w);
    let range = lmax - lmin;
    if range < max(EDGE_THRESHOLD_MIN, lmax * EDGE_THRESHOLD) {
        out[i] = film[i];
        return;
    }
    let nw = luma_at(x - 1, y - 1);
    let ne = luma_at(x + 1, y - 1);
    let sw = luma_at(x - 1, y + 1);
    let se = luma_at(x + 1, y + 1);
    let average = (2.0 * (n + s + e + w) + nw + ne + sw + se) / 12.0;
    var sub = clamp(abs(average - m) / range, 0.0, 1.0);
    sub = (-2.0 * sub + 3.0) * sub * sub;
    sub = sub * sub * FXAA_SUBPIXEL;
    let horizontal = 2.0 * abs(n + s - 2.0 * m) + abs(ne + se - 2.0 * e) + abs(nw + sw - 2.0 * w);
    let vertical = 2.0 * abs(e + w - 2.0 * m) + abs(ne + nw - 2.0 * n) + abs(se + sw - 2.0 * s);
    let is_horizontal = horizontal >= vertical;
    var l1 = w;
    var l2 = e;
    if is_horizontal {
        l1 = n;
        l2 = s;
    }
    let g1 = abs(l1 - m);
    let g2 = abs(l2 - m);
    let towards_first = g1 >= g2;
    let gradient = 0.25 * max(g1, g2);
    var step = 1.0;
    var local_average = 0.5 * (l2 + m);
    if towards_first {
        step = -1.0;
        local_average = 0.5 * (l1 + m);
    }
    var across = vec2<f32>(step, 0.0);
    var along = vec2<f32>(0.0, 1.0);
    if is_horizontal {
        across = vec2<f32>(0.0, step);
        along = vec2<f32>(1.0, 0.0);
    }
    let centre = vec2<f32>(f32(x) + 0.5, f32(y) + 0.5);
    let start = centre + across * 0.5;
    let negative = walk_edge(start, along, -1.0, local_average, gradient);
    let positive = walk_edge(start, along, 1.0, local_average, gradient);
    var nearer = positive;
    if negative.distance < positive.distance {
        nearer = negative;
    }
    let centre_smaller = m < local_average;
    var edge_offset = 0.0;
    if (nearer.end < 0.0) != centre_smaller {
        edge_offset = 0.5 - nearer.distance / (negative.distance + positive.distance);
    }
    let offset = max(edge_offset, sub);
    out[i] = vec4<f32>(sample_rgb(centre + across * offset, false), 0.0);
}

// `taa::resolve`.
@compute @workgroup_size(64)
fn taa_main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = pixel_index(id, groups);
    if i >= params.width * params.height {
        return;
    }
    let x = i32(i % params.width);
    let y = i32(i / params.width);
    let alpha = max(params.blend, 1.0 / (f32(params.frames) + 1.0));
    let c = film[i].rgb;
    let prev = vec2<f32>(f32(x) + 0.5, f32(y) + 0.5) - motion[i];
    if prev.x < 0.0 || prev.y < 0.0 || prev.x > f32(params.width) || prev.y > f32(params.height) {
        out[i] = vec4<f32>(c, 0.0);
        return;
    }
    var lo = film[clamped(x - 1, y - 1)].rgb;
    var hi = lo;
    for (var dy = -1; dy <= 1; dy++) {
        for (var dx = -1; dx <= 1; dx++) {
            let n = film[clamped(x + dx, y + dy)].rgb;
            lo = min(lo, n);
            hi = max(hi, n);
        }
    }
    let remembered = clamp(sample_rgb(prev, true), lo, hi);
    out[i] = vec4<f32>(remembered + (c - remembered) * alpha, 0.0);
}
