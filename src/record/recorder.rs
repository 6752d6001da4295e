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
}

pub struct Recorder<W: Write> {
    out: McapWriter<W>,
    schemas: BTreeMap<Kind, u16>,
    channels: BTreeMap<String, u16>,
    rejected: BTreeMap<String, u64>,
}

impl<W: Write> Recorder<W> {
    pub fn new(out: W) -> std::io::Result<Self> {
        Ok(Recorder {
            out: McapWriter::new(out)?,
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            rejected: BTreeMap::new(),
        })
    }

    /// One message heard on `key` at `log_ns`. Only a write error is an error.
    pub fn record(&mut self, key: &str, log_ns: u64, bytes: &[u8]) -> std::io::Result<()> {
        let Some(kind) = Kind::of_key(key) else {
            *self.rejected.entry("unknown_key".into()).or_default() += 1;
            return Ok(());
        };
        let json = match kind.to_json(bytes) {
            Ok(j) => j,
            Err(e) => {
                *self.rejected.entry(e.kind().into()).or_default() += 1;
                return Ok(());
            }
        };
        // The sender's stamp: the envelope's, or a JSON status's own time.
        let publish_ns = json
            .get("stamp_us")
            .or_else(|| json.get("t_us"))
            .and_then(serde_json::Value::as_u64)
            .map_or(log_ns, |us| us * 1000);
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
        let data = serde_json::to_vec(&json).map_err(std::io::Error::other)?;
        self.out.message(channel, log_ns, publish_ns, &data)
    }

    pub fn finish(self) -> std::io::Result<RecordSummary> {
        Ok(RecordSummary {
            mcap: self.out.finish()?,
            rejected: self.rejected,
        })
    }
}
