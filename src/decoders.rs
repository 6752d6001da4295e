//! Every decoder of input from outside the process, one entry point each, taking raw bytes the
//! way they arrive: the fuzz targets (`fuzz/`) call exactly these, and `tests/fuzz_corpus.rs`
//! replays the fuzzers' corpora through them on every CI run. An entry returns normally for any
//! input (an `Err` inside is the expected outcome for garbage); a panic is a bug.

use dynpush_proto::refbox::{Framer, Message, RefereeFrame};
use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::team::TeamShare;
use dynpush_proto::world::WorldSnapshot;
use dynpush_proto::{decode, Expect, Team};

/// A frame off any zenoh key, decoded as every wire type, with and without a receiver's
/// expectations (team, clock).
pub fn wire_frame(bytes: &[u8]) {
    let now = bytes
        .get(2..10)
        .and_then(|b| b.try_into().ok())
        .map_or(0, u64::from_le_bytes);
    for expect in [Expect::default(), Expect::team_at(Team::A, now)] {
        let _ = decode::<TeamShare>(bytes, expect);
        let _ = decode::<VisionFrame>(bytes, expect);
        let _ = decode::<OdometryFrame>(bytes, expect);
        let _ = decode::<RobotCommand>(bytes, expect);
        let _ = decode::<RefereeFrame>(bytes, expect);
        let _ = decode::<WorldSnapshot>(bytes, expect);
    }
}

/// A RefBox TCP stream (either direction): NUL-framed JSON, cut into reads at the positions the
/// input's first byte picks, each frame taken as a RefBox message.
pub fn refbox_stream(bytes: &[u8]) {
    let Some((&cut, rest)) = bytes.split_first() else {
        return;
    };
    let step = usize::from(cut).max(1);
    let mut framer = Framer::default();
    for chunk in rest.chunks(step) {
        for v in framer.push(chunk).into_iter().flatten() {
            let _ = serde_json::from_value::<Message>(v);
        }
    }
}

/// A scenario file: parsed, and when it is valid, resolved for a seed and its world built.
pub fn scenario_file(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    if let Ok(file) = crate::scenario::ScenarioFile::parse("fuzz.toml", text) {
        let scn = file.resolve(file.seed);
        let _ = crate::sim::build_world(&scn);
    }
}

/// A RefBox command script (`--script`).
pub fn refbox_script(bytes: &[u8]) {
    if let Ok(text) = std::str::from_utf8(bytes) {
        let _ = crate::refbox::parse_script(text);
    }
}

/// A team table (`--teams`, the official `msl_teams.json` format).
pub fn team_table(bytes: &[u8]) {
    if let Ok(text) = std::str::from_utf8(bytes) {
        if let Ok(t) = crate::refbox::TeamTable::parse(text, "fuzz.json") {
            let _ = t.lookup(std::net::IpAddr::from([127, 0, 0, 1]));
        }
    }
}

/// A decoder's entry point.
pub type Entry = fn(&[u8]);

/// Each entry by the name of its fuzz target and corpus folder.
pub const ENTRIES: [(&str, Entry); 5] = [
    ("wire_frame", wire_frame),
    ("refbox_stream", refbox_stream),
    ("scenario_file", scenario_file),
    ("refbox_script", refbox_script),
    ("team_table", team_table),
];
