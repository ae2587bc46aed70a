use std::collections::BTreeMap;
use std::time::Instant;

use bevy_ecs::resource::Resource;

/// What one frame did: each pass that ran (wall time, work counts) or was skipped (reason), in
/// stage order. Serialises as `{"index":0,"passes":[{"name":"cull","ran":true,"ms":0.1,
/// "counts":{…}},{"name":"shadow","ran":false,"reason":"…"}]}`.
#[derive(Resource, Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct FrameReport {
    pub index: u64,
    pub passes: Vec<PassRecord>,
}

#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PassRecord {
    pub name: String,
    pub ran: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ms: Option<f64>,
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
    /// Records that `name` ran; several systems of one pass add up.
    pub fn ran(&mut self, name: &str, ms: f64, counts: &[(&str, u64)]) {
        let record = self.running(name);
        *record.ms.get_or_insert(0.0) += ms;
        for &(key, value) in counts {
            *record.counts.entry(key.into()).or_insert(0) += value;
        }
    }

    /// Records that a part of running pass `name` was skipped.
    pub fn skip_part(&mut self, name: &str, what: &str, reason: &str) {
        self.running(name).skipped_parts.push(SkippedPart { what: what.into(), reason: reason.into() });
    }

    fn running(&mut self, name: &str) -> &mut PassRecord {
        if let Some(i) = self.passes.iter().position(|p| p.name == name) {
            return &mut self.passes[i];
        }
        self.passes.push(PassRecord {
            name: name.into(),
            ran: true,
            ms: Some(0.0),
            counts: BTreeMap::new(),
            reason: None,
            skipped_parts: Vec::new(),
        });
        self.passes.last_mut().expect("just pushed")
    }

    pub(crate) fn skipped(&mut self, name: &str, reason: &str) {
        self.passes.push(PassRecord {
            name: name.into(),
            ran: false,
            ms: None,
            counts: BTreeMap::new(),
            reason: Some(reason.into()),
            skipped_parts: Vec::new(),
        });
    }

    pub fn pass(&self, name: &str) -> Option<&PassRecord> {
        self.passes.iter().find(|p| p.name == name)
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
