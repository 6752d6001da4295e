//! Frames refused at the door, by reason, for the `status` queryable.

use std::collections::BTreeMap;

use dynpush_proto::DecodeError;

#[derive(Debug, Clone, Default)]
pub struct Rejects {
    by_kind: BTreeMap<&'static str, u64>,
}

impl Rejects {
    pub fn count(&mut self, e: &DecodeError) {
        *self.by_kind.entry(e.kind()).or_default() += 1;
    }

    /// For reasons outside the codec (e.g. a frame whose sender id does not match its key).
    pub fn count_kind(&mut self, kind: &'static str) {
        *self.by_kind.entry(kind).or_default() += 1;
    }

    pub fn total(&self) -> u64 {
        self.by_kind.values().sum()
    }

    pub fn by_kind(&self) -> &BTreeMap<&'static str, u64> {
        &self.by_kind
    }
}
