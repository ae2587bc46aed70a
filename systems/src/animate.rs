//! The `simulate` pass: animations (spins, keyframes) advanced to the frame's time,
//! t = frame × time_step.

use bevy_ecs::prelude::*;
use candela_engine::components::{Keyframes, Spin, Transform};
use candela_engine::frame::{FrameReport, PassId, PassInfo, PassTimer, SceneFeatures, SimulationClock};
use candela_engine::scene::SceneSettings;
use candela_engine::{Engine, Plugin};

#[derive(Debug, Clone, Copy, Default)]
pub struct AnimatePlugin;

impl Plugin for AnimatePlugin {
    fn build(&self, engine: &mut Engine) {
        engine.add_pass(PassInfo::cpu(PassId::Simulate, simulate_needed), advance_animations);
    }
}

fn simulate_needed(world: &World) -> Result<(), String> {
    if world.resource::<SceneFeatures>().animated == 0 { Err("nothing is animated".into()) } else { Ok(()) }
}

fn advance_animations(
    clock: Res<SimulationClock>,
    settings: Res<SceneSettings>,
    mut spinning: Query<(&Spin, &mut Transform), Without<Keyframes>>,
    mut keyframed: Query<(&Keyframes, &mut Transform)>,
    mut report: ResMut<FrameReport>,
) {
    let timer = PassTimer::start();
    // f64 so that late frames keep their sub-millisecond time exactly.
    let seconds = (clock.frame as f64 * settings.time_step as f64) as f32;
    let mut animated = 0;
    for (spin, mut transform) in &mut spinning {
        transform.rotation = spin.rotation_at(seconds);
        animated += 1;
    }
    for (keys, mut transform) in &mut keyframed {
        let placed = keys.at(seconds);
        // Written only when it moves, so change detection sees still entities as still.
        if *transform != placed {
            *transform = placed;
        }
        animated += 1;
    }
    report.ran(PassId::Simulate, timer.ms(), &[("animated", animated)]);
}
