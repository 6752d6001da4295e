//! Reads an MCAP file front to back (chunks decompressed, summary skipped): what `dynpush
//! replay` needs. Anything malformed is a `McapError` naming the byte offset, never a panic.

use std::collections::BTreeMap;
use std::io::Read;

use super::mcap_format::*;

#[derive(Debug, thiserror::Error)]
pub enum McapError {
    #[error("not an MCAP file (no magic at the start)")]
    NotMcap,
    #[error("truncated or corrupt record at byte {0}")]
    Corrupt(u64),
    #[error("chunk at byte {at}: {why}")]
    BadChunk { at: u64, why: String },
    #[error("message on undeclared channel {channel} at byte {at}")]
    UnknownChannel { channel: u16, at: u64 },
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
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(McapError::NotMcap);
        }
        let mut rec = Recording::default();
        let mut schemas: BTreeMap<u16, String> = BTreeMap::new();
        rec.records(
            &bytes[MAGIC.len()..],
            MAGIC.len() as u64,
            &mut schemas,
            true,
        )?;
        Ok(rec)
    }

    /// The records of `buf` (the data section, or a chunk's records when `!top`); `base` is
    /// the offset of `buf` in the file, for errors.
    fn records(
        &mut self,
        buf: &[u8],
        base: u64,
        schemas: &mut BTreeMap<u16, String>,
        top: bool,
    ) -> Result<(), McapError> {
        let mut c = Cursor::new(buf);
        while !c.is_empty() {
            let at = base + (buf.len() - c.clone().rest().len()) as u64;
            let bad = |_| McapError::Corrupt(at);
            let op = c.u8().map_err(bad)?;
            let body = c.bytes64().map_err(bad)?;
            let mut b = Cursor::new(body);
            match op {
                OP_SCHEMA => {
                    let id = b.u16().map_err(bad)?;
                    let name = b.string().map_err(bad)?;
                    schemas.insert(id, name);
                }
                OP_CHANNEL => {
                    let id = b.u16().map_err(bad)?;
                    let schema = b.u16().map_err(bad)?;
                    let topic = b.string().map_err(bad)?;
                    let encoding = b.string().map_err(bad)?;
                    self.channels.entry(id).or_insert(ChannelInfo {
                        topic,
                        encoding,
                        schema_name: schemas.get(&schema).cloned().unwrap_or_default(),
                    });
                }
                OP_MESSAGE => {
                    let channel = b.u16().map_err(bad)?;
                    let _seq = b.u32().map_err(bad)?;
                    let log_ns = b.u64().map_err(bad)?;
                    let publish_ns = b.u64().map_err(bad)?;
                    if !self.channels.contains_key(&channel) {
                        return Err(McapError::UnknownChannel { channel, at });
                    }
                    self.messages.push(Message {
                        channel,
                        log_ns,
                        publish_ns,
                        data: b.rest().to_vec(),
                    });
                }
                OP_CHUNK if top => {
                    let records =
                        Self::unchunk(&mut b).map_err(|why| McapError::BadChunk { at, why })?;
                    self.records(&records, at, schemas, false)?;
                }
                // The summary repeats what the data section declared; the footer ends it.
                OP_DATA_END | OP_FOOTER if top => return Ok(()),
                _ => {}
            }
        }
        Ok(())
    }

    fn unchunk(b: &mut Cursor<'_>) -> Result<Vec<u8>, String> {
        let short = |_| "truncated".to_string();
        let _start = b.u64().map_err(short)?;
        let _end = b.u64().map_err(short)?;
        let size = b.u64().map_err(short)?;
        let crc = b.u32().map_err(short)?;
        let compression = b.string().map_err(short)?;
        let data = b.bytes64().map_err(short)?;
        let out = match compression.as_str() {
            "" => data.to_vec(),
            "zstd" => zstd::bulk::decompress(data, size.min(1 << 30) as usize)
                .map_err(|e| format!("zstd: {e}"))?,
            other => {
                return Err(format!(
                    "compression `{other}` not supported (zstd or none)"
                ))
            }
        };
        if out.len() as u64 != size {
            return Err(format!(
                "{} bytes uncompressed, header says {size}",
                out.len()
            ));
        }
        if crc != 0 && crc32fast::hash(&out) != crc {
            return Err("CRC mismatch".into());
        }
        Ok(out)
    }
}
