//! Writes an MCAP file: messages in zstd-compressed chunks with a message index each, and a
//! summary (schemas, channels, statistics, chunk indexes) so Foxglove and the `mcap` tools open
//! a recording without reading it all. Offsets are counted here, so any `Write` will do.

use std::collections::BTreeMap;
use std::io::Write;

use super::mcap_format::*;

/// Uncompressed bytes a chunk collects before it is compressed and written.
const CHUNK_BYTES: usize = 1 << 20;
const ZSTD_LEVEL: i32 = 1;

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

struct Channel {
    topic: String,
    schema_id: u16,
    encoding: String,
    seq: u32,
    count: u64,
}

#[derive(Default)]
struct OpenChunk {
    records: Vec<u8>,
    start_ns: u64,
    end_ns: u64,
    /// Per channel: (log time, offset in `records`).
    index: BTreeMap<u16, Vec<(u64, u64)>>,
}

pub struct McapWriter<W: Write> {
    out: W,
    pos: u64,
    schemas: Vec<(String, String, Vec<u8>)>,
    channels: Vec<Channel>,
    chunk: OpenChunk,
    chunk_indexes: Vec<Body>,
    chunks: u32,
    messages: u64,
    start_ns: Option<u64>,
    end_ns: u64,
}

impl<W: Write> McapWriter<W> {
    /// Starts a file: magic and header (profile "": not a ROS bag).
    pub fn new(out: W) -> std::io::Result<Self> {
        let mut w = McapWriter {
            out,
            pos: 0,
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk: OpenChunk::default(),
            chunk_indexes: Vec::new(),
            chunks: 0,
            messages: 0,
            start_ns: None,
            end_ns: 0,
        };
        w.put(MAGIC)?;
        let mut b = Body::default();
        b.str("")
            .str(concat!("dynpush ", env!("CARGO_PKG_VERSION")));
        w.put_record(OP_HEADER, &b)?;
        Ok(w)
    }

    fn put(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.out.write_all(bytes)?;
        self.pos += bytes.len() as u64;
        Ok(())
    }

    fn put_record(&mut self, op: u8, body: &Body) -> std::io::Result<()> {
        let mut rec = Vec::with_capacity(body.0.len() + 9);
        record(&mut rec, op, body);
        self.put(&rec)
    }

    fn schema_body(id: u16, (name, encoding, data): &(String, String, Vec<u8>)) -> Body {
        let mut b = Body::default();
        b.u16(id).str(name).str(encoding).bytes32(data);
        b
    }

    fn channel_body(id: u16, c: &Channel) -> Body {
        let mut b = Body::default();
        b.u16(id)
            .u16(c.schema_id)
            .str(&c.topic)
            .str(&c.encoding)
            .prefixed(&Body::default());
        b
    }

    /// Declares a schema (ids from 1; 0 means "no schema" in MCAP) and writes it at once, ahead
    /// of the chunk that will hold its messages.
    pub fn schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> std::io::Result<u16> {
        if let Some(i) = self.schemas.iter().position(|s| s.0 == name) {
            return Ok(i as u16 + 1);
        }
        self.schemas
            .push((name.to_owned(), encoding.to_owned(), data.to_vec()));
        let id = self.schemas.len() as u16;
        let b = Self::schema_body(id, &self.schemas[id as usize - 1]);
        self.put_record(OP_SCHEMA, &b)?;
        Ok(id)
    }

    /// Declares a channel (one per key expression) and writes it at once.
    pub fn channel(&mut self, topic: &str, schema_id: u16, encoding: &str) -> std::io::Result<u16> {
        if let Some(i) = self.channels.iter().position(|c| c.topic == topic) {
            return Ok(i as u16);
        }
        let id = self.channels.len() as u16;
        self.channels.push(Channel {
            topic: topic.to_owned(),
            schema_id,
            encoding: encoding.to_owned(),
            seq: 0,
            count: 0,
        });
        let b = Self::channel_body(id, &self.channels[id as usize]);
        self.put_record(OP_CHANNEL, &b)?;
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
        let c = &mut self.channels[channel as usize];
        let mut b = Body::default();
        b.u16(channel)
            .u32(c.seq)
            .u64(log_ns)
            .u64(publish_ns)
            .raw(data);
        c.seq = c.seq.wrapping_add(1);
        c.count += 1;
        let ch = &mut self.chunk;
        if ch.records.is_empty() {
            ch.start_ns = log_ns;
            ch.end_ns = log_ns;
        }
        ch.start_ns = ch.start_ns.min(log_ns);
        ch.end_ns = ch.end_ns.max(log_ns);
        ch.index
            .entry(channel)
            .or_default()
            .push((log_ns, ch.records.len() as u64));
        record(&mut ch.records, OP_MESSAGE, &b);
        self.messages += 1;
        self.start_ns = Some(self.start_ns.map_or(log_ns, |s| s.min(log_ns)));
        self.end_ns = self.end_ns.max(log_ns);
        if self.chunk.records.len() >= CHUNK_BYTES {
            self.flush_chunk()?;
        }
        Ok(())
    }

    /// Compresses the open chunk, writes it and its message indexes, and keeps its index for
    /// the summary.
    fn flush_chunk(&mut self) -> std::io::Result<()> {
        let chunk = std::mem::take(&mut self.chunk);
        if chunk.records.is_empty() {
            return Ok(());
        }
        // zstd at level 1: on a match's JSON 7× smaller (LZ4: 3×) and as fast.
        let compressed = zstd::bulk::compress(&chunk.records, ZSTD_LEVEL)?;
        let mut b = Body::default();
        b.u64(chunk.start_ns)
            .u64(chunk.end_ns)
            .u64(chunk.records.len() as u64)
            .u32(crc32fast::hash(&chunk.records))
            .str("zstd")
            .u64(compressed.len() as u64)
            .raw(&compressed);
        let chunk_start = self.pos;
        self.put_record(OP_CHUNK, &b)?;
        let chunk_length = self.pos - chunk_start;
        let index_start = self.pos;
        let mut offsets = Body::default();
        for (channel, entries) in &chunk.index {
            offsets.u16(*channel).u64(self.pos);
            let mut pairs = Body::default();
            for (t, off) in entries {
                pairs.u64(*t).u64(*off);
            }
            let mut mi = Body::default();
            mi.u16(*channel).prefixed(&pairs);
            self.put_record(OP_MESSAGE_INDEX, &mi)?;
        }
        let mut ci = Body::default();
        ci.u64(chunk.start_ns)
            .u64(chunk.end_ns)
            .u64(chunk_start)
            .u64(chunk_length)
            .prefixed(&offsets)
            .u64(self.pos - index_start)
            .str("zstd")
            .u64(compressed.len() as u64)
            .u64(chunk.records.len() as u64);
        self.chunk_indexes.push(ci);
        self.chunks += 1;
        Ok(())
    }

    /// Ends the data section and writes the summary, its offsets, the footer and the closing
    /// magic. The file is complete only after this.
    pub fn finish(mut self) -> std::io::Result<McapStats> {
        self.flush_chunk()?;
        let mut de = Body::default();
        de.u32(0);
        self.put_record(OP_DATA_END, &de)?;
        let summary_start = self.pos;
        let mut groups: Vec<(u8, u64, u64)> = Vec::new();

        let start = self.pos;
        for i in 0..self.schemas.len() {
            let b = Self::schema_body(i as u16 + 1, &self.schemas[i]);
            self.put_record(OP_SCHEMA, &b)?;
        }
        groups.push((OP_SCHEMA, start, self.pos - start));

        let start = self.pos;
        for i in 0..self.channels.len() {
            let b = Self::channel_body(i as u16, &self.channels[i]);
            self.put_record(OP_CHANNEL, &b)?;
        }
        groups.push((OP_CHANNEL, start, self.pos - start));

        let start = self.pos;
        let mut counts = Body::default();
        for (i, c) in self.channels.iter().enumerate() {
            counts.u16(i as u16).u64(c.count);
        }
        let mut st = Body::default();
        st.u64(self.messages)
            .u16(self.schemas.len() as u16)
            .u32(self.channels.len() as u32)
            .u32(0)
            .u32(0)
            .u32(self.chunk_indexes.len() as u32)
            .u64(self.start_ns.unwrap_or(0))
            .u64(self.end_ns)
            .prefixed(&counts);
        self.put_record(OP_STATISTICS, &st)?;
        groups.push((OP_STATISTICS, start, self.pos - start));

        let start = self.pos;
        for ci in std::mem::take(&mut self.chunk_indexes) {
            self.put_record(OP_CHUNK_INDEX, &ci)?;
        }
        groups.push((OP_CHUNK_INDEX, start, self.pos - start));

        let summary_offset_start = self.pos;
        for (op, s, len) in groups.into_iter().filter(|g| g.2 > 0) {
            let mut so = Body::default();
            so.u8(op).u64(s).u64(len);
            self.put_record(OP_SUMMARY_OFFSET, &so)?;
        }
        let mut f = Body::default();
        f.u64(summary_start).u64(summary_offset_start).u32(0);
        self.put_record(OP_FOOTER, &f)?;
        self.put(MAGIC)?;
        self.out.flush()?;
        Ok(McapStats {
            messages: self.messages,
            bytes: self.pos,
            chunks: self.chunks,
            start_ns: self.start_ns.unwrap_or(0),
            end_ns: self.end_ns,
            per_topic: self
                .channels
                .iter()
                .map(|c| (c.topic.clone(), c.count))
                .collect(),
        })
    }
}
