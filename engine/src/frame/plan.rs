use bevy_ecs::resource::Resource;
use bevy_ecs::world::World;

use super::PassId;
use crate::backend::{Backend, BackendKind};

/// A pass as the plan knows it: which pass (its name and stage), the backends it has an
/// implementation on, and the test of whether the current scene needs it (`Err(reason)` to skip).
#[derive(Clone, Copy, Debug)]
pub struct PassInfo {
    pub id: PassId,
    /// In order of preference when the frame's backend is not among them (non-empty).
    pub backends: &'static [BackendKind],
    pub needed: fn(&World) -> Result<(), String>,
}

impl PassInfo {
    /// A pass with its CPU implementation only.
    pub const fn cpu(id: PassId, needed: fn(&World) -> Result<(), String>) -> PassInfo {
        PassInfo { id, backends: &[BackendKind::Cpu], needed }
    }

    /// A pass with CPU and wgpu implementations.
    pub const fn cpu_and_wgpu(id: PassId, needed: fn(&World) -> Result<(), String>) -> PassInfo {
        PassInfo { id, backends: &[BackendKind::Cpu, BackendKind::Wgpu], needed }
    }

    /// The backend that runs this pass when the frame's backend is `preferred`.
    pub fn backend_for(&self, preferred: BackendKind) -> BackendKind {
        if self.backends.contains(&preferred) { preferred } else { self.backends[0] }
    }
}

/// Whether a pass runs this frame (and on which backend), and if not, why.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub enum PassDecision {
    Runs(BackendKind),
    Skipped(String),
}

/// Every registered pass in stage order with its decision for the coming frame. `candela info`
/// prints it; run conditions read it; skipped passes enter the report from it.
#[derive(Resource, Clone, Debug, Default)]
pub struct FramePlan {
    pub passes: Vec<(PassInfo, PassDecision)>,
}

impl FramePlan {
    pub fn runs(&self, id: PassId) -> bool {
        matches!(self.decision(id), Some(PassDecision::Runs(_)))
    }

    pub fn decision(&self, id: PassId) -> Option<&PassDecision> {
        self.passes.iter().find(|(p, _)| p.id == id).map(|(_, d)| d)
    }

    /// The backend that runs `id` this frame, if it runs.
    pub fn backend(&self, id: PassId) -> Option<BackendKind> {
        match self.decision(id)? {
            PassDecision::Runs(backend) => Some(*backend),
            PassDecision::Skipped(_) => None,
        }
    }

    /// Re-decides every pass for the world as it is now.
    pub(crate) fn refresh(&mut self, world: &World) {
        let preferred = world.get_resource::<Backend>().map_or(BackendKind::Cpu, Backend::kind);
        for (info, decision) in &mut self.passes {
            *decision = match (info.needed)(world) {
                Ok(()) => PassDecision::Runs(info.backend_for(preferred)),
                Err(reason) => PassDecision::Skipped(reason),
            };
        }
    }
}

impl std::fmt::Display for FramePlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (info, decision) in &self.passes {
            match decision {
                PassDecision::Runs(backend) => writeln!(f, "  {:<10} runs on {backend}", info.id.name())?,
                PassDecision::Skipped(reason) => writeln!(f, "  {:<10} skipped: {reason}", info.id.name())?,
            }
        }
        Ok(())
    }
}
