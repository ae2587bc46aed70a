//! The `shadow` pass's place in the plan. Shadow maps are not built yet (issue #4); until then
//! the plan says, per scene, why the pass does not run, and lights with `shadows: true` are drawn
//! unshadowed — reported, not hidden.

use bevy_ecs::world::World;
use candela_engine::frame::{FrameSet, PassInfo, SceneFeatures};
use candela_engine::{Engine, Plugin};

#[derive(Debug, Clone, Copy, Default)]
pub struct ShadowPlugin;

impl Plugin for ShadowPlugin {
    fn build(&self, engine: &mut Engine) {
        engine.declare_pass(PassInfo { name: "shadow", stage: FrameSet::Shadow, needed: shadow_decision });
    }
}

fn shadow_decision(world: &World) -> Result<(), String> {
    match world.resource::<SceneFeatures>().shadow_casting_lights {
        0 => Err("no light casts shadows".into()),
        n => Err(format!("shadow maps are not implemented yet: {n} light(s) with shadows: true are drawn unshadowed")),
    }
}
