use std::collections::BTreeMap;
use std::time::Instant;

use bevy_ecs::resource::Resource;

use super::PassId;
use crate::backend::BackendKind;

/// What one frame did: each pass that ran (wall time, work counts) or was skipped (reason), in
/// stage order. Serialises as `{"index":0,"passes":[{"name":"cull","ran":true,"ms":0.1,
/// "backend":"cpu","counts":{…}},{"name":"shadow","ran":false,"reason":"…"}]}`.
#[derive(Resource, Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct FrameReport {
    pub index: u64,
    pub passes: Vec<PassRecord>,
    /// Numerical trouble found and worked around (degenerate triangles, replaced normals,
    /// flattened entities), with counts; only kinds that occurred.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<NumericalWarning>,
    /// Set on the frame where a lost GPU device moved the run to the CPU: what happened.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fallback: Option<String>,
    /// GPU work that failed this frame (validation, device loss), naming the pass.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub errors: Vec<String>,
}

/// One kind of numerical trouble in a frame, how often, and the pass that met it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct NumericalWarning {
    pub pass: PassId,
    pub what: String,
    pub count: u64,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PassRecord {
    pub name: PassId,
    pub ran: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ms: Option<f64>,
    /// Where it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub backend: Option<BackendKind>,
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub counts: BTreeMap<String, u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// Parts of a pass that ran without them (a light with no caster in view, …).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub skipped_parts: Vec<SkippedPart>,
}

/// One part of a pass that did not run, and why.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SkippedPart {
    pub what: String,
    pub reason: String,
}

impl FrameReport {
    /// Records that `pass` ran; several systems of one pass add up.
    pub fn ran(&mut self, pass: PassId, ms: f64, counts: &[(&str, u64)]) {
        let record = self.running(pass);
        *record.ms.get_or_insert(0.0) += ms;
        for &(key, value) in counts {
            *record.counts.entry(key.into()).or_insert(0) += value;
        }
    }

    /// Records `count` occurrences of numerical trouble `what` (nothing when 0).
    pub fn warn(&mut self, pass: PassId, what: &str, count: u64) {
        if count > 0 {
            self.warnings.push(NumericalWarning { pass, what: what.into(), count });
        }
    }

    /// Records that `pass`'s GPU work failed this frame (said once on stderr too).
    pub fn failed(&mut self, pass: PassId, error: &str) {
        eprintln!("candela: {error}");
        self.errors.push(format!("{pass}: {error}"));
    }

    /// Records that a part of running pass `pass` was skipped.
    pub fn skip_part(&mut self, pass: PassId, what: &str, reason: &str) {
        self.running(pass).skipped_parts.push(SkippedPart { what: what.into(), reason: reason.into() });
    }

    fn running(&mut self, pass: PassId) -> &mut PassRecord {
        if let Some(i) = self.passes.iter().position(|p| p.name == pass) {
            return &mut self.passes[i];
        }
        self.passes.push(PassRecord {
            name: pass,
            ran: true,
            backend: None,
            ms: Some(0.0),
            counts: BTreeMap::new(),
            reason: None,
            skipped_parts: Vec::new(),
        });
        self.passes.last_mut().expect("just pushed")
    }

    pub(crate) fn skipped(&mut self, pass: PassId, reason: &str) {
        self.passes.push(PassRecord {
            name: pass,
            ran: false,
            backend: None,
            ms: None,
            counts: BTreeMap::new(),
            reason: Some(reason.into()),
            skipped_parts: Vec::new(),
        });
    }

    pub fn pass(&self, pass: PassId) -> Option<&PassRecord> {
        self.passes.iter().find(|p| p.name == pass)
    }

    /// Milliseconds `passes` took together (those that ran).
    pub fn ms_of(&self, passes: &[PassId]) -> f64 {
        passes.iter().filter_map(|&p| self.pass(p).and_then(|r| r.ms)).sum()
    }
}

/// Wall-clock timer for a pass.
#[derive(Debug)]
pub struct PassTimer(Instant);

impl PassTimer {
    pub fn start() -> PassTimer {
        PassTimer(Instant::now())
    }

    pub fn ms(&self) -> f64 {
        self.0.elapsed().as_secs_f64() * 1e3
    }
}
