//! Writes an MCAP file with Foxglove's `mcap` crate: messages in zstd-compressed chunks with a
//! message index each, and the summary (schemas, channels, statistics, chunk indexes), so
//! Foxglove and the `mcap` tools open a recording without reading it all. Any `Write` will do
//! (the file is written front to back); what was written is counted here.

use std::collections::BTreeMap;
use std::io::Write;

use mcap::records::MessageHeader;
use mcap::write::NoSeek;
use mcap::{Compression, WriteOptions, Writer};

/// Uncompressed bytes a chunk collects before it is compressed and written.
const CHUNK_BYTES: u64 = 1 << 20;
/// zstd's fastest level: 6–7× on a match's JSON at hundreds of MB/s.
const ZSTD_LEVEL: u32 = 1;

/// What was written, per channel.
#[derive(
    Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema,
)]
pub struct McapStats {
    pub messages: u64,
    pub bytes: u64,
    pub chunks: u32,
    pub start_ns: u64,
    pub end_ns: u64,
    /// Message count per topic.
    pub per_topic: BTreeMap<String, u64>,
}

/// The bytes that went through to the output.
struct Counted<W> {
    inner: W,
    bytes: u64,
}

impl<W: Write> Write for Counted<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

pub struct McapWriter<W: Write> {
    out: Writer<NoSeek<Counted<W>>>,
    /// Per channel: its topic, the next sequence number, its messages.
    channels: BTreeMap<u16, (String, u32, u64)>,
    start_ns: Option<u64>,
    end_ns: u64,
}

fn io(e: mcap::McapError) -> std::io::Error {
    match e {
        mcap::McapError::Io(e) => e,
        e => std::io::Error::other(e),
    }
}

impl<W: Write> McapWriter<W> {
    /// Starts a file: magic and header (profile "": not a ROS bag).
    pub fn new(out: W) -> std::io::Result<Self> {
        let out = WriteOptions::new()
            .profile("")
            .library(concat!("dynpush ", env!("CARGO_PKG_VERSION")))
            .compression(Some(Compression::Zstd))
            .compression_level(ZSTD_LEVEL)
            // Inline, no zstd worker threads: a recorder shares its cores with motion loops.
            .compression_threads(0)
            .chunk_size(Some(CHUNK_BYTES))
            .disable_seeking(true)
            .create(NoSeek::new(Counted {
                inner: out,
                bytes: 0,
            }))
            .map_err(io)?;
        Ok(McapWriter {
            out,
            channels: BTreeMap::new(),
            start_ns: None,
            end_ns: 0,
        })
    }

    /// A schema (e.g. `jsonschema` text); returns its id.
    pub fn schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> std::io::Result<u16> {
        self.out.add_schema(name, encoding, data).map_err(io)
    }

    /// A channel on `topic` with messages in `encoding`; the same topic again is the same
    /// channel.
    pub fn channel(&mut self, topic: &str, schema_id: u16, encoding: &str) -> std::io::Result<u16> {
        let id = self
            .out
            .add_channel(schema_id, topic, encoding, &BTreeMap::new())
            .map_err(io)?;
        self.channels
            .entry(id)
            .or_insert_with(|| (topic.to_owned(), 0, 0));
        Ok(id)
    }

    /// One message on a declared channel; times in nanoseconds.
    pub fn message(
        &mut self,
        channel: u16,
        log_ns: u64,
        publish_ns: u64,
        data: &[u8],
    ) -> std::io::Result<()> {
        let Some((_, seq, count)) = self.channels.get_mut(&channel) else {
            return Err(std::io::Error::other(format!("no channel {channel}")));
        };
        let header = MessageHeader {
            channel_id: channel,
            sequence: *seq,
            log_time: log_ns,
            publish_time: publish_ns,
        };
        *seq = seq.wrapping_add(1);
        *count += 1;
        self.start_ns = Some(self.start_ns.map_or(log_ns, |s| s.min(log_ns)));
        self.end_ns = self.end_ns.max(log_ns);
        self.out.write_to_known_channel(&header, data).map_err(io)
    }

    /// Writes the summary and the footer; what was written.
    pub fn finish(mut self) -> std::io::Result<McapStats> {
        let summary = self.out.finish().map_err(io)?;
        let bytes = self.out.into_inner().into_inner().bytes;
        let mut per_topic = BTreeMap::new();
        for (topic, _, n) in self.channels.values() {
            *per_topic.entry(topic.clone()).or_insert(0) += n;
        }
        Ok(McapStats {
            messages: per_topic.values().sum(),
            bytes,
            chunks: summary.chunk_indexes.len() as u32,
            start_ns: self.start_ns.unwrap_or(0),
            end_ns: self.end_ns,
            per_topic,
        })
    }
}
