//! The frame: the `FrameSet` stages every frame runs in order, what the scene calls for
//! (`SceneFeatures`), which passes run and why (`FramePlan`), what each did (`FrameReport`), and
//! the `Engine` that owns the World and the Schedule.

mod engine;
mod features;
mod mode;
mod pass_id;
mod plan;
mod report;

use bevy_ecs::resource::Resource;
use bevy_ecs::schedule::SystemSet;

pub use engine::{Engine, Plugin};
pub use features::SceneFeatures;
pub use mode::{BvhBuild, RenderMode, TraceOptions};
pub use pass_id::PassId;
pub use plan::{FramePlan, PassDecision, PassInfo};
pub use report::{FrameReport, NumericalWarning, PassRecord, PassTimer, SkippedPart};

/// The stages of a frame. Each doc says what holds after the stage.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FrameSet {
    /// Animations advanced by a fixed time step.
    Simulate,
    /// `GlobalTransform` and world AABBs are current.
    Propagate,
    /// Mesh/texture data uploaded or BVHs (re)built, only for what changed.
    Prepare,
    /// Each camera (and each shadow-casting light) has its visible set.
    Cull,
    /// Each shadow-casting light that sees a caster has its shadow map.
    Shadow,
    /// Raster frames drawn; traced samples added to films.
    Draw,
    /// Anti-aliasing resolved, films ready.
    Post,
    /// Images written, comparisons computed, the frame report complete.
    Output,
}

impl FrameSet {
    pub const ALL: [FrameSet; 8] = [
        FrameSet::Simulate,
        FrameSet::Propagate,
        FrameSet::Prepare,
        FrameSet::Cull,
        FrameSet::Shadow,
        FrameSet::Draw,
        FrameSet::Post,
        FrameSet::Output,
    ];
}

/// Simulated time: frame `frame` shows the scene at t = frame × time_step.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SimulationClock {
    pub frame: u64,
}

/// The seed of every counter-based random stream, keyed by (seed, pixel, sample, dimension).
/// The raster pass draws no random numbers; stochastic passes (the tracer) do.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Seed(pub u64);
