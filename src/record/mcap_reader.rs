//! Reads an MCAP file front to back with Foxglove's `mcap` crate (chunks decompressed): what
//! `dynpush replay` needs. Anything malformed is a `McapError`, never a panic.

use std::collections::BTreeMap;
use std::io::Read;

#[derive(Debug, thiserror::Error)]
pub enum McapError {
    #[error("not an MCAP file (no magic at the start)")]
    NotMcap,
    #[error("truncated or corrupt recording: {0}")]
    Corrupt(String),
    #[error(transparent)]
    Io(#[from] std::io::Error),
}

#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    pub topic: String,
    pub encoding: String,
    pub schema_name: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub channel: u16,
    pub log_ns: u64,
    pub publish_ns: u64,
    pub data: Vec<u8>,
}

/// A whole recording in memory, messages in file order.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    pub channels: BTreeMap<u16, ChannelInfo>,
    pub messages: Vec<Message>,
}

impl Recording {
    pub fn topic(&self, m: &Message) -> &str {
        self.channels
            .get(&m.channel)
            .map(|c| c.topic.as_str())
            .unwrap_or("")
    }

    pub fn read(mut r: impl Read) -> Result<Recording, McapError> {
        let mut bytes = Vec::new();
        r.read_to_end(&mut bytes)?;
        Self::parse(&bytes)
    }

    pub fn open(path: &std::path::Path) -> Result<Recording, McapError> {
        Self::read(std::fs::File::open(path)?)
    }

    pub fn parse(bytes: &[u8]) -> Result<Recording, McapError> {
        if !bytes.starts_with(mcap::MAGIC) {
            return Err(McapError::NotMcap);
        }
        let stream =
            mcap::MessageStream::new(bytes).map_err(|e| McapError::Corrupt(e.to_string()))?;
        let mut rec = Recording::default();
        for m in stream {
            let m = m.map_err(|e| McapError::Corrupt(e.to_string()))?;
            let c = &m.channel;
            rec.channels.entry(c.id).or_insert_with(|| ChannelInfo {
                topic: c.topic.clone(),
                encoding: c.message_encoding.clone(),
                schema_name: c.schema.as_ref().map_or(String::new(), |s| s.name.clone()),
            });
            rec.messages.push(Message {
                channel: c.id,
                log_ns: m.log_time,
                publish_ns: m.publish_time,
                data: m.data.into_owned(),
            });
        }
        Ok(rec)
    }
}
