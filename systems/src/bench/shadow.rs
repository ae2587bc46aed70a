//! `candela bench shadows SCENE`: what shadow quality costs. For every shadow-map resolution and
//! filter, the raster frame's time (shadow pass + raster pass, median of warm runs) and its error
//! (mean FLIP, RMSE) against the traced `direct` reference, rendered once.
//!
//! Every light with shadows gets the resolution and filter under test. PCSS needs a light size:
//! lights whose scene gives none use `PCSS_FALLBACK_SIZE` (point and spot lights) or
//! `PCSS_FALLBACK_DEGREES` (directional); area lights derive it from their area.

use std::path::PathBuf;

use bevy_ecs::component::Mutable;
use bevy_ecs::prelude::*;
use candela_engine::components::{
    AreaLight, Camera, DirectionalLight, Integrator, PointLight, ShadowFilter, ShadowSettings, SpotLight,
};
use candela_engine::image::{flip, rmse};

use crate::RenderMode;
use crate::trace::film::TraceFilm;
use crate::trace::integrators::TraceOptions;

/// Metres: a small bulb.
pub const PCSS_FALLBACK_SIZE: f32 = 0.05;
/// Degrees: the sun.
pub const PCSS_FALLBACK_DEGREES: f32 = 0.53;

#[derive(Clone, Debug)]
pub struct ShadowBench {
    pub scene: PathBuf,
    /// Samples per pixel of the traced reference.
    pub spp: u32,
    pub resolutions: Vec<u32>,
    pub filters: Vec<ShadowFilter>,
    /// Timed frames per setting (after one warm-up frame); the median is reported.
    pub runs: usize,
    pub threads: usize,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ShadowBenchRow {
    pub resolution: u32,
    pub filter: String,
    pub shadow_ms: f64,
    pub raster_ms: f64,
    pub frame_ms: f64,
    pub flip: f32,
    pub rmse: f32,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ShadowBenchResult {
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub reference_spp: u32,
    pub threads: usize,
    /// The same frame with shadows off, for scale.
    pub unshadowed: ShadowBenchRow,
    pub rows: Vec<ShadowBenchRow>,
}

/// A filter's name as the RON scene and the CLI write it.
pub fn filter_label(filter: &ShadowFilter) -> String {
    match *filter {
        ShadowFilter::Hard => "Hard".into(),
        ShadowFilter::Pcf { taps, radius } => format!("Pcf {taps} r{radius}"),
        ShadowFilter::Pcss { taps, .. } => format!("Pcss {taps}"),
    }
}

pub fn run_shadow_bench(config: &ShadowBench) -> Result<ShadowBenchResult, String> {
    let mut engine = crate::engine_for_scene_file(&config.scene).map_err(|e| e.to_string())?;
    engine.set_threads(config.threads).map_err(|e| e.to_string())?;
    let camera = *engine.cameras().first().ok_or("the scene has no camera")?;
    let (width, height, exposure, tonemap) = {
        let c = engine.world().get::<Camera>(camera).expect("camera");
        (c.width, c.height, c.exposure, c.tonemap)
    };
    let options =
        TraceOptions { spp: config.spp, integrator: Integrator::Direct, max_depth: 2, ..TraceOptions::default() };
    engine.world_mut().insert_resource(RenderMode { raster: false, trace: Some(options) });
    engine.run_frame();
    let reference = engine.world().get::<TraceFilm>(camera).ok_or("no traced film")?.mean();
    engine.world_mut().insert_resource(RenderMode::default());

    let original = shadow_lights(engine.world_mut());
    if original.is_empty() {
        return Err(format!("{}: no light has shadows: true", config.scene.display()));
    }
    let measure = |engine: &mut candela_engine::Engine, resolution: u32, filter: String| {
        engine.run_frame(); // Warm: allocations, caches.
        let mut shadow_ms = Vec::new();
        let mut raster_ms = Vec::new();
        for _ in 0..config.runs.max(1) {
            let report = engine.run_frame();
            shadow_ms.push(report.pass("shadow").and_then(|p| p.ms).unwrap_or(0.0));
            raster_ms.push(report.pass("raster").and_then(|p| p.ms).unwrap_or(0.0));
        }
        let film = engine.frame(camera).expect("raster film");
        let (shadow_ms, raster_ms) = (median(&mut shadow_ms), median(&mut raster_ms));
        ShadowBenchRow {
            resolution,
            filter,
            shadow_ms,
            raster_ms,
            frame_ms: shadow_ms + raster_ms,
            flip: flip(&reference, film, exposure, tonemap).mean,
            rmse: rmse(&reference, film),
        }
    };

    set_shadows(engine.world_mut(), &original, None);
    let unshadowed = measure(&mut engine, 0, "off".into());
    let mut rows = Vec::new();
    for &resolution in &config.resolutions {
        for filter in &config.filters {
            set_shadows(engine.world_mut(), &original, Some((resolution, *filter)));
            rows.push(measure(&mut engine, resolution, filter_label(filter)));
        }
    }
    Ok(ShadowBenchResult {
        scene: super::display_name(&config.scene),
        width,
        height,
        reference_spp: config.spp,
        threads: engine.world().resource::<candela_engine::backend::CpuBackend>().threads(),
        unshadowed,
        rows,
    })
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Which kind of light an entity with shadows is (for the PCSS size fallback).
#[derive(Clone, Copy)]
enum Kind {
    Positional,
    Directional,
    Area,
}

/// A light component with a `shadows` switch.
trait ShadowSwitch: Component<Mutability = Mutable> {
    const KIND: Kind;
    fn switch(&mut self) -> &mut bool;
}

macro_rules! shadow_switch {
    ($light:ty, $kind:expr) => {
        impl ShadowSwitch for $light {
            const KIND: Kind = $kind;
            fn switch(&mut self) -> &mut bool {
                &mut self.shadows
            }
        }
    };
}
shadow_switch!(PointLight, Kind::Positional);
shadow_switch!(SpotLight, Kind::Positional);
shadow_switch!(DirectionalLight, Kind::Directional);
shadow_switch!(AreaLight, Kind::Area);

/// Lights with shadows on, with their settings as the scene gave them.
fn shadow_lights(world: &mut World) -> Vec<(Entity, Kind, ShadowSettings)> {
    fn of<L: ShadowSwitch>(world: &mut World, out: &mut Vec<(Entity, Kind, ShadowSettings)>) {
        let mut q = world.query::<(Entity, &mut L, Option<&ShadowSettings>)>();
        for (e, mut light, settings) in q.iter_mut(world) {
            if *light.switch() {
                out.push((e, L::KIND, settings.copied().unwrap_or_default()));
            }
        }
    }
    let mut out = Vec::new();
    of::<PointLight>(world, &mut out);
    of::<SpotLight>(world, &mut out);
    of::<DirectionalLight>(world, &mut out);
    of::<AreaLight>(world, &mut out);
    out
}

/// Applies (resolution, filter) to every shadow light, or turns their shadows off (`None`).
fn set_shadows(world: &mut World, lights: &[(Entity, Kind, ShadowSettings)], setting: Option<(u32, ShadowFilter)>) {
    fn switch<L: ShadowSwitch>(e: &mut EntityWorldMut, on: bool) {
        if let Some(mut l) = e.get_mut::<L>() {
            *l.switch() = on;
        }
    }
    for &(entity, kind, original) in lights {
        let mut e = world.entity_mut(entity);
        let on = setting.is_some();
        switch::<PointLight>(&mut e, on);
        switch::<SpotLight>(&mut e, on);
        switch::<DirectionalLight>(&mut e, on);
        switch::<AreaLight>(&mut e, on);
        let Some((resolution, filter)) = setting else { continue };
        let filter = match filter {
            ShadowFilter::Pcss { light_size: None, taps } => {
                let scene_size = match original.filter {
                    ShadowFilter::Pcss { light_size, .. } => light_size,
                    _ => None,
                };
                let light_size = scene_size.or(match kind {
                    Kind::Positional => Some(PCSS_FALLBACK_SIZE),
                    Kind::Directional => Some(PCSS_FALLBACK_DEGREES),
                    Kind::Area => None,
                });
                ShadowFilter::Pcss { light_size, taps }
            }
            f => f,
        };
        e.insert(ShadowSettings { resolution, filter, ..original });
    }
}
