//! Which pass: a closed set, so a report, a plan lookup or a run condition cannot name a pass
//! that does not exist. The engine knows the passes by name and stage only; what they do is
//! `candela-systems`'. A new pass adds a variant here.

use super::FrameSet;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PassId {
    Simulate,
    Propagate,
    Prepare,
    Cull,
    Shadow,
    Raster,
    Trace,
    Post,
    Output,
}

impl PassId {
    pub const ALL: [PassId; 9] = [
        PassId::Simulate,
        PassId::Propagate,
        PassId::Prepare,
        PassId::Cull,
        PassId::Shadow,
        PassId::Raster,
        PassId::Trace,
        PassId::Post,
        PassId::Output,
    ];

    /// The passes that make a raster frame, and those that make a traced one (what `compare`
    /// and `sweep` time).
    pub const RASTER_FRAME: [PassId; 3] = [PassId::Shadow, PassId::Raster, PassId::Post];
    pub const TRACED_FRAME: [PassId; 2] = [PassId::Prepare, PassId::Trace];

    /// The name in reports, plans and `candela info`.
    pub const fn name(self) -> &'static str {
        match self {
            PassId::Simulate => "simulate",
            PassId::Propagate => "propagate",
            PassId::Prepare => "prepare",
            PassId::Cull => "cull",
            PassId::Shadow => "shadow",
            PassId::Raster => "raster",
            PassId::Trace => "trace",
            PassId::Post => "post",
            PassId::Output => "output",
        }
    }

    /// The stage the pass runs in.
    pub const fn stage(self) -> FrameSet {
        match self {
            PassId::Simulate => FrameSet::Simulate,
            PassId::Propagate => FrameSet::Propagate,
            PassId::Prepare => FrameSet::Prepare,
            PassId::Cull => FrameSet::Cull,
            PassId::Shadow => FrameSet::Shadow,
            PassId::Raster | PassId::Trace => FrameSet::Draw,
            PassId::Post => FrameSet::Post,
            PassId::Output => FrameSet::Output,
        }
    }

    pub fn from_name(name: &str) -> Option<PassId> {
        PassId::ALL.into_iter().find(|p| p.name() == name)
    }
}

impl std::fmt::Display for PassId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_are_listed_in_stage_order_and_named_uniquely() {
        let stages: Vec<usize> =
            PassId::ALL.iter().map(|p| FrameSet::ALL.iter().position(|s| *s == p.stage()).unwrap()).collect();
        assert!(stages.windows(2).all(|w| w[0] <= w[1]), "{stages:?}");
        for p in PassId::ALL {
            assert_eq!(PassId::from_name(p.name()), Some(p));
            assert_eq!(serde_json::to_string(&p).unwrap(), format!("\"{p}\""));
        }
    }
}
