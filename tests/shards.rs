//! A lab run split into shards and merged back is the one-machine run, byte for byte apart from
//! its timing fields; a killed run continues where it stopped; parts that do not belong together
//! are refused with what is wrong.

#[path = "common/bus.rs"]
mod bus;
mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{bin, scenario, without_timing};
use serde_json::Value;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dynpush-shards-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json_of(c: &mut Command) -> Value {
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "{:?}: {}",
        c,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

fn fails_with(c: &mut Command, what: &str) {
    let out = c.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{c:?}: {err}");
    assert!(err.contains(what), "{c:?}: `{what}` not in: {err}");
}

fn drill_args() -> Vec<String> {
    let s = scenario("push-two-obstacles.toml");
    [
        "eval",
        "--scenario",
        s.to_str().unwrap(),
        "--trials",
        "30",
        "--json",
    ]
    .map(String::from)
    .to_vec()
}

fn match_args() -> Vec<String> {
    let s = scenario("match-5v5.toml");
    [
        "eval",
        "--match",
        s.to_str().unwrap(),
        "--matches",
        "5",
        "--half-s",
        "6",
        "--planner-b",
        "nopush",
        "--json",
    ]
    .map(String::from)
    .to_vec()
}

fn merged(parts: &Path) -> Value {
    json_of(bin().args(["merge", "--json"]).arg(parts))
}

fn sharded(args: &[String], n: u64, parts: &Path) -> Value {
    for i in 0..n {
        json_of(
            bin()
                .args(args)
                .args(["--shard", &format!("{i}/{n}"), "--out"])
                .arg(parts),
        );
    }
    merged(parts)
}

#[test]
fn a_drill_in_1_3_or_7_shards_merges_into_the_whole_run() {
    let whole = without_timing(json_of(bin().args(drill_args())));
    assert_eq!(whole["trials"], 30);
    for n in [1, 3, 7] {
        let d = dir(&format!("drill{n}"));
        let m = without_timing(sharded(&drill_args(), n, &d));
        assert_eq!(m, whole, "{n} shards");
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn games_in_3_shards_merge_into_the_whole_run() {
    let whole = without_timing(json_of(bin().args(match_args())));
    assert_eq!(whole["matches"], 5);
    assert_eq!(whole["games"].as_array().unwrap().len(), 5);
    let d = dir("games");
    assert_eq!(without_timing(sharded(&match_args(), 3, &d)), whole);
    let _ = std::fs::remove_dir_all(&d);
}

/// Lines of `path` (0 while it does not exist).
fn lines(path: &Path) -> usize {
    std::fs::read(path).map_or(0, |b| b.iter().filter(|c| **c == b'\n').count())
}

#[test]
fn a_run_killed_mid_way_continues_where_it_stopped_and_gives_the_same_report() {
    let whole = without_timing(json_of(bin().args(drill_args())));
    let d = dir("kill");
    let part = d.join("part-0-of-1.jsonl");
    let mut child = bus::Kid {
        child: bin()
            .args(drill_args())
            .args(["--threads", "1", "--out"])
            .arg(&d)
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    };
    // The header and a few trials written: then the kill, whatever it interrupts.
    let until = Instant::now() + Duration::from_secs(120);
    while lines(&part) < 4 && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.child.kill();
    let _ = child.child.wait();
    let kept = lines(&part) - 1;
    assert!(
        (3..30).contains(&kept),
        "{kept} trials kept before the kill"
    );
    // A write the kill cut short: half a record at the end.
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&part)
        .unwrap();
    std::io::Write::write_all(&mut f, b"{\"trial\":{\"index\":29,\"se").unwrap();
    drop(f);
    let again = without_timing(json_of(bin().args(drill_args()).arg("--out").arg(&d)));
    assert_eq!(again, whole);
    assert_eq!(lines(&part), 31, "every trial once, the cut line gone");
    assert_eq!(without_timing(merged(&d)), whole);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn parts_that_do_not_make_one_run_are_refused_with_what_is_wrong() {
    let d = dir("refuse");
    let (a, b) = (d.join("a"), d.join("b"));
    sharded(&drill_args(), 3, &a);
    // Another planner: another run.
    json_of(
        bin()
            .args(drill_args())
            .args(["--planner", "report2014", "--shard", "1/3", "--out"])
            .arg(&b),
    );
    fails_with(
        bin()
            .arg("merge")
            .arg(a.join("part-0-of-3.jsonl"))
            .arg(b.join("part-1-of-3.jsonl")),
        "planner",
    );
    // A shard missing, and one given twice.
    fails_with(
        bin()
            .arg("merge")
            .arg(a.join("part-0-of-3.jsonl"))
            .arg(a.join("part-2-of-3.jsonl")),
        "10 of 30 missing: 10-19",
    );
    fails_with(
        bin().arg("merge").arg(&a).arg(a.join("part-1-of-3.jsonl")),
        "indices 10-19 appear more than once",
    );
    // A damaged record before the end, and a file that is no part at all.
    let p = a.join("part-1-of-3.jsonl");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut l: Vec<&str> = text.lines().collect();
    l[2] = "{\"trial\": garbage}";
    std::fs::write(&p, l.join("\n") + "\n").unwrap();
    fails_with(bin().arg("merge").arg(&p), "line 3");
    std::fs::write(d.join("x.jsonl"), "not a part\n").unwrap();
    fails_with(
        bin().arg("merge").arg(d.join("x.jsonl")),
        "not a dynpush part file",
    );
    // The same run into a directory holding another run's part of the same shard.
    fails_with(
        bin()
            .args(drill_args())
            .args(["--planner", "report2014", "--shard", "0/3", "--out"])
            .arg(&a),
        "another run",
    );
    let _ = std::fs::remove_dir_all(&d);
}

fn sweep_file(d: &Path) -> PathBuf {
    let p = d.join("tiny.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"tiny\"\nmatch = \"{}\"\ngames = 3\nhalf_s = 5\nplanner_b = \"nopush\"\nshards = 2\n\
             [[axis]]\nkey = \"robot.v_max_mps\"\nvalues = [1.6, 2.5]\n\
             [[axis]]\nkey = \"robot.a_max_mps2\"\nvalues = [2.0, 3.0]\n",
            scenario("match-5v5.toml").display()
        ),
    )
    .unwrap();
    p
}

#[test]
fn a_sweep_killed_mid_way_and_resumed_gives_the_uninterrupted_summary() {
    let d = dir("sweep");
    let s = sweep_file(&d);
    let tasks: u64 = String::from_utf8(
        bin()
            .arg("sweep")
            .arg(&s)
            .arg("--tasks")
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap()
    .trim()
    .parse()
    .unwrap();
    assert_eq!(tasks, 8, "4 cells × 2 shards");
    let plain = json_of(
        bin()
            .arg("sweep")
            .arg(&s)
            .arg("--json")
            .arg("--out")
            .arg(d.join("plain")),
    );
    assert_eq!(plain["cells"].as_array().unwrap().len(), 4);
    // Killed once its first cell's first game is written, then run again.
    let out = d.join("killed");
    let first = out.join("cell-000").join("part-0-of-2.jsonl");
    let mut child = bus::Kid {
        child: bin()
            .arg("sweep")
            .arg(&s)
            .args(["--threads", "1", "--out"])
            .arg(&out)
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    };
    let until = Instant::now() + Duration::from_secs(120);
    while lines(&first) < 2 && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.child.kill();
    let _ = child.child.wait();
    assert!(lines(&first) >= 2, "nothing written before the kill");
    let resumed = json_of(
        bin()
            .arg("sweep")
            .arg(&s)
            .arg("--json")
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(resumed, plain);
    // An engine's way: each task on its own, then merged.
    let engine = d.join("engine");
    for k in 0..tasks {
        json_of(
            bin()
                .arg("sweep")
                .arg(&s)
                .args(["--task", &k.to_string(), "--json", "--out"])
                .arg(&engine),
        );
    }
    let svg = d.join("map.svg");
    let m = json_of(
        bin()
            .arg("merge")
            .arg(&engine)
            .arg("--json")
            .arg("--plot")
            .arg(&svg),
    );
    assert_eq!(m, plain);
    let map = std::fs::read_to_string(&svg).unwrap();
    assert!(
        map.starts_with("<svg") && map.contains("robot v max (m/s)"),
        "{map}"
    );
    // A cell's parts missing: said so.
    std::fs::remove_dir_all(engine.join("cell-002")).unwrap();
    fails_with(bin().arg("merge").arg(&engine), "cells: 1 of 4 missing: 2");
    let _ = std::fs::remove_dir_all(&d);
}
