// Texture filtering: the WGSL twin of `texture/filter.rs` and `texture/ewa.rs`, function for
// function, reading the texture pool (`texture/gpu.rs` documents its layout) through
// `texture_word`: the pool is split across `TEXTURE_POOL_PARTS` storage bindings of 2^shift
// words each (one binding holds at most the adapter's `max_storage_buffer_binding_size`), which
// the including shader declares as `texture_pool0` … `texture_pool3` (`pool_declarations`
// writes them). `TextureRef` is declared in bsdf.wgsl, with the material records that hold it.
// Tests compare every filter against Rust on random footprints, on a pool split at small parts.

const TEXTURE_NONE: u32 = 0xffffffffu;
// A solid texture's record (`texture::solid`): info.y its kind, info.z its octaves; offset.x
// its frequency, offset.y and z its range.
const TEXTURE_SOLID: u32 = 0xfffffffeu;
const SOLID_CHECKER: u32 = 0u;
const SOLID_MAX_OCTAVES: u32 = 8u;
const FILTER_NEAREST: u32 = 0u;
const FILTER_BILINEAR: u32 = 1u;
const FILTER_TRILINEAR: u32 = 2u;
const FILTER_ANISOTROPIC: u32 = 3u;
const FILTER_EWA: u32 = 4u;
const WRAP_REPEAT: u32 = 0u;
const WRAP_CLAMP: u32 = 1u;
// A `TextureRef`'s info.w: the wrap modes in bits 0–7, the uv set in bit 8, a scalar slot's
// channel (R, G, B, A) in bits 9–10.
const TEXTURE_WRAP_BITS: u32 = 0xffu;
const TEXTURE_UV_SET_BIT: u32 = 0x100u;
const TEXTURE_CHANNEL_SHIFT: u32 = 9u;
// `filter.rs`' texel_index clamp, 2^30.
const TEXEL_INDEX_LIMIT: f32 = 1073741824.0;
const TEXTURE_MIN_POSITIVE: f32 = 1.17549435e-38;
// `ewa.rs`' ALPHA, AXIS_SCALE and DISC.
const EWA_ALPHA: f32 = 2.0;
const EWA_AXIS_SCALE: f32 = 0.7825;
const EWA_DISC: f32 = 0.55;

// log2 of the words in one part of the pool (`TexturePool::part_shift`), set per device when the
// pipeline is made.
override TEXTURE_PART_SHIFT: u32 = 25u;
// Whether the pool takes more than one part (`TexturePool::split`). A pipeline for an unsplit
// pool compiles the part selection out: llvmpipe inlines every call, so a selection at every
// word read costs compile and run time in every filter.
override TEXTURE_POOL_SPLIT: bool = true;

// Word i of the pool.
fn texture_word(i: u32) -> u32 {
    if !TEXTURE_POOL_SPLIT {
        return texture_pool0[i];
    }
    let part = i >> TEXTURE_PART_SHIFT;
    let j = i & ((1u << TEXTURE_PART_SHIFT) - 1u);
    if part == 0u {
        return texture_pool0[j];
    }
    if part == 1u {
        return texture_pool1[j];
    }
    if part == 2u {
        return texture_pool2[j];
    }
    return texture_pool3[j];
}

// A level record: first texel word, width, height, flags (1: float texels, 2: sRGB codes).
fn texture_level(first: u32, level: u32) -> vec4<u32> {
    let w = first + 4u * level;
    return vec4<u32>(texture_word(w), texture_word(w + 1u), texture_word(w + 2u), texture_word(w + 3u));
}

fn texture_level_size(first: u32, level: u32) -> vec2<f32> {
    let r = texture_level(first, level);
    return vec2<f32>(f32(r.y), f32(r.z));
}

// `Texture::texel`: texel (x, y) of a level as linear RGBA.
fn texture_texel(record: vec4<u32>, x: u32, y: u32) -> vec4<f32> {
    let i = y * record.y + x;
    if (record.w & 1u) != 0u {
        let w = record.x + 4u * i;
        return vec4<f32>(
            bitcast<f32>(texture_word(w)),
            bitcast<f32>(texture_word(w + 1u)),
            bitcast<f32>(texture_word(w + 2u)),
            bitcast<f32>(texture_word(w + 3u)),
        );
    }
    let word = texture_word(record.x + i);
    let codes = vec4<u32>(word & 0xffu, (word >> 8u) & 0xffu, (word >> 16u) & 0xffu, word >> 24u);
    var rgb = vec3<f32>(codes.xyz) / 255.0;
    if (record.w & 2u) != 0u {
        // The sRGB table heads the pool.
        rgb = vec3<f32>(
            bitcast<f32>(texture_word(codes.x)),
            bitcast<f32>(texture_word(codes.y)),
            bitcast<f32>(texture_word(codes.z)),
        );
    }
    return vec4<f32>(rgb, f32(codes.w) / 255.0);
}

// i mod m in [0, m) (Rust's rem_euclid) with `%` on non-negative operands only: GLSL leaves
// `%` undefined when an operand is negative, and naga's GL output passes it through.
fn rem_euclid(i: i32, m: i32) -> i32 {
    if i >= 0 {
        return i % m;
    }
    return (m - 1) - ((-i - 1) % m);
}

// `WrapMode::resolve`.
fn texture_wrap(mode: u32, i: i32, n: u32) -> u32 {
    let m = i32(n);
    if mode == WRAP_REPEAT {
        return u32(rem_euclid(i, m));
    }
    if mode == WRAP_CLAMP {
        return u32(clamp(i, 0, m - 1));
    }
    let k = rem_euclid(i, 2 * m);
    return u32(select(2 * m - 1 - k, k, k < m));
}

fn texel_index(x: f32) -> i32 {
    return i32(clamp(x, -TEXEL_INDEX_LIMIT, TEXEL_INDEX_LIMIT));
}

// `wrapped_texel`: wrap holds the u mode in bits 0–3 and the v mode in bits 4–7.
fn texture_wrapped(first: u32, level: u32, wrap: u32, x: i32, y: i32) -> vec4<f32> {
    let r = texture_level(first, level);
    return texture_texel(r, texture_wrap(wrap & 15u, x, r.y), texture_wrap(wrap >> 4u, y, r.z));
}

fn texture_nearest(first: u32, level: u32, wrap: u32, uv: vec2<f32>) -> vec4<f32> {
    let p = uv * texture_level_size(first, level);
    return texture_wrapped(first, level, wrap, texel_index(floor(p.x)), texel_index(floor(p.y)));
}

fn texture_bilinear(first: u32, level: u32, wrap: u32, uv: vec2<f32>) -> vec4<f32> {
    let p = uv * texture_level_size(first, level) - 0.5;
    let base = floor(p);
    let f = p - base;
    let x = texel_index(base.x);
    let y = texel_index(base.y);
    let top = texture_wrapped(first, level, wrap, x, y) * (1.0 - f.x) + texture_wrapped(first, level, wrap, x + 1, y) * f.x;
    let bottom = texture_wrapped(first, level, wrap, x, y + 1) * (1.0 - f.x)
        + texture_wrapped(first, level, wrap, x + 1, y + 1) * f.x;
    return top * (1.0 - f.y) + bottom * f.y;
}

fn texture_trilinear(first: u32, levels: u32, wrap: u32, uv: vec2<f32>, lambda: f32) -> vec4<f32> {
    let l = clamp(lambda, 0.0, f32(levels - 1u));
    let below = floor(l);
    let t = l - below;
    let fine = texture_bilinear(first, u32(below), wrap, uv);
    if t == 0.0 {
        return fine;
    }
    return fine * (1.0 - t) + texture_bilinear(first, u32(below) + 1u, wrap, uv) * t;
}

fn texture_anisotropic(first: u32, levels: u32, wrap: u32, uv: vec2<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, max_anisotropy: f32) -> vec4<f32> {
    let size = texture_level_size(first, 0u);
    let lx = length(duv_dx * size);
    let ly = length(duv_dy * size);
    var major_uv = duv_dy;
    var major = ly;
    var minor = lx;
    if lx >= ly {
        major_uv = duv_dx;
        major = lx;
        minor = ly;
    }
    let limit = max(max_anisotropy, 1.0);
    var probes_f = limit;
    if minor > 0.0 {
        probes_f = min(ceil(major / minor), limit);
    }
    var probes = 1u;
    if major > 0.0 {
        probes = u32(max(probes_f, 1.0));
    }
    let lambda = log2(max(major / f32(probes), TEXTURE_MIN_POSITIVE));
    var sum = vec4<f32>(0.0);
    for (var i = 0u; i < probes; i++) {
        let offset = (f32(i) + 0.5) / f32(probes) - 0.5;
        sum += texture_trilinear(first, levels, wrap, uv + major_uv * offset, lambda);
    }
    return sum / f32(probes);
}

fn texture_ewa_level(first: u32, level: u32, wrap: u32, uv: vec2<f32>, d0_uv: vec2<f32>, d1_uv: vec2<f32>) -> vec4<f32> {
    let size = texture_level_size(first, level);
    let centre = uv * size - 0.5;
    let d0 = d0_uv * size;
    let d1 = d1_uv * size;
    var a = d0.y * d0.y + d1.y * d1.y + EWA_DISC;
    var b = -2.0 * (d0.x * d0.y + d1.x * d1.y);
    var c = d0.x * d0.x + d1.x * d1.x + EWA_DISC;
    let inv_f = 1.0 / (a * c - b * b * 0.25);
    a *= inv_f;
    b *= inv_f;
    c *= inv_f;
    let det = 4.0 * a * c - b * b;
    let half_s = sqrt(4.0 * c / det);
    let half_t = sqrt(4.0 * a / det);
    let s0 = i32(ceil(centre.x - half_s));
    let s1 = i32(floor(centre.x + half_s));
    let t0 = i32(ceil(centre.y - half_t));
    let t1 = i32(floor(centre.y + half_t));
    let floor_weight = exp(-EWA_ALPHA);
    var sum = vec4<f32>(0.0);
    var weights = 0.0;
    for (var t = t0; t <= t1; t++) {
        let tt = f32(t) - centre.y;
        for (var s = s0; s <= s1; s++) {
            let ss = f32(s) - centre.x;
            let r2 = a * ss * ss + b * ss * tt + c * tt * tt;
            if r2 < 1.0 {
                let w = exp(-EWA_ALPHA * r2) - floor_weight;
                sum += texture_wrapped(first, level, wrap, s, t) * w;
                weights += w;
            }
        }
    }
    return sum / weights;
}

fn texture_ewa(first: u32, levels: u32, wrap: u32, uv: vec2<f32>, duv_dx: vec2<f32>, duv_dy: vec2<f32>, max_anisotropy: f32) -> vec4<f32> {
    let size = texture_level_size(first, 0u);
    var major = duv_dx * EWA_AXIS_SCALE;
    var minor = duv_dy * EWA_AXIS_SCALE;
    if dot(minor * size, minor * size) > dot(major * size, major * size) {
        let swap = major;
        major = minor;
        minor = swap;
    }
    let major_len = length(major * size);
    var minor_len = length(minor * size);
    if minor_len == 0.0 {
        return texture_bilinear(first, 0u, wrap, uv);
    }
    let limit = max(max_anisotropy, 1.0);
    if minor_len * limit < major_len {
        let scale = major_len / (minor_len * limit);
        minor *= scale;
        minor_len *= scale;
    }
    let top = levels - 1u;
    let lod = max(log2(minor_len), 0.0);
    if lod >= f32(top) {
        return texture_texel(texture_level(first, top), 0u, 0u);
    }
    let below = u32(floor(lod));
    let t = lod - f32(below);
    let fine = texture_ewa_level(first, below, wrap, uv, major, minor);
    if t == 0.0 {
        return fine;
    }
    return fine * (1.0 - t) + texture_ewa_level(first, below + 1u, wrap, uv, major, minor) * t;
}

// `TextureRef::lookup`: the filtered texel at a surface point, from the mesh's two uv sets
// (`uv_pair`: set 0 in xy, set 1 in zw) and their derivatives per pixel step, read through the
// reference's uv set.
fn texture_sample(r: TextureRef, uvs: vec4<f32>, dx_uvs: vec4<f32>, dy_uvs: vec4<f32>) -> vec4<f32> {
    let second = (r.info.w & TEXTURE_UV_SET_BIT) != 0u;
    let uv_mesh = select(uvs.xy, uvs.zw, second);
    let dx_mesh = select(dx_uvs.xy, dx_uvs.zw, second);
    let dy_mesh = select(dy_uvs.xy, dy_uvs.zw, second);
    let linear = mat2x2<f32>(r.linear.xy, r.linear.zw);
    let uv = r.offset.xy + linear * uv_mesh;
    let duv_dx = linear * dx_mesh;
    let duv_dy = linear * dy_mesh;
    let first = r.info.x;
    let levels = r.info.y;
    let wrap = r.info.w & TEXTURE_WRAP_BITS;
    switch r.info.z {
        case FILTER_NEAREST: {
            return texture_nearest(first, 0u, wrap, uv);
        }
        case FILTER_BILINEAR: {
            return texture_bilinear(first, 0u, wrap, uv);
        }
        case FILTER_TRILINEAR: {
            let size = texture_level_size(first, 0u);
            let rho = max(max(length(duv_dx * size), length(duv_dy * size)), TEXTURE_MIN_POSITIVE);
            return texture_trilinear(first, levels, wrap, uv, log2(rho));
        }
        case FILTER_ANISOTROPIC: {
            return texture_anisotropic(first, levels, wrap, uv, duv_dx, duv_dy, r.offset.z);
        }
        default: {
            return texture_ewa(first, levels, wrap, uv, duv_dx, duv_dy, r.offset.z);
        }
    }
}

// --- Solid textures (`texture/solid.rs`) ---

// `mix`: the lowbias32 finaliser.
fn solid_mix(v: u32) -> u32 {
    var x = v;
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    return x ^ (x >> 16u);
}

// `lattice_hash`.
fn lattice_hash(cell: vec3<i32>) -> u32 {
    var h = 0x9e3779b9u;
    h = solid_mix(h ^ bitcast<u32>(cell.x));
    h = solid_mix(h ^ bitcast<u32>(cell.y));
    h = solid_mix(h ^ bitcast<u32>(cell.z));
    return h;
}

// `lattice_gradient`: one of the twelve cube-edge directions, in `EDGES`' order.
fn lattice_gradient(cell: vec3<i32>) -> vec3<f32> {
    let k = lattice_hash(cell) % 12u;
    let s = vec2<f32>(select(1.0, -1.0, (k & 1u) != 0u), select(1.0, -1.0, (k & 2u) != 0u));
    if k < 4u {
        return vec3<f32>(s.x, s.y, 0.0);
    }
    if k < 8u {
        return vec3<f32>(s.x, 0.0, s.y);
    }
    return vec3<f32>(0.0, s.x, s.y);
}

fn noise_corner(base: vec3<i32>, f: vec3<f32>, d: vec3<i32>) -> f32 {
    return dot(lattice_gradient(base + d), f - vec3<f32>(d));
}

// Rust's a + (b − a)·t (WGSL's `mix` rounds differently).
fn solid_lerp(a: f32, b: f32, t: f32) -> f32 {
    return a + (b - a) * t;
}

// `gradient_noise`: Perlin's improved noise.
fn gradient_noise(p: vec3<f32>) -> f32 {
    let cell = floor(p);
    let f = p - cell;
    let base = vec3<i32>(cell);
    let fade = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    let x00 = solid_lerp(noise_corner(base, f, vec3<i32>(0, 0, 0)), noise_corner(base, f, vec3<i32>(1, 0, 0)), fade.x);
    let x10 = solid_lerp(noise_corner(base, f, vec3<i32>(0, 1, 0)), noise_corner(base, f, vec3<i32>(1, 1, 0)), fade.x);
    let x01 = solid_lerp(noise_corner(base, f, vec3<i32>(0, 0, 1)), noise_corner(base, f, vec3<i32>(1, 0, 1)), fade.x);
    let x11 = solid_lerp(noise_corner(base, f, vec3<i32>(0, 1, 1)), noise_corner(base, f, vec3<i32>(1, 1, 1)), fade.x);
    return solid_lerp(solid_lerp(x00, x10, fade.y), solid_lerp(x01, x11, fade.y), fade.z);
}

// `fbm`.
fn fbm(p: vec3<f32>, octaves: u32) -> f32 {
    var sum = 0.0;
    var weight = 0.0;
    var amplitude = 1.0;
    var q = p;
    for (var o = 0u; o < clamp(octaves, 1u, SOLID_MAX_OCTAVES); o++) {
        sum += amplitude * gradient_noise(q);
        weight += amplitude;
        amplitude *= 0.5;
        q *= 2.0;
    }
    return sum / weight;
}

// `SolidTexture::value` at object-space point p.
fn solid_value(r: TextureRef, p: vec3<f32>) -> f32 {
    let q = p * r.offset.x;
    var t: f32;
    if r.info.y == SOLID_CHECKER {
        let cell = floor(q);
        let parity = cell.x + cell.y + cell.z;
        t = select(0.0, 1.0, parity - 2.0 * floor(parity * 0.5) == 1.0);
    } else {
        t = clamp(0.5 + 0.5 * fbm(q, r.info.z), 0.0, 1.0);
    }
    return r.offset.y + (r.offset.z - r.offset.y) * t;
}

// A slot's texel at a surface point: its image's filtered texel, or its solid's value at the
// object-space point `p` (alpha 1).
fn slot_texel(r: TextureRef, uvs: vec4<f32>, duv_dx: vec4<f32>, duv_dy: vec4<f32>, p: vec3<f32>) -> vec4<f32> {
    if r.info.x == TEXTURE_SOLID {
        return vec4<f32>(vec3<f32>(solid_value(r, p)), 1.0);
    }
    return texture_sample(r, uvs, duv_dx, duv_dy);
}

// The slots of a material's `textures` (`TextureSlot::ALL`).
const SLOT_BASE: u32 = 0u;
const SLOT_SPECULAR: u32 = 1u;
const SLOT_EMISSION: u32 = 2u;
const SLOT_ROUGHNESS: u32 = 3u;
const SLOT_METALLIC: u32 = 4u;
const SLOT_SHININESS: u32 = 5u;
const SLOT_NORMAL: u32 = 6u;
const SLOT_OCCLUSION: u32 = 7u;
const SLOT_HEIGHT: u32 = 8u;
const SLOTS: u32 = 9u;
// The height slot, last, is read three times (`Material::height_gradient`: at the point, one
// texel along u, one along v): `material_at`'s loop runs this many iterations past the slots.
const HEIGHT_SHIFTS: u32 = 2u;

// `texel_steps`: the mesh-uv steps one texel of the base level apart along u and v, through a
// reference's transform (whose columns' lengths are its scales).
fn texel_steps(r: TextureRef) -> vec2<f32> {
    let size = texture_level_size(r.info.x, 0u);
    let scale = vec2<f32>(length(r.linear.xy), length(r.linear.zw));
    return select(vec2<f32>(0.0), 1.0 / (size * scale), scale > vec2<f32>(0.0));
}

// `Material::at`: the material with each textured parameter multiplied by its texel (a colour by
// its RGB, a scalar by its channel), every slot read through one call site (llvmpipe inlines
// each); p is the object-space point solid textures read. The normal map's direction (`Material::normal_at`) is left in its slot's `linear`,
// w = 1, for `mapped_direction`; the bump map's gradient (`Material::height_gradient`) in its
// slot's, for `bump_gradient`.
fn material_at(m: Material, uv: vec4<f32>, duv_dx: vec4<f32>, duv_dy: vec4<f32>, p: vec3<f32>) -> Material {
    var out = m;
    var heights = vec3<f32>(0.0);
    var steps = vec2<f32>(0.0);
    for (var i = 0u; i < SLOTS + HEIGHT_SHIFTS; i++) {
        let s = min(i, SLOT_HEIGHT);
        let r = m.textures[s];
        // A bump map reads an image (`height_gradient`: validation refuses a solid there).
        if r.info.x == TEXTURE_NONE || (s == SLOT_HEIGHT && r.info.x == TEXTURE_SOLID) {
            continue;
        }
        var at = uv;
        if s == SLOT_HEIGHT {
            steps = texel_steps(r);
            var shift = vec2<f32>(0.0);
            if i == SLOT_HEIGHT + 1u {
                shift = vec2<f32>(steps.x, 0.0);
            } else if i == SLOT_HEIGHT + 2u {
                shift = vec2<f32>(0.0, steps.y);
            }
            let second = (r.info.w & TEXTURE_UV_SET_BIT) != 0u;
            at = uv + select(vec4<f32>(shift, 0.0, 0.0), vec4<f32>(0.0, 0.0, shift), second);
        }
        let texel = slot_texel(r, at, duv_dx, duv_dy, p);
        let c = texel.rgb;
        let x = texel[(r.info.w >> TEXTURE_CHANNEL_SHIFT) & 3u];
        let kind = m.surface;
        if s == SLOT_EMISSION {
            out.emission = vec4<f32>(out.emission.rgb * c, out.emission.w);
        } else if s == SLOT_OCCLUSION {
            out.emission.w = 1.0 + m.emission.w * (x - 1.0);
        } else if s == SLOT_HEIGHT {
            heights[i - SLOT_HEIGHT] = x;
        } else if s == SLOT_BASE && (kind == SURFACE_DIFFUSE || kind == SURFACE_BLINN_PHONG || kind == SURFACE_PBR) {
            out.a = vec4<f32>(out.a.rgb * c, out.a.w);
        } else if s == SLOT_BASE && (kind == SURFACE_CONDUCTOR || kind == SURFACE_DIELECTRIC) {
            out.tint = vec4<f32>(out.tint.rgb * c, out.tint.w);
        } else if s == SLOT_SPECULAR && kind == SURFACE_BLINN_PHONG {
            out.b = vec4<f32>(out.b.rgb * c, out.b.w);
        } else if (s == SLOT_SHININESS && kind == SURFACE_BLINN_PHONG) || (s == SLOT_METALLIC && kind == SURFACE_PBR) {
            out.a.w *= x;
        } else if s == SLOT_ROUGHNESS && kind == SURFACE_PBR {
            out.b.x *= x;
        } else if s == SLOT_ROUGHNESS && kind == SURFACE_CONDUCTOR {
            out.a.w *= x * x;
            out.b.w *= x * x;
        } else if s == SLOT_ROUGHNESS && kind == SURFACE_DIELECTRIC {
            out.a.y *= x * x;
            out.a.z *= x * x;
        }
        out.textures[s].info.x = TEXTURE_NONE;
        if s == SLOT_NORMAL {
            let d = (c * 2.0 - vec3<f32>(1.0)) * vec3<f32>(m.map_scale, m.map_scale, 1.0);
            let unit = try_normalize(d);
            out.textures[s].linear = vec4<f32>(select(vec3<f32>(0.0, 0.0, 1.0), unit.v, unit.ok), 1.0);
        }
    }
    if m.textures[SLOT_HEIGHT].info.x < TEXTURE_SOLID {
        let du = select(0.0, (heights.y - heights.x) / steps.x, steps.x > 0.0);
        let dv = select(0.0, (heights.z - heights.x) / steps.y, steps.y > 0.0);
        out.textures[SLOT_HEIGHT].linear = vec4<f32>(vec2<f32>(du, dv) * m.map_scale, 0.0, 1.0);
    }
    return out;
}

// The bump map's displacement gradient a resolved material carries, in its uv set's coordinates
// (xy; z 1 for uv set 1, else 0; w = 1), or w = 0.
fn bump_gradient(resolved: Material) -> vec4<f32> {
    let g = resolved.textures[SLOT_HEIGHT];
    let second = (g.info.w & TEXTURE_UV_SET_BIT) != 0u;
    return vec4<f32>(g.linear.xy, select(0.0, 1.0, second), g.linear.w);
}

// The normal map's tangent-space direction a resolved material carries (w = 1), or w = 0.
fn mapped_direction(resolved: Material) -> vec4<f32> {
    return resolved.textures[SLOT_NORMAL].linear;
}

fn is_textured(m: Material) -> bool {
    var any = false;
    for (var s = 0u; s < SLOTS; s++) {
        any = any || m.textures[s].info.x != TEXTURE_NONE;
    }
    return any;
}

// `Material::emission_at`: the emitted radiance at a light sample's point, a point lookup (a
// light point has no footprint).
fn emission_at(m: Material, uv: vec4<f32>) -> vec3<f32> {
    let r = m.textures[SLOT_EMISSION];
    // A solid here (validation refuses one) leaves the constant, as in Rust.
    if r.info.x == TEXTURE_NONE || r.info.x == TEXTURE_SOLID {
        return m.emission.rgb;
    }
    return m.emission.rgb * texture_sample(r, uv, vec4<f32>(0.0), vec4<f32>(0.0)).rgb;
}

// `TextureRef::lookup` at a zero footprint (what `texture_sample` reduces to there, without its
// other filters inlined): nearest for a nearest-filtered reference, else bilinear at the base
// level.
fn texture_point(r: TextureRef, uvs: vec4<f32>) -> vec4<f32> {
    let second = (r.info.w & TEXTURE_UV_SET_BIT) != 0u;
    let uv = r.offset.xy + mat2x2<f32>(r.linear.xy, r.linear.zw) * select(uvs.xy, uvs.zw, second);
    let wrap = r.info.w & TEXTURE_WRAP_BITS;
    if r.info.z == FILTER_NEAREST {
        return texture_nearest(r.info.x, 0u, wrap, uv);
    }
    return texture_bilinear(r.info.x, 0u, wrap, uv);
}

// `Material::alpha_at`: the cut-out's alpha factor times the base texture's alpha (a point
// lookup) times the vertex colour's; 1 without a cut-out.
fn alpha_at(m: Material, uvs: vec4<f32>, color: vec4<f32>) -> f32 {
    if m.cutout.x < 0.0 {
        return 1.0;
    }
    var texel = 1.0;
    let r = m.textures[SLOT_BASE];
    // A solid's alpha is 1.
    if r.info.x != TEXTURE_NONE && r.info.x != TEXTURE_SOLID {
        texel = texture_point(r, uvs).w;
    }
    return m.cutout.y * texel * color.w;
}

// `Material::is_cut`: the surface is absent where its alpha is below the cutoff.
fn is_cut(m: Material, uvs: vec4<f32>, color: vec4<f32>) -> bool {
    return m.cutout.x >= 0.0 && alpha_at(m, uvs, color) < m.cutout.x;
}

// `Material::is_cut_by`: for a ray whose threshold is u (`blend_threshold`), a blended surface
// (cutout.z = 1) is absent where its alpha ≤ u, a masked one where `is_cut`.
fn is_cut_by(m: Material, uvs: vec4<f32>, color: vec4<f32>, u: f32) -> bool {
    if m.cutout.x < 0.0 {
        return false;
    }
    let alpha = alpha_at(m, uvs, color);
    return select(alpha < m.cutout.x, alpha <= u, m.cutout.z != 0.0);
}
