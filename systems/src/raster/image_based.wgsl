// Image-based lighting in the raster shader: the WGSL twin of `raster/image_based.rs`
// (`ImageBasedSource::reflected` and the kernels it calls), function for function. The map's
// prepared form is read from the `ImageBased` record (written by `raster/gpu/mod.rs`'
// `image_based_record`) and the texture pool: the ladder's rungs and the DFG table are texture
// records, filtered by `texture.wgsl`'s bilinear twin of the CPU's. Needs `bsdf.wgsl`,
// `texture.wgsl` and `environment_frame.wgsl` before it.

// 288 bytes:
//   info: x 1 when a map lights the view, y the DFG table's level-0 record word, z 1 with
//         Filament's multiple-scattering compensation
//   rungs: the ladder's level-0 record words, rungs 0–3 then 4–5 (rung 0 is the map itself)
//   map_from_world: turns world directions into the map's frame (columns)
//   intensity: x the map's radiance scale
//   sh: the irradiance's nine coefficients (rgb), in `sh::basis`' order
//   sun: the sun taken out of rung 0 (`SunDisc`): its map-frame direction (xyz) and solid angle
//        (w; 0: none)
//   sun_radiance: its mean radiance (rgb, the intensity included)
struct ImageBased {
    info: vec4<u32>,
    rungs: array<vec4<u32>, 2>,
    map_from_world: mat3x3<f32>,
    intensity: vec4<f32>,
    sh: array<vec4<f32>, 9>,
    sun: vec4<f32>,
    sun_radiance: vec4<f32>,
}

// `image_based::LEVELS`, `DFG_SIZE`, and the map's wrap (`MAP_WRAP`: u repeats, v clamps).
const IBL_LEVELS: u32 = 6u;
const IBL_DFG_SIZE: f32 = 32.0;
const IBL_MAP_WRAP: u32 = WRAP_REPEAT | (WRAP_CLAMP << 4u);

// `SphericalHarmonics9::irradiance`: E(n) for map-frame n, floored at zero.
fn ibl_irradiance(ibl: ImageBased, n: vec3<f32>) -> vec3<f32> {
    let b = array<f32, 9>(
        0.282095,
        0.488603 * n.y,
        0.488603 * n.z,
        0.488603 * n.x,
        1.092548 * n.x * n.y,
        1.092548 * n.y * n.z,
        0.315392 * (3.0 * n.z * n.z - 1.0),
        1.092548 * n.x * n.z,
        0.546274 * (n.x * n.x - n.y * n.y),
    );
    var e = vec3<f32>(0.0);
    for (var i = 0u; i < 9u; i++) {
        e += ibl.sh[i].rgb * b[i];
    }
    return max(e, vec3<f32>(0.0));
}

fn ibl_rung(ibl: ImageBased, k: u32) -> u32 {
    return ibl.rungs[k / 4u][k % 4u];
}

// `ImageBasedLight::prefiltered`: radiance along map-frame d prefiltered by roughness rho.
fn ibl_prefiltered_map(ibl: ImageBased, d: vec3<f32>, rho: f32) -> vec3<f32> {
    let x = clamp(rho, 0.0, 1.0) * f32(IBL_LEVELS - 1u);
    let below = min(u32(floor(x)), IBL_LEVELS - 2u);
    let t = x - f32(below);
    let uv = environment_direction_to_uv(d);
    let low = texture_bilinear(ibl_rung(ibl, below), 0u, IBL_MAP_WRAP, uv).rgb;
    var value = low;
    if t != 0.0 {
        value = low * (1.0 - t) + texture_bilinear(ibl_rung(ibl, below + 1u), 0u, IBL_MAP_WRAP, uv).rgb * t;
    }
    return value * ibl.intensity.x;
}

// `ImageBasedSource::prefiltered`: the same for a world direction.
fn ibl_prefiltered(ibl: ImageBased, d: vec3<f32>, rho: f32) -> vec3<f32> {
    return ibl_prefiltered_map(ibl, ibl.map_from_world * d, rho);
}

// `dfg`: (A, B) at view cosine mu and roughness rho, between the table's nodes.
fn ibl_dfg(ibl: ImageBased, mu: f32, rho: f32) -> vec2<f32> {
    let uv = (clamp(vec2<f32>(mu, rho), vec2<f32>(0.0), vec2<f32>(1.0)) * (IBL_DFG_SIZE - 1.0) + 0.5) / IBL_DFG_SIZE;
    return texture_bilinear(ibl.info.y, 0u, WRAP_CLAMP | (WRAP_CLAMP << 4u), uv).xy;
}

// `specular_occlusion` (Lagarde & de Rousiers 2014).
fn ibl_specular_occlusion(mu: f32, ao: f32, alpha: f32) -> f32 {
    if ao >= 1.0 {
        return 1.0;
    }
    return clamp(pow(mu + ao, exp2(-16.0 * alpha - 1.0)) - 1.0 + ao, 0.0, 1.0);
}

// `refract`: d refracted at a surface whose unit normal n faces it, eta = η_from/η_to; w = 0
// under total internal reflection.
fn ibl_refract(d: vec3<f32>, n: vec3<f32>, eta: f32) -> vec4<f32> {
    let cos_i = -dot(n, d);
    let sin2_t = eta * eta * max(1.0 - cos_i * cos_i, 0.0);
    if sin2_t >= 1.0 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(normalize(eta * d + (eta * cos_i - sqrt(1.0 - sin2_t)) * n), 1.0);
}

// `refracted_through`: out through a ball of the surface's curvature, or a thin slab.
fn ibl_refracted_through(n: vec3<f32>, wo: vec3<f32>, ior: f32, curvature: f32) -> vec3<f32> {
    let incoming = -wo;
    let t = ibl_refract(incoming, n, 1.0 / ior);
    if t.w == 0.0 || curvature <= 0.0 {
        return incoming;
    }
    let radius = 1.0 / curvature;
    let exit = t.xyz * (2.0 * radius * -dot(n, t.xyz));
    let outward = (exit + n * radius) / radius;
    let out = ibl_refract(t.xyz, -outward, ior);
    return select(t.xyz, out.xyz, out.w != 0.0);
}

// `dominant_direction`: where the GGX lobe of roughness rho points most.
fn ibl_dominant_direction(n: vec3<f32>, r: vec3<f32>, rho: f32) -> vec3<f32> {
    let alpha = rho * rho;
    let smoothness = clamp(1.0 - alpha, 0.0, 1.0);
    return normalize(mix(n, r, smoothness * (sqrt(smoothness) + alpha)));
}

// `perceptual`: ρ of an isotropic-equivalent lobe.
fn ibl_perceptual(ax: f32, ay: f32) -> f32 {
    return sqrt(sqrt(ax * ay));
}

// `ImageBasedSource::split_sum`: F0·A + B (compensated on request), specular-occluded.
fn ibl_split_sum(ibl: ImageBased, f0: vec3<f32>, mu: f32, rho: f32, occlusion: f32) -> vec3<f32> {
    let ab = ibl_dfg(ibl, mu, rho);
    var scale = f0 * ab.x + vec3<f32>(ab.y);
    if ibl.info.z != 0u && ab.x + ab.y > 0.0 {
        scale *= vec3<f32>(1.0) + f0 * (1.0 / (ab.x + ab.y) - 1.0);
    }
    return scale * ibl_specular_occlusion(mu, occlusion, rho * rho);
}

// `mirror_share`: rung 0's share of a lookup at roughness rho.
fn ibl_mirror_share(rho: f32) -> f32 {
    return max(1.0 - max(rho, 0.0) * f32(IBL_LEVELS - 1u), 0.0);
}

// `disc_coverage`: the share of a flat disc of area a_area that one of area b_area, its centre
// `distance` away, covers.
fn ibl_disc_coverage(distance: f32, a_area: f32, b_area: f32) -> f32 {
    let ra = sqrt(a_area / PI);
    let rb = sqrt(b_area / PI);
    let d = distance;
    if d >= ra + rb {
        return 0.0;
    }
    if d + ra <= rb {
        return 1.0;
    }
    if d + rb <= ra {
        return b_area / a_area;
    }
    let ra2 = ra * ra;
    let rb2 = rb * rb;
    let d2 = d * d;
    let alpha = acos(clamp((d2 + ra2 - rb2) / (2.0 * d * ra), -1.0, 1.0));
    let beta = acos(clamp((d2 + rb2 - ra2) / (2.0 * d * rb), -1.0, 1.0));
    let kite = sqrt(max((-d + ra + rb) * (d + ra - rb) * (d - ra + rb) * (d + ra + rb), 0.0));
    return clamp((ra2 * alpha + rb2 * beta - 0.5 * kite) / a_area, 0.0, 1.0);
}

// `SunDisc::glint`: the sun averaged over a footprint of solid angle `footprint` around the
// map-frame unit direction d. (The angle by atan2 of the cross and dot products, as glam's
// `angle_between` is not: acos of a dot near 1 loses the sun's scale.)
fn ibl_sun_glint(ibl: ImageBased, d: vec3<f32>, footprint: f32) -> vec3<f32> {
    let s = ibl.sun.xyz;
    let angle = atan2(length(cross(d, s)), dot(d, s));
    return ibl.sun_radiance.rgb * ibl_disc_coverage(angle, footprint, ibl.sun.w);
}

// `moved_normal`: the normal one pixel step away on a surface of this curvature.
fn ibl_moved_normal(n: vec3<f32>, curvature: f32, step: vec3<f32>) -> vec3<f32> {
    return normalize(n + (step - n * dot(n, step)) * curvature);
}

// `swept`: the solid angle unit directions d, dx, dy span.
fn ibl_swept(d: vec3<f32>, dx: vec3<f32>, dy: vec3<f32>) -> f32 {
    return length(cross(dx - d, dy - d));
}

// `reflection_footprint`: r, the reflection about the pixel centre's normal, and about the
// normals nx, ny one step away.
fn ibl_reflection_footprint(r: vec3<f32>, wo: vec3<f32>, nx: vec3<f32>, ny: vec3<f32>) -> f32 {
    return ibl_swept(r, reflect_about(wo, nx), reflect_about(wo, ny));
}

// `refraction_footprint`: t, the direction refracted at the pixel's centre, and through nx, ny.
fn ibl_refraction_footprint(t: vec3<f32>, wo: vec3<f32>, ior: f32, curvature: f32, nx: vec3<f32>, ny: vec3<f32>) -> f32 {
    return ibl_swept(t, ibl_refracted_through(nx, wo, ior, curvature), ibl_refracted_through(ny, wo, ior, curvature));
}

// `ImageBasedSource::reflected`: what the map reflects (and a dielectric transmits) from a
// point with unit shading normal n towards wo. Each model sets its reflection's weight and
// roughness, and its transmission's; the map is read at two call sites only (llvmpipe inlines
// every call, and each lookup costs pipeline compilation time).
fn ibl_reflected(ibl: ImageBased, m: Material, n: vec3<f32>, wo: vec3<f32>, curvature: f32, occlusion: f32, dpx: vec3<f32>, dpy: vec3<f32>) -> vec3<f32> {
    let mu = dot(n, wo);
    if mu <= 0.0 {
        return vec3<f32>(0.0);
    }
    let r = reflect_about(wo, n);
    let diffuse = ambient_albedo(m) * FRAC_1_PI * ibl_irradiance(ibl, ibl.map_from_world * n) * occlusion;
    var reflection = vec3<f32>(0.0);
    var rho = 0.0;
    var through = vec3<f32>(0.0);
    var direction = r;
    var ior = 1.0;
    switch m.surface {
        case SURFACE_CONDUCTOR: {
            if ggx_is_smooth(Ggx(m.a.w, m.b.w)) {
                reflection = fresnel_conductor(mu, m.a.rgb, m.b.rgb) * m.tint.rgb;
            } else {
                rho = ibl_perceptual(m.a.w, m.b.w);
                reflection = m.tint.rgb * ibl_split_sum(ibl, fresnel_conductor(1.0, m.a.rgb, m.b.rgb), mu, rho, occlusion);
            }
        }
        case SURFACE_PBR: {
            rho = m.b.x;
            reflection = ibl_split_sum(ibl, mix(vec3<f32>(0.04), m.a.rgb, m.a.w), mu, rho, occlusion);
        }
        case SURFACE_BLINN_PHONG: {
            reflection = m.b.rgb;
            rho = sqrt(sqrt(2.0 / (m.a.w + 2.0)));
        }
        case SURFACE_DIELECTRIC: {
            ior = m.a.x;
            let specular_only = ggx_is_smooth(Ggx(m.a.y, m.a.z)) || ior == 1.0;
            rho = select(ibl_perceptual(m.a.y, m.a.z), 0.0, specular_only);
            let fresnel = fresnel_dielectric(mu, ior);
            reflection = vec3<f32>(fresnel);
            through = (1.0 - fresnel) * (1.0 - fresnel) * m.tint.rgb;
            direction = ibl_refracted_through(n, wo, ior, curvature);
        }
        default: {}
    }
    var specular = reflection * ibl_prefiltered(ibl, ibl_dominant_direction(n, r, rho), rho);
    if any(through != vec3<f32>(0.0)) {
        specular += through * ibl_prefiltered(ibl, direction, rho);
    }
    // The sun taken out of the mirror rung, in that rung's share, along both lookups.
    let share = ibl_mirror_share(rho);
    if ibl.sun.w > 0.0 && share > 0.0 && any(reflection != vec3<f32>(0.0)) {
        let nx = ibl_moved_normal(n, curvature, dpx);
        let ny = ibl_moved_normal(n, curvature, dpy);
        let footprint = ibl_reflection_footprint(r, wo, nx, ny);
        var glint = reflection * ibl_sun_glint(ibl, ibl.map_from_world * r, footprint);
        if any(through != vec3<f32>(0.0)) {
            let refracted = ibl_refraction_footprint(direction, wo, ior, curvature, nx, ny);
            glint += through * ibl_sun_glint(ibl, ibl.map_from_world * direction, refracted);
        }
        specular += glint * share;
    }
    return diffuse + specular;
}
