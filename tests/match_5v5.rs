//! A whole 5v5 game as processes (issue 12): the sim, the RefBox emulator refereeing a whole
//! game, two base stations, ten robot daemons, each team on its own multicast group, inside a
//! private network namespace.

mod common;

use common::{bin, in_private_netns, pid_alive};
use serde_json::Value;

#[test]
fn a_5v5_game_as_processes_runs_both_halves_to_its_end() {
    if !in_private_netns("a_5v5_game_as_processes_runs_both_halves_to_its_end") {
        return;
    }
    let out = bin()
        .args([
            "match",
            "--format",
            "5v5",
            "--half-s",
            "12",
            "--port",
            "0",
            "--json",
            "--planner-b",
            "nopush",
        ])
        .output()
        .expect("run dynpush match --format 5v5");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    assert_eq!(v["format"], "5v5", "{v}");
    assert_eq!(v["teams"]["B"], "nopush", "{v}");
    let cmds: Vec<String> = serde_json::from_value(v["referee"]["commands"].clone()).unwrap();
    let flow: Vec<&str> = cmds
        .iter()
        .map(String::as_str)
        .filter(|c| ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"].contains(c))
        .collect();
    assert_eq!(
        flow,
        ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"],
        "{cmds:?}"
    );
    assert_eq!(v["referee"]["phase"], "EndGame", "{v}");
    // The emulator counts what it refused by kind: nothing.
    let refused = v["referee"]["rejected"]
        .as_object()
        .expect("the refbox's counts");
    assert!(
        refused.values().all(|n| n.as_u64() == Some(0)),
        "{refused:?}"
    );
    let score = v["score"].as_array().expect("a final score");
    assert_eq!(score.len(), 2, "{v}");
    let goals: u64 = cmds.iter().filter(|c| c.starts_with("GOAL")).count() as u64;
    assert_eq!(
        score.iter().map(|g| g.as_u64().unwrap()).sum::<u64>(),
        goals,
        "{cmds:?}"
    );
    assert_eq!(v["sim"]["rejected"].as_u64(), Some(0), "{v}");
    let robots = v["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 10);
    for r in robots {
        // Every motion loop ran the whole game (its rate and lateness belong to the benchmark).
        assert!(r["motion"]["ticks"].as_u64().unwrap() > 20_000, "{r}");
        assert!(r["bus"]["received"].as_u64().unwrap() > 100, "{r}");
        assert_eq!(r["bus"]["rejected"].as_u64(), Some(0), "{r}");
        assert_eq!(r["role"], "team", "{r}");
    }
    for c in v["children"].as_array().unwrap() {
        let pid = c["pid"].as_u64().unwrap() as u32;
        assert!(!pid_alive(pid), "child {c} still there");
        assert_eq!(c["exit"].as_i64(), Some(0), "child {c}");
    }
}
