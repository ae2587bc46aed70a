// Display mapping: the WGSL twin of `image/tonemap.rs` (`display_rgb`, `luminance`,
// `srgb_encode`). Needs `bsdf.wgsl` before it (`luminance`).

const TONEMAP_NONE: u32 = 0u;
const TONEMAP_ACES: u32 = 1u;

// Exposure (stops) then the tonemap curve: display-referred linear RGB in [0, 1].
fn display_rgb(radiance: vec3<f32>, exposure: f32, tonemap: u32) -> vec3<f32> {
    let x = radiance * exp2(exposure);
    if tonemap == TONEMAP_ACES {
        // Narkowicz 2015's rational fit of the ACES RRT+ODT.
        return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
    }
    return clamp(x, vec3<f32>(0.0), vec3<f32>(1.0));
}

// The sRGB transfer function (IEC 61966-2-1), linear [0, 1] → encoded [0, 1].
fn srgb_encode(linear: f32) -> f32 {
    if linear <= 0.0031308 {
        return 12.92 * linear;
    }
    return 1.055 * pow(linear, 1.0 / 2.4) - 0.055;
}
