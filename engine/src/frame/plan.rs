use bevy_ecs::resource::Resource;
use bevy_ecs::world::World;

use super::FrameSet;

/// A pass as the plan knows it: its name (as in reports), its stage, and the test of whether the
/// current scene needs it (`Err(reason)` to skip).
#[derive(Clone, Copy, Debug)]
pub struct PassInfo {
    pub name: &'static str,
    pub stage: FrameSet,
    pub needed: fn(&World) -> Result<(), String>,
}

/// Whether a pass runs this frame, and if not, why.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub enum PassDecision {
    Runs,
    Skipped(String),
}

/// Every registered pass in stage order with its decision for the coming frame. `candela info`
/// prints it; run conditions read it; skipped passes enter the report from it.
#[derive(Resource, Clone, Debug, Default)]
pub struct FramePlan {
    pub passes: Vec<(PassInfo, PassDecision)>,
}

impl FramePlan {
    pub fn runs(&self, name: &str) -> bool {
        self.decision(name) == Some(&PassDecision::Runs)
    }

    pub fn decision(&self, name: &str) -> Option<&PassDecision> {
        self.passes.iter().find(|(p, _)| p.name == name).map(|(_, d)| d)
    }

    /// Re-decides every pass for the world as it is now.
    pub(crate) fn refresh(&mut self, world: &World) {
        for (info, decision) in &mut self.passes {
            *decision = match (info.needed)(world) {
                Ok(()) => PassDecision::Runs,
                Err(reason) => PassDecision::Skipped(reason),
            };
        }
    }
}

impl std::fmt::Display for FramePlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (info, decision) in &self.passes {
            match decision {
                PassDecision::Runs => writeln!(f, "  {:<10} runs", info.name)?,
                PassDecision::Skipped(reason) => writeln!(f, "  {:<10} skipped: {reason}", info.name)?,
            }
        }
        Ok(())
    }
}
