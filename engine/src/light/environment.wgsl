// `light::environment`: an equirectangular environment map, its record and tables read through
// `environment_word(i)` (word i of the environment table, which the including shader declares;
// `EnvironmentMap::gpu_table` writes it) and its image from the texture pool (`texture.wgsl`).
//
// Table words: 0 width, 1 height, 2 the image's level-0 record in the texture pool, 3 1 when
// it has a distribution, 4–6 where the distribution's tables start (marginal, conditional,
// pdf), 7 the intensity (f32 bits), 8–16 world_from_map (columns), then the tables (f32 bits).

const ENVIRONMENT_HEADER_WORDS: u32 = 20u;

fn distribution_value(i: u32) -> f32 {
    return bitcast<f32>(environment_word(i));
}

fn environment_f32(i: u32) -> f32 {
    return bitcast<f32>(environment_word(i));
}

// (Written out: a `let` of a constant vector, swizzled into these offsets, crashed naga 30's
// SPIR-V writer — "Expression is not cached" — which `systems::wgsl::validate` now runs.)
fn environment_column(first: u32) -> vec3<f32> {
    return vec3<f32>(environment_f32(first), environment_f32(first + 1u), environment_f32(first + 2u));
}

fn environment_world_from_map() -> mat3x3<f32> {
    return mat3x3<f32>(environment_column(8u), environment_column(11u), environment_column(14u));
}

fn environment_distribution() -> Distribution2D {
    return Distribution2D(environment_word(0u), environment_word(1u), environment_word(4u), environment_word(5u), environment_word(6u));
}

// `PlacedEnvironment::radiance`: Le from the world direction d (unit).
fn environment_map_radiance(d: vec3<f32>) -> vec3<f32> {
    let local = transpose(environment_world_from_map()) * d;
    let wrap = WRAP_REPEAT | (WRAP_CLAMP << 4u);
    let texel = texture_bilinear(environment_word(2u), 0u, wrap, environment_direction_to_uv(local));
    return texel.rgb * environment_f32(7u);
}

// `PlacedEnvironment::pdf`.
fn environment_map_pdf(d: vec3<f32>) -> f32 {
    if environment_word(3u) == 0u {
        return 0.0;
    }
    let local = transpose(environment_world_from_map()) * d;
    let sin_theta = length(local.xz);
    if sin_theta == 0.0 {
        return 0.0;
    }
    return distribution_pdf(environment_distribution(), environment_direction_to_uv(local)) / (2.0 * PI * PI * sin_theta);
}

struct EnvironmentSample {
    ok: bool,
    wi: vec3<f32>,
    pdf: f32,
}

// `PlacedEnvironment::sample`.
fn environment_map_sample(u: vec2<f32>) -> EnvironmentSample {
    if environment_word(3u) == 0u {
        return EnvironmentSample(false, vec3<f32>(0.0), 0.0);
    }
    let drawn = distribution_sample(environment_distribution(), u);
    let d = environment_uv_to_direction(drawn.xy);
    if !(d.w > 0.0 && drawn.z > 0.0) {
        return EnvironmentSample(false, vec3<f32>(0.0), 0.0);
    }
    return EnvironmentSample(true, environment_world_from_map() * d.xyz, drawn.z / (2.0 * PI * PI * d.w));
}
