//! Bus messages into an MCAP file: each key its own channel, each kind its own JSON schema,
//! each payload as JSON (`catalogue`). A payload that does not decode is not written but counted
//! by kind, like every receiver's rejects.

use std::collections::BTreeMap;
use std::io::Write;

use serde::Serialize;

use super::catalogue::Kind;
use super::mcap_writer::{McapStats, McapWriter};

#[derive(Debug, Clone, Default, Serialize)]
pub struct RecordSummary {
    #[serde(flatten)]
    pub mcap: McapStats,
    /// Payloads not written, by reason (`unknown_key`, or the decoder's kind).
    pub rejected: BTreeMap<String, u64>,
    /// Messages that never reached the recorder, by key: gaps in the senders' sequence numbers
    /// (zenoh drops rather than stalls a sender when a subscriber falls behind).
    pub missed: BTreeMap<String, u64>,
}

pub struct Recorder<W: Write> {
    out: McapWriter<W>,
    schemas: BTreeMap<Kind, u16>,
    channels: BTreeMap<String, u16>,
    rejected: BTreeMap<String, u64>,
    last_seq: BTreeMap<String, u32>,
    missed: BTreeMap<String, u64>,
}

impl<W: Write> Recorder<W> {
    pub fn new(out: W) -> std::io::Result<Self> {
        Ok(Recorder {
            out: McapWriter::new(out)?,
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            rejected: BTreeMap::new(),
            last_seq: BTreeMap::new(),
            missed: BTreeMap::new(),
        })
    }

    /// One message heard on `key` at `log_ns`. Only a write error is an error.
    pub fn record(&mut self, key: &str, log_ns: u64, bytes: &[u8]) -> std::io::Result<()> {
        let Some(kind) = Kind::of_key(key) else {
            *self.rejected.entry("unknown_key".into()).or_default() += 1;
            return Ok(());
        };
        let c = match kind.to_json_bytes(bytes) {
            Ok(c) => c,
            Err(e) => {
                *self.rejected.entry(e.kind().into()).or_default() += 1;
                return Ok(());
            }
        };
        // The sender's stamp: the envelope's, or a JSON status's own time.
        let publish_ns = c.stamp_us.map_or(log_ns, |us| us * 1000);
        if let Some(seq) = c.seq {
            // A sender that restarted (or a daemon's final `u32::MAX` halt) begins again.
            if let Some(last) = self.last_seq.insert(key.to_owned(), seq) {
                let gap = seq.wrapping_sub(last).wrapping_sub(1);
                if seq != u32::MAX && seq > last && gap > 0 {
                    *self.missed.entry(key.to_owned()).or_default() += u64::from(gap);
                }
            }
        }
        let channel = match self.channels.get(key) {
            Some(c) => *c,
            None => {
                let schema = match self.schemas.get(&kind) {
                    Some(s) => *s,
                    None => {
                        let s = self.out.schema(
                            kind.schema_name(),
                            "jsonschema",
                            kind.json_schema().as_bytes(),
                        )?;
                        self.schemas.insert(kind, s);
                        s
                    }
                };
                let c = self.out.channel(key, schema, "json")?;
                self.channels.insert(key.to_owned(), c);
                c
            }
        };
        self.out.message(channel, log_ns, publish_ns, &c.json)
    }

    pub fn finish(self) -> std::io::Result<RecordSummary> {
        Ok(RecordSummary {
            mcap: self.out.finish()?,
            rejected: self.rejected,
            missed: self.missed,
        })
    }
}
