//! What writing and reading a recording costs: a lab trial's recording (ground truth, shares,
//! plans, traces, as a match records them) written again through `McapWriter` many times over,
//! then read back. Prints messages/s, MB/s and bytes a message, with the machine.
//! `cargo bench --bench record`.

use std::time::Instant;

use dynpush::record::{McapWriter, Recording};
use dynpush::scenario::ScenarioFile;

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("deploy/scenarios/push-five-obstacles.toml");
    let file = ScenarioFile::load(&path).unwrap();
    let mut one = std::io::Cursor::new(Vec::new());
    dynpush::lab::record_trial(
        &file,
        0,
        file.seed,
        &dynpush::sim::RunOptions::default(),
        &mut one,
    )
    .unwrap();
    let rec = Recording::parse(one.get_ref()).unwrap();
    let copies = 200u64;
    let span_ns = rec.messages.last().map_or(1, |m| m.log_ns + 1);
    let machine = dynpush::summary::MachineInfo::this();
    println!("machine: {} ({} cores)", machine.cpu, machine.cores);
    let mut best_write = f64::INFINITY;
    let mut out = Vec::new();
    for _ in 0..3 {
        out = Vec::new();
        let t = Instant::now();
        let mut w = McapWriter::new(std::io::Cursor::new(&mut out)).unwrap();
        let mut ids = std::collections::BTreeMap::new();
        for (id, c) in &rec.channels {
            let s = w.schema(&c.schema_name, "jsonschema", b"{}").unwrap();
            ids.insert(*id, w.channel(&c.topic, s, &c.encoding).unwrap());
        }
        for k in 0..copies {
            for m in &rec.messages {
                let t_ns = m.log_ns + k * span_ns;
                w.message(ids[&m.channel], t_ns, t_ns, &m.data).unwrap();
            }
        }
        w.finish().unwrap();
        best_write = best_write.min(t.elapsed().as_secs_f64());
    }
    let n = rec.messages.len() as u64 * copies;
    let raw: usize = rec.messages.iter().map(|m| m.data.len()).sum::<usize>() * copies as usize;
    println!(
        "write: {n} messages ({:.1} MB of JSON) in {:.3} s: {:.0} messages/s, {:.0} MB/s; \
         file {:.2} MB, {:.1} bytes a message ({:.1}x smaller than the JSON)",
        raw as f64 / 1e6,
        best_write,
        n as f64 / best_write,
        raw as f64 / 1e6 / best_write,
        out.len() as f64 / 1e6,
        out.len() as f64 / n as f64,
        raw as f64 / out.len() as f64
    );
    let mut best_read = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        let back = Recording::parse(&out).unwrap();
        assert_eq!(back.messages.len() as u64, n);
        best_read = best_read.min(t.elapsed().as_secs_f64());
    }
    println!(
        "read: {:.3} s, {:.0} messages/s",
        best_read,
        n as f64 / best_read
    );
}
