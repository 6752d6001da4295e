//! A whole 5v5 game as processes (issue 12): the sim, the RefBox emulator refereeing a whole
//! game, two base stations, ten robot daemons, each team on its own multicast group, inside a
//! private network namespace.

mod common;

use common::{bin, game_flow, goals_for, goals_given, in_private_netns, pid_alive};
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
            "--sample-s",
            "2",
        ])
        .output()
        .expect("run dynpush match --format 5v5");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    common::assert_conforms_to(&v, "match-summary");
    assert_eq!(v["format"], "5v5", "{v}");
    assert_eq!(v["teams"]["B"], "nopush", "{v}");
    let cmds: Vec<String> = serde_json::from_value(v["referee"]["commands"].clone()).unwrap();
    let flow = game_flow(&cmds);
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
    // Each team's score is its GOAL commands, and the world saw every goal the referee gave.
    let score: [u64; 2] = serde_json::from_value(v["score"].clone()).expect("a final score");
    assert_eq!(
        score,
        [goals_for(&cmds, "A"), goals_for(&cmds, "B")],
        "{cmds:?}"
    );
    assert!(v["goals"].as_u64().unwrap() >= goals_given(&cmds), "{v}");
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
    // What the team channel said of the roles (each base station), and the ball (the sim).
    for team in ["A", "B"] {
        let roles = &v["role_agreement"][team];
        assert!(roles["play_s"].as_f64().unwrap() > 5.0, "{team}: {roles}");
        let conflict_s = roles["double_ball_player_s"].as_f64().unwrap()
            + roles["no_ball_player_s"].as_f64().unwrap();
        assert!(
            conflict_s < 0.25 * roles["play_s"].as_f64().unwrap(),
            "{team}: {roles}"
        );
        assert!(v["ball"][team]["possession_share"].is_f64(), "{v}");
    }
    for r in robots {
        let roles = r["roles"].as_object().expect("roles held");
        let share: f64 = roles.values().filter_map(Value::as_f64).sum();
        assert!((share - 1.0).abs() < 1e-6, "{r}");
        if r["name"].as_str().unwrap().ends_with('1') {
            // Robot 1 keeps goal from its first assignment on ("-" before it is localised).
            let keeper = roles.get("keeper").and_then(Value::as_f64).unwrap_or(0.0);
            assert!(keeper > 0.98, "{r}");
            assert!(roles.keys().all(|k| k == "keeper" || k == "-"), "{r}");
        }
    }
    // Every child's memory and open files were sampled while it ran (every 2 s here; the
    // growth over a long match is deploy/soak.sh's).
    let children = v["children"].as_array().unwrap();
    let resources = v["resources"].as_array().expect("resources sampled");
    for c in children {
        let name = c["name"].as_str().unwrap();
        let r = resources
            .iter()
            .find(|r| r["name"] == name)
            .unwrap_or_else(|| panic!("{name} was never sampled: {resources:?}"));
        let samples = r["samples"].as_array().unwrap();
        assert!(samples.len() >= 5, "{name}: {r}");
        assert!(
            samples
                .iter()
                .all(|s| s["rss_kib"].as_u64() > Some(0) && s["fds"].as_u64() > Some(2)),
            "{name}: {r}"
        );
    }
    // And where the CPU went: each robot's motion thread ran every tick, so it was put on a
    // core about once a millisecond, and its time there is seen (the kernel's schedstat).
    if std::path::Path::new("/proc/self/schedstat").exists() {
        for r in v["robots"].as_array().unwrap() {
            let name = r["name"].as_str().unwrap();
            let res = resources.iter().find(|c| c["name"] == name).unwrap();
            let motion = res["threads"]
                .as_array()
                .and_then(|t| t.iter().find(|g| g["group"] == "motion"))
                .unwrap_or_else(|| panic!("{name}: no motion thread in {res}"));
            let ticks = r["motion"]["ticks"].as_f64().unwrap();
            assert!(motion["cpu_s"].as_f64() > Some(0.0), "{name}: {motion}");
            assert!(
                motion["slices"].as_f64().unwrap() >= 0.5 * ticks,
                "{name}: {motion} for {ticks} ticks"
            );
        }
    } else {
        println!("not checked: this kernel keeps no scheduler statistics");
    }
    for c in children {
        let pid = c["pid"].as_u64().unwrap() as u32;
        assert!(!pid_alive(pid), "child {c} still there");
        assert_eq!(c["exit"].as_i64(), Some(0), "child {c}");
    }
}
