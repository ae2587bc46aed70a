//! The quality knobs a sweep can turn, parsed from `NAME=V1,V2,…`.
//!
//! | knob | renderer | values |
//! |---|---|---|
//! | `spp` | trace | samples per pixel ≥ 1 |
//! | `integrator` | trace | `path`, `whitted`, `direct` |
//! | `sampler` | trace | `independent`, `stratified`, `sobol` |
//! | `max_depth` | trace | −1 (unbounded) or ≥ 1 |
//! | `bvh` | trace | `sah`, `median`, `none` (brute force; changes time only) |
//! | `msaa` | raster | 1, 2, 4, 8, 16 |
//! | `aa` | raster | `none`, `fxaa`, `taa` |
//! | `taa_frames` | raster | frames TAA accumulates before the image is measured, ≥ 1 (default 16) |
//! | `shadow_res` | raster | 256…8192 |
//! | `shadow_filter` | raster | `hard`, `pcf` (16 taps, 1.5 texels), `pcss` (16 taps) |
//! | `ibl_res` | raster | the first prefiltered level's width, 16…4096 (`ImageBasedSettings`; default 128) |
//! | `ibl_samples` | raster | GGX samples per prefiltered texel, 1…4096 (default 64) |
//! | `texture_filter` | either | `nearest`, `bilinear`, `trilinear`, `anisotropic`, `ewa` (every texture of the scene) |
//! | `backend` | either | `cpu`, `wgpu`, `auto` (the tracer runs on the CPU on every backend) |

use candela_engine::backend::BackendChoice;
use candela_engine::components::{AntiAliasing, Integrator, ShadowFilter, ShadowSettings};
use candela_engine::frame::BvhBuild;
use candela_engine::light::image_based::ImageBasedSettings;
use candela_engine::sampling::SamplerKind;
use candela_engine::texture::TextureFilter;

use crate::error::Error;
use crate::names::{ANTI_ALIASING, BVH_BUILDS, INTEGRATORS, SAMPLERS, SHADOW_FILTERS, TEXTURE_FILTERS, named, names};

/// Which renderer a knob belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Renderer {
    Trace,
    Raster,
    Either,
}

/// One value of one knob.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KnobValue {
    Spp(u32),
    Integrator(Integrator),
    Sampler(SamplerKind),
    MaxDepth(i32),
    Bvh(BvhBuild),
    Msaa(u32),
    Aa(AntiAliasing),
    TaaFrames(u32),
    ShadowRes(u32),
    ShadowFilter(ShadowFilter),
    IblRes(u32),
    IblSamples(u32),
    TextureFilter(TextureFilter),
    Backend(BackendChoice),
}

/// A knob and the values to sweep it over, in the order given.
#[derive(Clone, Debug)]
pub struct Knob {
    pub name: &'static str,
    pub values: Vec<(String, KnobValue)>,
}

/// Describes a knob's valid values for error messages.
type ValidValues = fn() -> String;

/// (name, renderer, what its values are) for every knob; named values are listed from the
/// tables in `names`, which the command line reads too.
pub const KNOBS: &[(&str, Renderer, ValidValues)] = &[
    ("spp", Renderer::Trace, || "integers ≥ 1".into()),
    ("integrator", Renderer::Trace, || names(&INTEGRATORS).join(", ")),
    ("sampler", Renderer::Trace, || names(&SAMPLERS).join(", ")),
    ("max_depth", Renderer::Trace, || "−1 or integers ≥ 1".into()),
    ("bvh", Renderer::Trace, || names(&BVH_BUILDS).join(", ")),
    ("msaa", Renderer::Raster, || "1, 2, 4, 8, 16".into()),
    ("aa", Renderer::Raster, || names(&ANTI_ALIASING).join(", ")),
    ("taa_frames", Renderer::Raster, || "integers ≥ 1".into()),
    ("shadow_res", Renderer::Raster, || {
        format!("{}…{}", ShadowSettings::RESOLUTIONS.start(), ShadowSettings::RESOLUTIONS.end())
    }),
    ("shadow_filter", Renderer::Raster, || names(&SHADOW_FILTERS).join(", ")),
    ("ibl_res", Renderer::Raster, || {
        let r = ImageBasedSettings::RESOLUTIONS;
        format!("{}…{}", r.start(), r.end())
    }),
    ("ibl_samples", Renderer::Raster, || {
        let r = ImageBasedSettings::SAMPLES;
        format!("{}…{}", r.start(), r.end())
    }),
    ("texture_filter", Renderer::Either, || names(&TEXTURE_FILTERS).join(", ")),
    ("backend", Renderer::Either, || "cpu, wgpu, auto".into()),
];

impl Knob {
    pub fn renderer(&self) -> Renderer {
        KNOBS.iter().find(|k| k.0 == self.name).map(|k| k.1).expect("parsed knobs are known")
    }
}

/// Parses `NAME=V1,V2,…`.
pub fn parse_knob(spec: &str) -> Result<Knob, Error> {
    parse(spec).map_err(Error::Invalid)
}

fn parse(spec: &str) -> Result<Knob, String> {
    let knob_names = || KNOBS.iter().map(|k| k.0).collect::<Vec<_>>().join(", ");
    let (name, list) = spec
        .split_once('=')
        .ok_or_else(|| format!("--knob '{spec}': expected NAME=V1,V2,… (knobs: {})", knob_names()))?;
    let &(name, _, valid_values) = KNOBS
        .iter()
        .find(|k| k.0 == name.trim())
        .ok_or_else(|| format!("--knob '{spec}': unknown knob '{}'; valid knobs: {}", name.trim(), knob_names()))?;
    let valid = valid_values();
    let bad = |v: &str| format!("--knob {name}: invalid value '{v}'; valid values: {valid}");
    let int = |v: &str| v.parse::<i64>().map_err(|_| bad(v));
    let mut values = Vec::new();
    for v in list.split(',').map(str::trim).filter(|v| !v.is_empty()) {
        let value = match name {
            "spp" => KnobValue::Spp(u32::try_from(int(v)?).ok().filter(|&n| n >= 1).ok_or_else(|| bad(v))?),
            "integrator" => KnobValue::Integrator(named(&INTEGRATORS, v).ok_or_else(|| bad(v))?),
            "sampler" => KnobValue::Sampler(named(&SAMPLERS, v).ok_or_else(|| bad(v))?),
            "max_depth" => match int(v)? {
                d @ (-1 | 1..=1000) => KnobValue::MaxDepth(d as i32),
                _ => return Err(bad(v)),
            },
            "bvh" => KnobValue::Bvh(named(&BVH_BUILDS, v).ok_or_else(|| bad(v))?),
            "msaa" => match int(v)? {
                m @ (1 | 2 | 4 | 8 | 16) => KnobValue::Msaa(m as u32),
                _ => return Err(bad(v)),
            },
            "aa" => KnobValue::Aa(named(&ANTI_ALIASING, v).ok_or_else(|| bad(v))?),
            "taa_frames" => {
                KnobValue::TaaFrames(u32::try_from(int(v)?).ok().filter(|&n| n >= 1).ok_or_else(|| bad(v))?)
            }
            "shadow_res" => KnobValue::ShadowRes(
                u32::try_from(int(v)?)
                    .ok()
                    .filter(|r| ShadowSettings::RESOLUTIONS.contains(r))
                    .ok_or_else(|| bad(v))?,
            ),
            "shadow_filter" => KnobValue::ShadowFilter(named(&SHADOW_FILTERS, v).ok_or_else(|| bad(v))?),
            "ibl_res" => KnobValue::IblRes(
                u32::try_from(int(v)?)
                    .ok()
                    .filter(|r| ImageBasedSettings::RESOLUTIONS.contains(r))
                    .ok_or_else(|| bad(v))?,
            ),
            "ibl_samples" => KnobValue::IblSamples(
                u32::try_from(int(v)?)
                    .ok()
                    .filter(|n| ImageBasedSettings::SAMPLES.contains(n))
                    .ok_or_else(|| bad(v))?,
            ),
            "texture_filter" => KnobValue::TextureFilter(named(&TEXTURE_FILTERS, v).ok_or_else(|| bad(v))?),
            "backend" => KnobValue::Backend(BackendChoice::from_name(v).ok_or_else(|| bad(v))?),
            _ => return Err(bad(v)),
        };
        values.push((v.to_string(), value));
    }
    if values.is_empty() {
        return Err(format!("--knob {name}: no values given; valid values: {valid}"));
    }
    Ok(Knob { name, values })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knobs_parse_and_bad_ones_say_what_is_valid() {
        let k = parse_knob("spp=4,16, 64").unwrap();
        assert_eq!(k.name, "spp");
        assert_eq!(k.values.iter().map(|v| v.1).collect::<Vec<_>>(), [4, 16, 64].map(KnobValue::Spp));
        assert_eq!(k.renderer(), Renderer::Trace);
        assert_eq!(parse_knob("aa=fxaa").unwrap().renderer(), Renderer::Raster);
        let e = parse_knob("colour=red").unwrap_err().to_string();
        assert!(e.contains("unknown knob 'colour'") && e.contains("spp, integrator"), "{e}");
        let e = parse_knob("msaa=3").unwrap_err().to_string();
        assert!(e.contains("invalid value '3'") && e.contains("1, 2, 4, 8, 16"), "{e}");
        assert!(parse_knob("spp").unwrap_err().to_string().contains("NAME=V1,V2"));
        let k = parse_knob("ibl_samples=16,64").unwrap();
        assert_eq!(k.values.iter().map(|v| v.1).collect::<Vec<_>>(), [16, 64].map(KnobValue::IblSamples));
        assert_eq!(k.renderer(), Renderer::Raster);
        let e = parse_knob("ibl_res=8").unwrap_err().to_string();
        assert!(e.contains("16…4096"), "{e}");
        assert!(parse_knob("integrator=").unwrap_err().to_string().contains("no values"));
    }

    /// The module's doc table describes the knobs in words; this keeps it from drifting from
    /// `KNOBS`: the same knobs in the same order, the same renderers, and every one-word valid
    /// value (the named ones, msaa's counts, shadow_res's range) in its row.
    #[test]
    fn the_doc_table_lists_every_knob_with_its_renderer_and_values() {
        let rows: Vec<Vec<&str>> = include_str!("knob.rs")
            .lines()
            .filter_map(|line| line.strip_prefix("//! | `"))
            .map(|row| row.split(" | ").collect())
            .collect();
        let documented: Vec<&str> = rows.iter().map(|row| row[0].trim_end_matches('`')).collect();
        assert_eq!(documented, KNOBS.iter().map(|k| k.0).collect::<Vec<_>>());
        for (row, &(name, renderer, valid_values)) in rows.iter().zip(KNOBS) {
            // The table names a renderer by its variant, in lower case.
            assert_eq!(row[1], format!("{renderer:?}").to_lowercase(), "knob {name}");
            for value in valid_values().split(", ").filter(|v| !v.contains(' ')) {
                assert!(row[2].contains(value), "knob {name}: value {value} is not in its doc row");
            }
        }
    }
}
