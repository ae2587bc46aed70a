// The materials' BRDFs as the raster pass evaluates them: the WGSL twin of `material/*.rs`
// (`Surface::eval`, `glossy_eval`, `ambient_albedo`, `diffuse_brdf`, and the Fresnel and GGX
// terms they use). Function for function the same formulas; `material/gpu.rs` writes the
// `Material` records, and tests compare every function here against its Rust twin. Needs the
// prelude (`engine::wgsl::BSDF` says so).

// GGX α below which a lobe is a delta: `microfacet::SMOOTH_ALPHA`.
const SMOOTH_ALPHA: f32 = 1e-4;
// Pbr's α floor: `pbr::MIN_ALPHA`.
const MIN_ALPHA: f32 = 1e-3;

const SURFACE_BLACK: u32 = 0u;
const SURFACE_DIFFUSE: u32 = 1u;
const SURFACE_BLINN_PHONG: u32 = 2u;
const SURFACE_CONDUCTOR: u32 = 3u;
const SURFACE_DIELECTRIC: u32 = 4u;
const SURFACE_PBR: u32 = 5u;

const SHADING_FLAT: u32 = 0u;
const SHADING_GOURAUD: u32 = 1u;
const SHADING_PHONG: u32 = 2u;

// A colour slot's texture (`texture/gpu.rs`' `write_texture_ref`), 48 bytes: info = (the word
// of its level-0 record in the texture pool or TEXTURE_NONE, level count, filter,
// wraps u | v << 4 | uv set << 8);
// offset = (uv offset, max anisotropy, 0); linear = the uv transform's 2×2 matrix by columns.
// The filters that read it are in texture.wgsl.
struct TextureRef {
    info: vec4<u32>,
    offset: vec4<f32>,
    linear: vec4<f32>,
}

// One material, 528 bytes (`material::gpu`). Parameters by surface:
//   Diffuse:     a.rgb albedo
//   BlinnPhong:  a.rgb diffuse, a.w shininess, b.rgb specular
//   Conductor:   a.rgb η, a.w αx, b.rgb k, b.w αy, tint.rgb on the reflection
//   Dielectric:  a.x ior, a.y αx, a.z αy, tint.rgb on the transmission
//   Pbr:         a.rgb base colour, a.w metallic, b.x perceptual roughness
struct Material {
    surface: u32,
    shading: u32,
    two_sided: u32,
    // The normal map's x and y scale (`MaterialTextures::normal_scale`), or the bump map's
    // height scale (`bump_scale`): a material has one or the other.
    map_scale: f32,
    // rgb the emission; w the raster's ambient occlusion (`Material::occlusion`), or with an
    // occlusion map its strength until `material_at` resolves it.
    emission: vec4<f32>,
    a: vec4<f32>,
    b: vec4<f32>,
    // rgb a Conductor's or Dielectric's tint (its base colour); white for the others.
    tint: vec4<f32>,
    // x the alpha cut-out's cutoff (negative: none), y its alpha factor (`Material::cutout`).
    cutout: vec4<f32>,
    // A texture per slot (`TextureSlot::ALL`): the base colour (a.rgb of Diffuse, BlinnPhong,
    // Pbr; tint.rgb of Conductor, Dielectric), BlinnPhong's specular (b.rgb), the emission, roughness (Pbr's b.x; a Conductor's or
    // Dielectric's α scaled by t²), Pbr's metallic (a.w), BlinnPhong's shininess (a.w):
    // `material_at` in texture.wgsl multiplies them in; the normal map; the occlusion map; the
    // bump map's height.
    textures: array<TextureRef, 9>,
}

// `Material::tinted`: the base colour (a Conductor's or Dielectric's tint) times a vertex
// colour's RGB.
fn tinted(m: Material, color: vec4<f32>) -> Material {
    var out = m;
    if m.surface == SURFACE_DIFFUSE || m.surface == SURFACE_BLINN_PHONG || m.surface == SURFACE_PBR {
        out.a = vec4<f32>(m.a.rgb * color.rgb, m.a.w);
    } else if m.surface == SURFACE_CONDUCTOR || m.surface == SURFACE_DIELECTRIC {
        out.tint = vec4<f32>(m.tint.rgb * color.rgb, m.tint.w);
    }
    return out;
}

// --- Fresnel (`material/fresnel.rs`) ---

fn fresnel_schlick(cos_i: f32, f0: vec3<f32>) -> vec3<f32> {
    let m = pow5(1.0 - clamp(cos_i, 0.0, 1.0));
    return f0 + (vec3<f32>(1.0) - f0) * m;
}

// `fresnel_dielectric` whole: (F, cos θt signed opposite to cos_i, η of this crossing); `eta` =
// η_inside/η_outside, cos_i < 0 from inside; F = 1 under total internal reflection.
fn fresnel_dielectric_crossing(cos_i: f32, eta: f32) -> vec3<f32> {
    var c = cos_i;
    var e = eta;
    if cos_i < 0.0 {
        c = -cos_i;
        e = 1.0 / eta;
    }
    let sin2_t = max(1.0 - c * c, 0.0) / (e * e);
    if sin2_t >= 1.0 {
        return vec3<f32>(1.0, 0.0, e);
    }
    let cos_t = sqrt(1.0 - sin2_t);
    let rs = (c - e * cos_t) / (c + e * cos_t);
    let rp = (e * c - cos_t) / (e * c + cos_t);
    return vec3<f32>(0.5 * (rs * rs + rp * rp), select(cos_t, -cos_t, cos_i >= 0.0), e);
}

// F of a dielectric interface.
fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    return fresnel_dielectric_crossing(cos_i, eta).x;
}

// One channel of the conductor Fresnel term with complex index η + ik. Rust computes it in f64;
// WGSL has no f64, so this is the same algebra in f32 (the bound in the parity test says what
// that costs).
fn fresnel_conductor_channel(c: f32, eta: f32, k: f32) -> f32 {
    let sin2 = 1.0 - c * c;
    let e2r = eta * eta - k * k;
    let e2i = 2.0 * eta * k;
    let d = e2r * e2r + e2i * e2i;
    let zr = 1.0 - sin2 * e2r / d;
    let zi = sin2 * e2i / d;
    let modulus = sqrt(zr * zr + zi * zi);
    let tr = sqrt(max((modulus + zr) * 0.5, 0.0));
    let ti_abs = sqrt(max((modulus - zr) * 0.5, 0.0));
    let ti = select(ti_abs, -ti_abs, zi < 0.0);
    let ect_r = eta * tr - k * ti;
    let ect_i = eta * ti + k * tr;
    let rs = ((c - ect_r) * (c - ect_r) + ect_i * ect_i) / ((c + ect_r) * (c + ect_r) + ect_i * ect_i);
    let eci_r = eta * c;
    let eci_i = k * c;
    let rp = ((eci_r - tr) * (eci_r - tr) + (eci_i - ti) * (eci_i - ti))
        / ((eci_r + tr) * (eci_r + tr) + (eci_i + ti) * (eci_i + ti));
    return 0.5 * (rs + rp);
}

fn fresnel_conductor(cos_i: f32, eta: vec3<f32>, k: vec3<f32>) -> vec3<f32> {
    let c = clamp(cos_i, 0.0, 1.0);
    return vec3<f32>(
        fresnel_conductor_channel(c, eta.x, k.x),
        fresnel_conductor_channel(c, eta.y, k.y),
        fresnel_conductor_channel(c, eta.z, k.z),
    );
}

// --- GGX (`material/microfacet.rs`) ---

// `reflect`: w mirrored about the unit vector h.
fn reflect_about(w: vec3<f32>, h: vec3<f32>) -> vec3<f32> {
    return 2.0 * dot(w, h) * h - w;
}

struct Ggx {
    ax: f32,
    ay: f32,
}

fn ggx_is_smooth(g: Ggx) -> bool {
    return max(g.ax, g.ay) < SMOOTH_ALPHA;
}

fn ggx_d(g: Ggx, h: vec3<f32>) -> f32 {
    if h.z <= 0.0 {
        return 0.0;
    }
    let x = h.x / g.ax;
    let y = h.y / g.ay;
    let e = x * x + y * y + h.z * h.z;
    return 1.0 / (PI * g.ax * g.ay * e * e);
}

fn ggx_lambda(g: Ggx, w: vec3<f32>) -> f32 {
    let x = g.ax * w.x;
    let y = g.ay * w.y;
    let xy2 = x * x + y * y;
    if xy2 <= 0.0 {
        return 0.0;
    }
    let tan2 = xy2 / (w.z * w.z);
    return 0.5 * (sqrt(1.0 + tan2) - 1.0);
}

fn ggx_smith_g1(g: Ggx, w: vec3<f32>) -> f32 {
    return 1.0 / (1.0 + ggx_lambda(g, w));
}

fn ggx_g1(g: Ggx, w: vec3<f32>, h: vec3<f32>) -> f32 {
    if dot(w, h) * w.z <= 0.0 {
        return 0.0;
    }
    return 1.0 / (1.0 + ggx_lambda(g, w));
}

// --- The models, reflection only, in the shading frame (z = n) unless named _world ---

fn blinn_phong_specular_world(m: Material, n: vec3<f32>, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    let h = try_normalize(wo + wi);
    if !h.ok {
        return vec3<f32>(0.0);
    }
    let shininess = m.a.w;
    let normalisation = (shininess + 8.0) / (8.0 * PI);
    return m.b.rgb * normalisation * pow_nonnegative(max(dot(n, h.v), 0.0), shininess);
}

// `Conductor::reflectance`: the tinted Fresnel reflectance.
fn conductor_reflectance(m: Material, cos_i: f32) -> vec3<f32> {
    return fresnel_conductor(cos_i, m.a.rgb, m.b.rgb) * m.tint.rgb;
}

fn conductor_eval(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    let g = Ggx(m.a.w, m.b.w);
    if ggx_is_smooth(g) || wo.z <= 0.0 || wi.z <= 0.0 {
        return vec3<f32>(0.0);
    }
    let h = try_normalize(wo + wi);
    if !h.ok {
        return vec3<f32>(0.0);
    }
    let f = conductor_reflectance(m, dot(wo, h.v));
    return f * (ggx_d(g, h.v) * ggx_g1(g, wo, h.v) * ggx_g1(g, wi, h.v) / (4.0 * wo.z * wi.z));
}

// `Dielectric::half_vector`: the generalised half vector of a pair of directions, or not ok.
struct HalfVector {
    ok: bool,
    wm: vec3<f32>,
    etap: f32,
    reflection: bool,
}

fn dielectric_half_vector(ior: f32, wo: vec3<f32>, wi: vec3<f32>) -> HalfVector {
    let reflection = wo.z * wi.z > 0.0;
    var etap = 1.0;
    if !reflection {
        etap = select(1.0 / ior, ior, wo.z > 0.0);
    }
    let sum = wi * etap + wo;
    if wi.z == 0.0 || wo.z == 0.0 || dot(sum, sum) == 0.0 {
        return HalfVector(false, vec3<f32>(0.0), 1.0, false);
    }
    var wm = normalize(sum);
    if wm.z < 0.0 {
        wm = -wm;
    }
    // Micro-normals seen from behind by either direction contribute nothing.
    if dot(wm, wi) * wi.z < 0.0 || dot(wm, wo) * wo.z < 0.0 {
        return HalfVector(false, vec3<f32>(0.0), 1.0, false);
    }
    return HalfVector(true, wm, etap, reflection);
}

// `Dielectric::eval`, both sides: the rough reflection and transmission lobes (delta
// interfaces scatter nothing a light direction can hit).
fn dielectric_eval(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    let ior = m.a.x;
    let g = Ggx(m.a.y, m.a.z);
    if ggx_is_smooth(g) || ior == 1.0 {
        return vec3<f32>(0.0);
    }
    let hv = dielectric_half_vector(ior, wo, wi);
    if !hv.ok {
        return vec3<f32>(0.0);
    }
    let wm = hv.wm;
    let f = fresnel_dielectric(dot(wo, wm), ior);
    let d = ggx_d(g, wm);
    let gg = ggx_smith_g1(g, wo) * ggx_smith_g1(g, wi);
    if hv.reflection {
        return vec3<f32>(d * gg * f / abs(4.0 * wi.z * wo.z));
    }
    let s = dot(wi, wm) + dot(wo, wm) / hv.etap;
    let denom = s * s * wi.z * wo.z;
    let ft = d * (1.0 - f) * gg * abs(dot(wi, wm) * dot(wo, wm) / denom);
    return m.tint.rgb * (ft / (hv.etap * hv.etap));
}

fn pbr_ggx(m: Material) -> Ggx {
    let a = max(m.b.x * m.b.x, MIN_ALPHA);
    return Ggx(a, a);
}

fn pbr_diffuse_albedo(m: Material) -> vec3<f32> {
    return m.a.rgb * (1.0 - m.a.w);
}

fn pbr_specular(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return vec3<f32>(0.0);
    }
    let h = try_normalize(wo + wi);
    if !h.ok {
        return vec3<f32>(0.0);
    }
    let g = pbr_ggx(m);
    let f0 = mix(vec3<f32>(0.04), m.a.rgb, m.a.w);
    return fresnel_schlick(dot(wo, h.v), f0) * (ggx_d(g, h.v) * ggx_g1(g, wo, h.v) * ggx_g1(g, wi, h.v) / (4.0 * wo.z * wi.z));
}

// --- What the raster pass calls (`Surface` methods) ---

// `Surface::ambient_albedo`: the colour that multiplies ambient radiance.
fn ambient_albedo(m: Material) -> vec3<f32> {
    switch m.surface {
        case SURFACE_DIFFUSE, SURFACE_BLINN_PHONG: {
            return m.a.rgb;
        }
        case SURFACE_PBR: {
            return pbr_diffuse_albedo(m);
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}

fn diffuse_brdf(m: Material) -> vec3<f32> {
    return ambient_albedo(m) * FRAC_1_PI;
}

// `Surface::eval`: f(wo, wi) for world directions around the unit normal n, reflection only.
fn surface_eval(m: Material, n: vec3<f32>, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if dot(n, wi) <= 0.0 || dot(n, wo) <= 0.0 {
        return vec3<f32>(0.0);
    }
    switch m.surface {
        case SURFACE_DIFFUSE: {
            return m.a.rgb * FRAC_1_PI;
        }
        case SURFACE_BLINN_PHONG: {
            return m.a.rgb * FRAC_1_PI + blinn_phong_specular_world(m, n, wo, wi);
        }
        case SURFACE_CONDUCTOR, SURFACE_DIELECTRIC, SURFACE_PBR: {
            let f = frame_from_normal(n);
            let lo = to_local(f, wo);
            let li = to_local(f, wi);
            if m.surface == SURFACE_CONDUCTOR {
                return conductor_eval(m, lo, li);
            }
            if m.surface == SURFACE_DIELECTRIC {
                return dielectric_eval(m, lo, li);
            }
            if lo.z <= 0.0 || li.z <= 0.0 {
                return vec3<f32>(0.0);
            }
            return pbr_diffuse_albedo(m) * FRAC_1_PI + pbr_specular(m, lo, li);
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}

// `Surface::glossy_eval`: the BRDF without its Lambertian part.
fn glossy_eval(m: Material, n: vec3<f32>, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if dot(n, wi) <= 0.0 || dot(n, wo) <= 0.0 {
        return vec3<f32>(0.0);
    }
    switch m.surface {
        case SURFACE_BLINN_PHONG: {
            return blinn_phong_specular_world(m, n, wo, wi);
        }
        case SURFACE_CONDUCTOR: {
            return surface_eval(m, n, wo, wi);
        }
        case SURFACE_PBR: {
            let f = frame_from_normal(n);
            return pbr_specular(m, to_local(f, wo), to_local(f, wi));
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}
