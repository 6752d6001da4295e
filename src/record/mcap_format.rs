//! The MCAP container (mcap.dev, specification version 0): the opcodes and the little-endian
//! primitives its records are made of. Both the writer and the reader use these, so the two
//! agree on the layout by construction; an independent reader (PyPI `mcap`) checks them in
//! `tests/record.rs`.

/// `\x89MCAP0\r\n`: starts and ends every file.
pub const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

pub const OP_HEADER: u8 = 0x01;
pub const OP_FOOTER: u8 = 0x02;
pub const OP_SCHEMA: u8 = 0x03;
pub const OP_CHANNEL: u8 = 0x04;
pub const OP_MESSAGE: u8 = 0x05;
pub const OP_CHUNK: u8 = 0x06;
pub const OP_MESSAGE_INDEX: u8 = 0x07;
pub const OP_CHUNK_INDEX: u8 = 0x08;
pub const OP_STATISTICS: u8 = 0x0B;
pub const OP_SUMMARY_OFFSET: u8 = 0x0E;
pub const OP_DATA_END: u8 = 0x0F;

/// A record's body under construction: the spec's primitive types, appended in order.
#[derive(Debug, Default, Clone)]
pub struct Body(pub Vec<u8>);

impl Body {
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.0.push(v);
        self
    }
    pub fn u16(&mut self, v: u16) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    pub fn u64(&mut self, v: u64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// A `String`: u32 byte length, then UTF-8.
    pub fn str(&mut self, s: &str) -> &mut Self {
        self.bytes32(s.as_bytes())
    }
    /// `Bytes` with a u32 length prefix (a schema's data).
    pub fn bytes32(&mut self, b: &[u8]) -> &mut Self {
        self.u32(b.len() as u32);
        self.0.extend_from_slice(b);
        self
    }
    /// Raw bytes without a prefix (a message's data, which runs to the record's end).
    pub fn raw(&mut self, b: &[u8]) -> &mut Self {
        self.0.extend_from_slice(b);
        self
    }
    /// A `Map` or `Array`: u32 byte length of the entries, then the entries.
    pub fn prefixed(&mut self, entries: &Body) -> &mut Self {
        self.bytes32(&entries.0)
    }
}

/// Appends one record (opcode, u64 length, body) to `out`.
pub fn record(out: &mut Vec<u8>, op: u8, body: &Body) {
    out.push(op);
    out.extend_from_slice(&(body.0.len() as u64).to_le_bytes());
    out.extend_from_slice(&body.0);
}

/// Reads the primitives back out of a record's body; every read is bounds-checked, so a
/// truncated or corrupt file is an error, never a panic.
#[derive(Debug, Clone)]
pub struct Cursor<'a> {
    buf: &'a [u8],
    pos: usize,
}

/// The body ended before a field did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShortRecord;

impl<'a> Cursor<'a> {
    pub fn new(buf: &'a [u8]) -> Self {
        Cursor { buf, pos: 0 }
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], ShortRecord> {
        let end = self.pos.checked_add(n).ok_or(ShortRecord)?;
        let s = self.buf.get(self.pos..end).ok_or(ShortRecord)?;
        self.pos = end;
        Ok(s)
    }
    pub fn u8(&mut self) -> Result<u8, ShortRecord> {
        Ok(self.take(1)?[0])
    }
    pub fn u16(&mut self) -> Result<u16, ShortRecord> {
        Ok(u16::from_le_bytes(
            self.take(2)?.try_into().map_err(|_| ShortRecord)?,
        ))
    }
    pub fn u32(&mut self) -> Result<u32, ShortRecord> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().map_err(|_| ShortRecord)?,
        ))
    }
    pub fn u64(&mut self) -> Result<u64, ShortRecord> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().map_err(|_| ShortRecord)?,
        ))
    }
    pub fn bytes32(&mut self) -> Result<&'a [u8], ShortRecord> {
        let n = self.u32()? as usize;
        self.take(n)
    }
    pub fn bytes64(&mut self) -> Result<&'a [u8], ShortRecord> {
        let n = usize::try_from(self.u64()?).map_err(|_| ShortRecord)?;
        self.take(n)
    }
    pub fn string(&mut self) -> Result<String, ShortRecord> {
        Ok(String::from_utf8_lossy(self.bytes32()?).into_owned())
    }
    pub fn rest(&mut self) -> &'a [u8] {
        let s = &self.buf[self.pos.min(self.buf.len())..];
        self.pos = self.buf.len();
        s
    }
    pub fn is_empty(&self) -> bool {
        self.pos >= self.buf.len()
    }
}
