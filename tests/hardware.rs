//! The robot's hardware interface (docs/src/architecture/hardware.md) from outside Rust: the
//! Python reference codec holds to the golden frames, and a two-robot drill scores with one
//! robot's vision, odometry and commands all passing through the Python reference driver
//! (`deploy/drivers/python/driver.py`), the daemon started with `--hardware driver`.

mod common;

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

#[path = "common/bus.rs"]
mod bus;

use bus::{send_signal, Kid};
use common::{bin, free_port, in_private_netns, python_with, scenario};
use serde_json::Value;

fn drivers() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("deploy/drivers/python")
}

#[test]
fn the_python_codec_reads_and_writes_the_golden_frames() {
    let Some(py) = python_with("json") else {
        return;
    };
    let out = Command::new(py)
        .arg(drivers().join("test_wire.py"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("Ran 2 tests"), "{text}");
}

/// A child's stdout, line by line, on a channel.
fn lines_of(child: &mut std::process::Child) -> mpsc::Receiver<String> {
    let out = child.stdout.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    rx
}

/// The first line of `rx` that `f` accepts, within `secs`.
fn line_where(rx: &mpsc::Receiver<String>, secs: u64, f: impl Fn(&str) -> bool) -> String {
    let until = std::time::Instant::now() + Duration::from_secs(secs);
    loop {
        let left = until.saturating_duration_since(std::time::Instant::now());
        match rx.recv_timeout(left) {
            Ok(l) if f(&l) => return l,
            Ok(_) => {}
            Err(e) => panic!("no such line within {secs} s: {e}"),
        }
    }
}

#[test]
fn a_drill_with_one_robot_driven_through_the_python_driver_scores() {
    if !in_private_netns("a_drill_with_one_robot_driven_through_the_python_driver_scores") {
        return;
    }
    let Some(py) = python_with("zenoh") else {
        return;
    };
    let port = free_port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let scn = scenario("push-no-obstacles.toml");
    // The drill ends by itself a second after the push is decided, at 40 s of play at most.
    let mut sim = Kid {
        child: bin()
            .args([
                "sim",
                "--json",
                "--duration",
                "40",
                "--end-when-decided",
                "1",
            ])
            .arg("--scenario")
            .arg(&scn)
            .args(["--listen", &endpoint])
            .stdout(Stdio::piped())
            .spawn()
            .unwrap(),
    };
    let sim_out = lines_of(&mut sim.child);
    line_where(&sim_out, 30, |l| l.contains("ready"));
    // The pusher's hardware first, so its daemon finds frames as soon as it subscribes.
    let mut driver = Kid {
        child: Command::new(&py)
            .arg(drivers().join("driver.py"))
            .args(["--team", "A", "--id", "2", "--connect", &endpoint, "--json"])
            .arg("--zenoh")
            .arg(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("deploy/zenoh/loopback.json5"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    };
    let driver_err = driver.child.stderr.take().unwrap();
    let (ready_tx, ready_rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(driver_err).lines().map_while(Result::ok) {
            let _ = ready_tx.send(line);
        }
    });
    line_where(&ready_rx, 30, |l| l.contains("ready"));
    let robot = |id: &str, extra: &[&str]| Kid {
        child: bin()
            .args(["robot", "--team", "A", "--id", id, "--scenario"])
            .arg(&scn)
            .args(["--connect", &endpoint])
            .args(extra)
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    };
    let _passer = robot("1", &[]);
    let pusher_port = free_port();
    let pusher_listen = format!("tcp/127.0.0.1:{pusher_port}");
    let _pusher = robot("2", &["--hardware", "driver", "--listen", &pusher_listen]);

    let summary = line_where(&sim_out, 90, |l| l.starts_with('{'));
    let summary: Value = serde_json::from_str(&summary).unwrap();
    // The sim has ended, so the pusher's hardware fell silent: it must stand in its safe state
    // (no speed, handler off), and say so in its status.
    let probe = bus::Probe::connect(pusher_port);
    let status = probe.wait_for("dynpush/team/A/2/status", Duration::from_secs(10), |v| {
        v["brain"]["sensors"]["safe_state"] == true
    });
    assert_eq!(
        status["last_cmd"],
        serde_json::json!([0.0, 0.0, 0.0]),
        "{status}"
    );
    assert!(
        status["brain"]["sensors"]["odometry_silences"].as_u64() >= Some(1),
        "{status}"
    );
    send_signal(driver.pid(), "-TERM");
    let driven = lines_of(&mut driver.child);
    let report: Value = serde_json::from_str(&line_where(&driven, 10, |l| l.starts_with('{')))
        .expect("the driver's report");
    println!(
        "sim: goals {} pushes {}",
        summary["goals"], summary["push_successes"]
    );
    println!("driver: {report}");
    assert_eq!(summary["goals"], 1, "{summary}");
    assert_eq!(summary["push_successes"], 1, "{summary}");
    // Every stream of the pusher's went through Python, and Python refused nothing.
    for (stream, at_least) in [("vision", 100), ("odom", 500), ("cmd", 1000)] {
        let s = &report[stream];
        assert!(s["relayed"].as_u64() > Some(at_least), "{stream}: {report}");
        assert_eq!(s["rejected"], serde_json::json!({}), "{stream}: {report}");
    }
    let _ = driver.child.wait();
}
