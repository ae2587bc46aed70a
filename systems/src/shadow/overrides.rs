//! Overriding a scene's shadow settings from outside (benchmarks, sweeps): every light with
//! shadows gets a resolution and filter, or loses its shadows.
//!
//! PCSS needs a light size: lights whose scene gives none use `PCSS_FALLBACK_SIZE` (point and
//! spot lights) or `PCSS_FALLBACK_DEGREES` (directional); area lights derive it from their area.

use bevy_ecs::component::Mutable;
use bevy_ecs::prelude::*;
use candela_engine::components::{AreaLight, DirectionalLight, PointLight, ShadowFilter, ShadowSettings, SpotLight};

/// Metres: a small bulb.
pub const PCSS_FALLBACK_SIZE: f32 = 0.05;
/// Degrees: the sun.
pub const PCSS_FALLBACK_DEGREES: f32 = 0.53;

/// Which kind of light an entity with shadows is (for the PCSS size fallback).
#[derive(Clone, Copy, Debug)]
pub enum Kind {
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

/// The lights of a scene that have shadows on, with their settings as the scene gave them.
#[derive(Clone, Debug)]
pub struct ShadowLights(pub Vec<(Entity, Kind, ShadowSettings)>);

impl ShadowLights {
    pub fn find(world: &mut World) -> ShadowLights {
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
        ShadowLights(out)
    }

    /// Gives every one of these lights the resolution and filter (where `Some`; the scene's
    /// otherwise), or turns their shadows off (`None`).
    pub fn apply(&self, world: &mut World, setting: Option<(Option<u32>, Option<ShadowFilter>)>) {
        for &(entity, kind, original) in &self.0 {
            apply_one(world, entity, kind, original, setting);
        }
    }
}

fn apply_one(
    world: &mut World,
    entity: Entity,
    kind: Kind,
    original: ShadowSettings,
    setting: Option<(Option<u32>, Option<ShadowFilter>)>,
) {
    fn switch<L: ShadowSwitch>(e: &mut EntityWorldMut, on: bool) {
        if let Some(mut l) = e.get_mut::<L>() {
            *l.switch() = on;
        }
    }
    let mut e = world.entity_mut(entity);
    let on = setting.is_some();
    switch::<PointLight>(&mut e, on);
    switch::<SpotLight>(&mut e, on);
    switch::<DirectionalLight>(&mut e, on);
    switch::<AreaLight>(&mut e, on);
    let Some((resolution, filter)) = setting else { return };
    let filter = match filter.unwrap_or(original.filter) {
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
    e.insert(ShadowSettings { resolution: resolution.unwrap_or(original.resolution), filter, ..original });
}
