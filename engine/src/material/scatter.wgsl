// Scattering as the path tracer samples it: the WGSL twin of `Surface::{eval_local, pdf_local,
// sample_local, is_delta, transmits}` and the models' `sample`/`pdf` (`material/*.rs`,
// `microfacet.rs`'s visible-normal sampling), both sides of the surface, transmission included.
// Needs `bsdf.wgsl` (the models' evaluation, Fresnel, GGX) and `warp.wgsl` before it.

// `BsdfSample`; not ok where Rust returns `None`.
struct BsdfSample {
    ok: bool,
    wi: vec3<f32>,
    weight: vec3<f32>,
    pdf: f32,
    delta: bool,
    eta: f32,
}

fn no_sample() -> BsdfSample {
    return BsdfSample(false, vec3<f32>(0.0), vec3<f32>(0.0), 0.0, false, 1.0);
}

// `Ggx::sample_visible` (Heitz 2018); not ok where the sample falls below the stretched horizon.
fn ggx_sample_visible(g: Ggx, w: vec3<f32>, u: vec2<f32>) -> Unit {
    let wh = normalize(vec3<f32>(g.ax * w.x, g.ay * w.y, w.z));
    let len2 = wh.x * wh.x + wh.y * wh.y;
    var t1 = vec3<f32>(1.0, 0.0, 0.0);
    if len2 > 0.0 {
        t1 = vec3<f32>(-wh.y, wh.x, 0.0) / sqrt(len2);
    }
    let t2 = cross(wh, t1);
    let r = sqrt(u.x);
    let phi = 2.0 * PI * u.y;
    let p1 = r * cos(phi);
    let s = 0.5 * (1.0 + wh.z);
    let p2 = (1.0 - s) * sqrt(max(1.0 - p1 * p1, 0.0)) + s * r * sin(phi);
    let nh = p1 * t1 + p2 * t2 + sqrt(max(1.0 - p1 * p1 - p2 * p2, 0.0)) * wh;
    let h = normalize(vec3<f32>(g.ax * nh.x, g.ay * nh.y, max(nh.z, 1e-6)));
    return Unit(dot(h, w) > 0.0, h);
}

fn ggx_visible_pdf(g: Ggx, w: vec3<f32>, h: vec3<f32>) -> f32 {
    if w.z <= 0.0 {
        return 0.0;
    }
    return ggx_g1(g, w, h) * max(dot(w, h), 0.0) * ggx_d(g, h) / w.z;
}

// --- Blinn-Phong ---

fn blinn_phong_specular_probability(m: Material) -> f32 {
    let s = luminance(m.b.rgb);
    let d = luminance(m.a.rgb);
    if s + d <= 0.0 {
        return 0.0;
    }
    return s / (s + d);
}

fn blinn_phong_eval_local(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return vec3<f32>(0.0);
    }
    return m.a.rgb * FRAC_1_PI + blinn_phong_specular_world(m, vec3<f32>(0.0, 0.0, 1.0), wo, wi);
}

fn blinn_phong_pdf(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    let ps = blinn_phong_specular_probability(m);
    let shininess = m.a.w;
    var spec = 0.0;
    let h = try_normalize(wo + wi);
    if h.ok && h.v.z > 0.0 {
        spec = (shininess + 1.0) / TAU * pow_nonnegative(h.v.z, shininess) / (4.0 * dot(wo, h.v));
    }
    return ps * spec + (1.0 - ps) * cosine_hemisphere_pdf(wi);
}

fn blinn_phong_sample(m: Material, wo: vec3<f32>, u1: f32, u: vec2<f32>) -> BsdfSample {
    if wo.z <= 0.0 || (max(m.a.r, max(m.a.g, m.a.b)) <= 0.0 && max(m.b.r, max(m.b.g, m.b.b)) <= 0.0) {
        return no_sample();
    }
    var wi = vec3<f32>(0.0);
    if u1 < blinn_phong_specular_probability(m) {
        let c = pow_nonnegative(u.x, 1.0 / (m.a.w + 1.0));
        let s = sqrt(max(1.0 - c * c, 0.0));
        let phi = TAU * u.y;
        wi = reflect_about(wo, vec3<f32>(s * cos(phi), s * sin(phi), c));
    } else {
        wi = square_to_cosine_hemisphere(u);
    }
    if wi.z <= 0.0 {
        return no_sample();
    }
    let pdf = blinn_phong_pdf(m, wo, wi);
    if pdf <= 0.0 {
        return no_sample();
    }
    return BsdfSample(true, wi, blinn_phong_eval_local(m, wo, wi) * wi.z / pdf, pdf, false, 1.0);
}

// --- Conductor ---

fn conductor_pdf(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    let g = Ggx(m.a.w, m.b.w);
    if ggx_is_smooth(g) || wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    let h = try_normalize(wo + wi);
    if !h.ok {
        return 0.0;
    }
    return ggx_visible_pdf(g, wo, h.v) / (4.0 * dot(wo, h.v));
}

fn conductor_sample(m: Material, wo: vec3<f32>, u: vec2<f32>) -> BsdfSample {
    if wo.z <= 0.0 {
        return no_sample();
    }
    let g = Ggx(m.a.w, m.b.w);
    if ggx_is_smooth(g) {
        let wi = vec3<f32>(-wo.x, -wo.y, wo.z);
        return BsdfSample(true, wi, conductor_reflectance(m, wo.z), 1.0, true, 1.0);
    }
    let h = ggx_sample_visible(g, wo, u);
    if !h.ok {
        return no_sample();
    }
    let wi = reflect_about(wo, h.v);
    if wi.z <= 0.0 {
        return no_sample();
    }
    let pdf = ggx_visible_pdf(g, wo, h.v) / (4.0 * dot(wo, h.v));
    let weight = conductor_reflectance(m, dot(wo, h.v)) * ggx_g1(g, wi, h.v);
    if pdf <= 0.0 {
        return no_sample();
    }
    return BsdfSample(true, wi, weight, pdf, false, 1.0);
}

// --- Dielectric ---

fn dielectric_is_specular(m: Material) -> bool {
    return ggx_is_smooth(Ggx(m.a.y, m.a.z)) || m.a.x == 1.0;
}

fn dielectric_pdf(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    if dielectric_is_specular(m) {
        return 0.0;
    }
    let ior = m.a.x;
    let g = Ggx(m.a.y, m.a.z);
    let hv = dielectric_half_vector(ior, wo, wi);
    if !hv.ok {
        return 0.0;
    }
    let f = fresnel_dielectric(dot(wo, hv.wm), ior);
    let up = select(wo, -wo, wo.z < 0.0);
    let dm = ggx_visible_pdf(g, up, hv.wm);
    if hv.reflection {
        return dm / (4.0 * abs(dot(wo, hv.wm))) * f;
    }
    let s = dot(wi, hv.wm) + dot(wo, hv.wm) / hv.etap;
    return dm * abs(dot(wi, hv.wm)) / (s * s) * (1.0 - f);
}

// `dielectric::refract`: w through the micro-normal n on its side, η = η_t/η_i.
fn refract_through(w: vec3<f32>, n: vec3<f32>, eta: f32) -> Unit {
    let cos_i = dot(w, n);
    let sin2_t = max(1.0 - cos_i * cos_i, 0.0) / (eta * eta);
    if sin2_t >= 1.0 {
        return Unit(false, vec3<f32>(0.0));
    }
    let cos_t = sqrt(1.0 - sin2_t);
    return Unit(true, -w / eta + (cos_i / eta - cos_t) * n);
}

fn dielectric_sample(m: Material, wo: vec3<f32>, u1: f32, u: vec2<f32>) -> BsdfSample {
    if wo.z == 0.0 {
        return no_sample();
    }
    let ior = m.a.x;
    if dielectric_is_specular(m) {
        let crossing = fresnel_dielectric_crossing(wo.z, ior);
        let f = crossing.x;
        if u1 < f {
            return BsdfSample(true, vec3<f32>(-wo.x, -wo.y, wo.z), vec3<f32>(1.0), f, true, 1.0);
        }
        let s = 1.0 / crossing.z;
        let wi = vec3<f32>(-wo.x * s, -wo.y * s, crossing.y);
        return BsdfSample(true, wi, m.tint.rgb * (s * s), 1.0 - f, true, crossing.z);
    }
    let g = Ggx(m.a.y, m.a.z);
    let up = select(wo, -wo, wo.z < 0.0);
    let wm = ggx_sample_visible(g, up, u);
    if !wm.ok {
        return no_sample();
    }
    let f = fresnel_dielectric(dot(wo, wm.v), ior);
    var wi = vec3<f32>(0.0);
    if u1 < f {
        wi = reflect_about(wo, wm.v);
        if wi.z * wo.z <= 0.0 {
            return no_sample();
        }
    } else {
        let outside = dot(wo, wm.v) > 0.0;
        let refracted = refract_through(wo, select(-wm.v, wm.v, outside), select(1.0 / ior, ior, outside));
        if !refracted.ok || refracted.v.z * wo.z >= 0.0 {
            return no_sample();
        }
        wi = refracted.v;
    }
    let pdf = dielectric_pdf(m, wo, wi);
    // Rust also refuses an infinite pdf; WGSL may assume none arises, so a ceiling stands in.
    if pdf <= 0.0 || pdf > 3.0e38 {
        return no_sample();
    }
    let weight = dielectric_eval(m, wo, wi) * abs(wi.z) / pdf;
    if max(weight.x, max(weight.y, weight.z)) > 3.0e38 {
        return no_sample();
    }
    var eta = 1.0;
    if wi.z * wo.z < 0.0 {
        eta = select(1.0 / ior, ior, wo.z > 0.0);
    }
    return BsdfSample(true, wi, weight, pdf, false, eta);
}

// --- Pbr ---

fn pbr_specular_probability(m: Material, wo: vec3<f32>) -> f32 {
    let f0 = mix(vec3<f32>(0.04), m.a.rgb, m.a.w);
    let s = luminance(fresnel_schlick(wo.z, f0));
    let d = luminance(pbr_diffuse_albedo(m));
    if s + d <= 0.0 {
        return 1.0;
    }
    return clamp(s / (s + d), 0.05, 1.0);
}

fn pbr_eval_local(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return vec3<f32>(0.0);
    }
    return pbr_diffuse_albedo(m) * FRAC_1_PI + pbr_specular(m, wo, wi);
}

fn pbr_pdf(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    let ps = pbr_specular_probability(m, wo);
    var spec = 0.0;
    let h = try_normalize(wo + wi);
    if h.ok {
        spec = ggx_visible_pdf(pbr_ggx(m), wo, h.v) / (4.0 * dot(wo, h.v));
    }
    return ps * spec + (1.0 - ps) * cosine_hemisphere_pdf(wi);
}

fn pbr_sample(m: Material, wo: vec3<f32>, u1: f32, u: vec2<f32>) -> BsdfSample {
    if wo.z <= 0.0 {
        return no_sample();
    }
    var wi = vec3<f32>(0.0);
    if u1 < pbr_specular_probability(m, wo) {
        let h = ggx_sample_visible(pbr_ggx(m), wo, u);
        if !h.ok {
            return no_sample();
        }
        wi = reflect_about(wo, h.v);
    } else {
        wi = square_to_cosine_hemisphere(u);
    }
    if wi.z <= 0.0 {
        return no_sample();
    }
    let pdf = pbr_pdf(m, wo, wi);
    if pdf <= 0.0 {
        return no_sample();
    }
    return BsdfSample(true, wi, pbr_eval_local(m, wo, wi) * wi.z / pdf, pdf, false, 1.0);
}

// --- What the tracer calls (`Surface` methods) ---

fn surface_eval_local(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    switch m.surface {
        case SURFACE_DIFFUSE: {
            if wo.z <= 0.0 || wi.z <= 0.0 {
                return vec3<f32>(0.0);
            }
            return m.a.rgb * FRAC_1_PI;
        }
        case SURFACE_BLINN_PHONG: {
            return blinn_phong_eval_local(m, wo, wi);
        }
        case SURFACE_CONDUCTOR: {
            return conductor_eval(m, wo, wi);
        }
        case SURFACE_DIELECTRIC: {
            return dielectric_eval(m, wo, wi);
        }
        case SURFACE_PBR: {
            return pbr_eval_local(m, wo, wi);
        }
        default: {
            return vec3<f32>(0.0);
        }
    }
}

fn surface_pdf_local(m: Material, wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    switch m.surface {
        case SURFACE_DIFFUSE: {
            if wo.z <= 0.0 {
                return 0.0;
            }
            return cosine_hemisphere_pdf(wi);
        }
        case SURFACE_BLINN_PHONG: {
            return blinn_phong_pdf(m, wo, wi);
        }
        case SURFACE_CONDUCTOR: {
            return conductor_pdf(m, wo, wi);
        }
        case SURFACE_DIELECTRIC: {
            return dielectric_pdf(m, wo, wi);
        }
        case SURFACE_PBR: {
            return pbr_pdf(m, wo, wi);
        }
        default: {
            return 0.0;
        }
    }
}

fn surface_sample_local(m: Material, wo: vec3<f32>, u1: f32, u: vec2<f32>) -> BsdfSample {
    switch m.surface {
        case SURFACE_DIFFUSE: {
            if wo.z <= 0.0 {
                return no_sample();
            }
            let wi = square_to_cosine_hemisphere(u);
            if wi.z <= 0.0 {
                return no_sample();
            }
            return BsdfSample(true, wi, m.a.rgb, cosine_hemisphere_pdf(wi), false, 1.0);
        }
        case SURFACE_BLINN_PHONG: {
            return blinn_phong_sample(m, wo, u1, u);
        }
        case SURFACE_CONDUCTOR: {
            return conductor_sample(m, wo, u);
        }
        case SURFACE_DIELECTRIC: {
            return dielectric_sample(m, wo, u1, u);
        }
        case SURFACE_PBR: {
            return pbr_sample(m, wo, u1, u);
        }
        default: {
            return no_sample();
        }
    }
}

fn surface_is_delta(m: Material) -> bool {
    if m.surface == SURFACE_CONDUCTOR {
        return ggx_is_smooth(Ggx(m.a.w, m.b.w));
    }
    return m.surface == SURFACE_DIELECTRIC && dielectric_is_specular(m);
}

fn surface_transmits(m: Material) -> bool {
    return m.surface == SURFACE_DIELECTRIC;
}
