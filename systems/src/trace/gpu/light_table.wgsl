// The scene's lights as next-event estimation draws them: the WGSL twin of `trace/lights.rs`'
// `LightSet`. One alias table over every light by power (`lights`, in `path.wgsl`), then a
// point on the light drawn (`light_sampling.wgsl`).

// `LightSet::sample` and `TraceScene::light_radiance`: draws a light by the alias table, then a
// point on it; a textured emitter's radiance is its emission there (a point lookup).
fn sample_lights(p: vec3<f32>, u_light: f32, u: vec2<f32>) -> LightSample {
    let n = params.lights;
    if n == 0u {
        return no_light_sample();
    }
    let scaled = u_light * f32(n);
    let bin = min(u32(scaled), n - 1u);
    let rest = scaled - f32(bin);
    var index = bin;
    if rest >= lights[bin].table.x {
        index = lights[bin].header.z;
    }
    let l = lights[index];
    var s = no_light_sample();
    if l.header.x == LIGHT_ENVIRONMENT_MAP {
        let e = environment_map_sample(u);
        if e.ok {
            s = LightSample(true, e.wi, T_FAR, environment_map_radiance(e.wi), e.pdf, false, vec4<f32>(0.0));
        }
    } else {
        s = sample_light(l, p, u);
    }
    s.pdf *= l.table.y;
    if s.ok && l.header.y != NONE {
        s.radiance = emission_at(materials[l.header.y], s.uv);
    }
    return s;
}

// `LightSet::pdf_emitter`: the density with which light sampling picks point q (normal n) of
// the hit triangle or sphere from p; 0 where that surface is not a sampled light.
fn pdf_emitter(instance: u32, prim: u32, p: vec3<f32>, q: vec3<f32>, n: vec3<f32>) -> f32 {
    let base = instances[instance].emitters;
    if base == NONE {
        return 0.0;
    }
    let index = lookup[base + prim];
    if index == NONE {
        return 0.0;
    }
    let l = lights[index];
    return l.table.y * light_pdf_point(l, p, q, n);
}

// `LightSet::pdf_environment`: the density of drawing the unit direction wi.
fn pdf_environment(wi: vec3<f32>) -> f32 {
    if params.environment == NONE {
        return 0.0;
    }
    let l = lights[params.environment];
    if l.header.x == LIGHT_ENVIRONMENT_MAP {
        return l.table.y * environment_map_pdf(wi);
    }
    return l.table.y * UNIFORM_SPHERE_PDF;
}

// `LightSet::environment_radiance`: Le from the unit direction wi.
fn environment_radiance(wi: vec3<f32>) -> vec3<f32> {
    let l = lights[params.environment];
    if l.header.x == LIGHT_ENVIRONMENT_MAP {
        return environment_map_radiance(wi);
    }
    return l.d.rgb;
}
