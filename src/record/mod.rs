//! Recordings (issue 13): every bus message in an MCAP file, one channel per key expression,
//! JSON with a JSON schema so Foxglove and the `mcap` tools read it; and the per-tick trace a
//! robot's brain consumed, so `dynpush replay --rerun` can feed a fresh brain the same inputs.

pub mod catalogue;
pub mod mcap_reader;
pub mod mcap_writer;
pub mod recorder;
pub mod rerun;
pub mod spool;
pub mod trace;

pub use mcap_reader::{McapError, Recording};
pub use mcap_writer::{McapStats, McapWriter};
pub use recorder::{RecordSummary, Recorder};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_the_writer_writes_the_reader_reads_back_across_chunks() {
        let mut buf = Vec::new();
        let mut w = McapWriter::new(&mut buf).unwrap();
        let s = w
            .schema("T", "jsonschema", br#"{"type":"object"}"#)
            .unwrap();
        let a = w.channel("dynpush/a", s, "json").unwrap();
        let b = w.channel("dynpush/b", s, "json").unwrap();
        assert_eq!(w.channel("dynpush/a", s, "json").unwrap(), a);
        // Enough bytes for several chunks.
        let payload = vec![b'x'; 5000];
        for i in 0..1000u64 {
            w.message(if i % 3 == 0 { b } else { a }, i * 1000, i, &payload)
                .unwrap();
        }
        let stats = w.finish().unwrap();
        assert_eq!(stats.messages, 1000);
        assert!(stats.chunks >= 4, "{stats:?}");
        assert_eq!(stats.per_topic["dynpush/b"], 334);
        assert_eq!(stats.bytes, buf.len() as u64);
        let rec = Recording::parse(&buf).unwrap();
        assert_eq!(rec.messages.len(), 1000);
        assert_eq!(rec.topic(&rec.messages[3]), "dynpush/b");
        assert_eq!(rec.messages[999].log_ns, 999_000);
        assert_eq!(rec.messages[5].data, payload);
        // Ends with the magic; anything cut short is an error, not a panic.
        assert!(buf.ends_with(mcap::MAGIC));
        for cut in [9, buf.len() / 2] {
            assert!(Recording::parse(&buf[..cut]).is_err(), "cut at {cut}");
        }
        assert!(matches!(
            Recording::parse(b"garbage!"),
            Err(McapError::NotMcap)
        ));
    }
}
