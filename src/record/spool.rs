//! The recorder's spool: messages as they came off the bus (key, time, raw payload), appended
//! to a file while the match runs and turned into the MCAP file after. Converting ~15 000
//! messages a second to JSON during a match took a third of a core from two that ten robots
//! need; appending raw bytes takes almost nothing.

use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

pub struct SpoolWriter {
    path: PathBuf,
    out: BufWriter<std::fs::File>,
    pub messages: u64,
}

impl SpoolWriter {
    pub fn create(path: &Path) -> std::io::Result<Self> {
        Ok(SpoolWriter {
            path: path.to_owned(),
            out: BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?),
            messages: 0,
        })
    }

    pub fn push(&mut self, key: &str, log_ns: u64, bytes: &[u8]) -> std::io::Result<()> {
        let k = key.as_bytes();
        let klen = u16::try_from(k.len()).map_err(|_| std::io::Error::other("key too long"))?;
        let blen =
            u32::try_from(bytes.len()).map_err(|_| std::io::Error::other("payload too big"))?;
        self.out.write_all(&klen.to_le_bytes())?;
        self.out.write_all(k)?;
        self.out.write_all(&log_ns.to_le_bytes())?;
        self.out.write_all(&blen.to_le_bytes())?;
        self.out.write_all(bytes)?;
        self.messages += 1;
        Ok(())
    }

    /// Flushes and hands the spool over for reading.
    pub fn finish(mut self) -> std::io::Result<SpoolReader> {
        self.out.flush()?;
        drop(self.out);
        Ok(SpoolReader {
            input: BufReader::with_capacity(1 << 20, std::fs::File::open(&self.path)?),
            path: self.path,
        })
    }
}

/// Reads a spool back in the order it was written; deletes its file when dropped.
pub struct SpoolReader {
    path: PathBuf,
    input: BufReader<std::fs::File>,
}

impl SpoolReader {
    /// The next message, `None` at the end (a record cut short, as by a crash, ends it too).
    pub fn next_message(&mut self) -> Option<(String, u64, Vec<u8>)> {
        let mut n2 = [0u8; 2];
        self.input.read_exact(&mut n2).ok()?;
        let mut key = vec![0u8; u16::from_le_bytes(n2) as usize];
        self.input.read_exact(&mut key).ok()?;
        let mut t = [0u8; 8];
        self.input.read_exact(&mut t).ok()?;
        let mut n4 = [0u8; 4];
        self.input.read_exact(&mut n4).ok()?;
        let mut bytes = vec![0u8; u32::from_le_bytes(n4) as usize];
        self.input.read_exact(&mut bytes).ok()?;
        Some((
            String::from_utf8_lossy(&key).into_owned(),
            u64::from_le_bytes(t),
            bytes,
        ))
    }
}

impl Drop for SpoolReader {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_is_spooled_comes_back_in_order_and_the_file_goes() {
        let path = std::env::temp_dir().join(format!("dynpush-spool-{}", std::process::id()));
        let mut w = SpoolWriter::create(&path).unwrap();
        for i in 0..1000u64 {
            w.push(
                &format!("dynpush/k{}", i % 7),
                i,
                &vec![i as u8; (i % 50) as usize],
            )
            .unwrap();
        }
        let mut r = w.finish().unwrap();
        for i in 0..1000u64 {
            let (k, t, b) = r.next_message().unwrap();
            assert_eq!(
                (k, t, b.len()),
                (format!("dynpush/k{}", i % 7), i, (i % 50) as usize)
            );
        }
        assert!(r.next_message().is_none());
        drop(r);
        assert!(!path.exists());
    }
}
