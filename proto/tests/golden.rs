//! The hardware interface's golden frames (docs/src/architecture/hardware.md): the bytes in
//! `tests/golden/*.bin` are what a robot's drivers, in any language, send and receive. The Rust
//! codec must produce them from the values in `frames.json` and read them back to the same
//! values; the Python reference codec (`deploy/drivers/python/`) is held to the same files.
//!
//! `DYNPUSH_BLESS=1 cargo test -p dynpush-proto --test golden` writes the files anew, which is
//! a change of the interface: it comes with a bump of `PROTOCOL_VERSION`.

use std::path::{Path, PathBuf};

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::{decode, encode, Envelope, Expect, PROTOCOL_VERSION};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

fn cases() -> Vec<Value> {
    let text = std::fs::read_to_string(golden_dir().join("frames.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The case's value as an envelope of `T`, its bytes by the Rust codec, and the golden file's.
fn check<T>(case: &Value) -> usize
where
    T: Serialize + DeserializeOwned + dynpush_proto::Plausible + PartialEq + std::fmt::Debug,
{
    let mut env_json = case["envelope"].clone();
    env_json["body"] = case["body"].clone();
    let env: Envelope<T> = serde_json::from_value(env_json).unwrap();
    assert_eq!(env.version, PROTOCOL_VERSION, "{case}");
    let bytes = encode(&env);
    let file = golden_dir().join(case["file"].as_str().unwrap());
    if std::env::var_os("DYNPUSH_BLESS").is_some() {
        std::fs::write(&file, &bytes).unwrap();
    }
    let golden = std::fs::read(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert_eq!(
        bytes,
        golden,
        "{}: the Rust codec no longer writes the golden bytes",
        file.display()
    );
    let back = decode::<T>(&golden, Expect::default()).unwrap();
    assert_eq!(back, env, "{}", file.display());
    golden.len()
}

#[test]
fn every_golden_frame_is_what_the_rust_codec_writes_and_reads() {
    let cases = cases();
    let mut sizes = Vec::new();
    for case in &cases {
        let len = match case["kind"].as_str().unwrap() {
            "vision" => check::<VisionFrame>(case),
            "odometry" => check::<OdometryFrame>(case),
            "command" => check::<RobotCommand>(case),
            other => panic!("unknown kind {other}"),
        };
        sizes.push((case["file"].as_str().unwrap().to_string(), len));
    }
    // The documented sizes: envelope 19 B; vision 8 + 1 (+24) + 1 (+16) + 8 + 24 per obstacle;
    // odometry 8 + 3 × 8 + 1; command 4 × 8 + 1.
    let expect = [
        ("vision-seen.bin", 19 + 8 + 25 + 17 + 8 + 48),
        ("vision-blind.bin", 19 + 8 + 1 + 1 + 8),
        ("odometry.bin", 19 + 33),
        ("command.bin", 19 + 33),
        ("command-halt.bin", 19 + 33),
    ];
    for (file, len) in expect {
        assert!(
            sizes.iter().any(|(f, l)| f == file && *l == len),
            "{file}: {sizes:?}"
        );
    }
}

/// A golden frame cut short, lengthened or of another version is refused by kind, as every
/// receiver refuses it.
#[test]
fn a_damaged_golden_frame_is_refused_by_kind() {
    let good = std::fs::read(golden_dir().join("vision-seen.bin")).unwrap();
    let kind = |bytes: &[u8]| {
        decode::<VisionFrame>(bytes, Expect::default())
            .unwrap_err()
            .kind()
    };
    assert_eq!(kind(&good[..good.len() - 1]), "malformed");
    assert_eq!(kind(&good[..1]), "truncated");
    let mut longer = good.clone();
    longer.push(0);
    assert_eq!(kind(&longer), "trailing_bytes");
    let mut other = good.clone();
    other[0] = other[0].wrapping_add(1);
    assert_eq!(kind(&other), "wrong_version");
}
