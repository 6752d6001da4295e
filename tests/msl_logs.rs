//! The official MSL RefBox's logs of a real game (RoboCup 2016, Tech United vs Water,
//! `data/msl-refbox/`), read by `dynpush stats` as they are, and what is not such a log refused
//! with its line.

mod common;

use std::path::PathBuf;

use common::bin;

fn real_game() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/msl-refbox/robocup2016-20160703_155014.zip")
}

fn stats_json(path: &std::path::Path) -> serde_json::Value {
    common::stdout_json(bin().args(["stats", "--json"]).arg(path))
}

/// Both teams' goals in a statistics' flow.
fn goals_of(stats: &serde_json::Value) -> i64 {
    stats["flow"]["goals"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_i64().unwrap())
        .sum()
}

#[test]
fn the_real_game_is_read_with_its_oddities_counted() {
    let s = stats_json(&real_game());
    let flow = &s["flow"];
    // One goal each in normal time (`a MAGENTA Goal+`, `A CYAN Goal+`), then extra time and
    // penalties.
    assert_eq!(flow["goals"], serde_json::json!([1, 1]), "{flow}");
    let in_play = flow["in_play_s"].as_f64().unwrap();
    assert!(in_play > 200.0 && in_play < 260.0, "{in_play}");
    assert!(flow["shootout_s"].as_f64().unwrap() > 10.0);
    assert!(flow["restarts"]["throwin"][1].as_u64().unwrap() >= 6);
    let teams = s["teams"].as_array().unwrap();
    assert_eq!(teams.len(), 2);
    let (tue, water) = (&teams[0], &teams[1]);
    assert_eq!(tue["frames"], 21_863);
    assert_eq!(water["frames"], 33_770);
    for kind in ["target_pose_with_a_space", "dummy_ball", "time_went_back"] {
        assert!(
            tue["oddities"][kind].as_u64().unwrap_or(0) > 0,
            "TUE {kind}: {tue}"
        );
    }
    for kind in [
        "velocities_all_zero",
        "null_in_obstacle",
        "several_balls_a_frame",
    ] {
        assert!(
            water["oddities"][kind].as_u64().unwrap_or(0) > 0,
            "Water {kind}"
        );
    }
    // Tech United reports velocities; its robots move at MSL speeds with the ball in play.
    let v = &tue["speed_reported_mps"];
    assert!(v["samples"].as_u64().unwrap() > 1000);
    let p90 = v["p90"].as_f64().unwrap();
    assert!(p90 > 0.5 && p90 < 3.0, "{v}");
    let from_poses = tue["speed_from_poses_mps"]["p99"].as_f64().unwrap();
    assert!(from_poses > 1.0 && from_poses < 6.0, "{tue}");
    // Water's reported velocities are all zero: only its poses say how it moved.
    assert_eq!(water["speed_reported_mps"]["max"], 0.0);
    assert!(water["speed_from_poses_mps"]["p90"].as_f64().unwrap() > 0.1);
}

#[test]
fn files_beside_the_event_log_are_read_and_what_is_not_a_log_exits_2_with_its_line() {
    let dir = std::env::temp_dir().join(format!("dynpush-msl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let events = dir.join("20260101_120000.msl");
    std::fs::write(
        &events,
        "New BaseStation @ 10.0.0.2\n\
         1767268800000,00:00(00:00),1st Half,s,START\n\
         1767268810000,00:10(00:10),1st Half - STOP,S,STOP\n\
         1767268811000,00:11(00:10),1st Half - STOP,A,CYAN Goal+\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("20260101_120000.A.msl"),
        r#"[{"teamName": "T", "timestamp": 1767268801000, "worldstate": {"robots": [{"id": 1, "pose": [0, 0, 0], "velocity": [1, 0, 0]}]}},
            {"teamName": "T", "timestamp": 1767268801100, "worldstate": {"robots": [{"id": 1, "pose": [0.1, 0, 0], "velocity": [1, 0, 0]}]}}]"#,
    )
    .unwrap();
    let s = stats_json(&events);
    assert_eq!(s["flow"]["goals"], serde_json::json!([1, 0]));
    assert_eq!(
        s["teams"].as_array().unwrap().len(),
        1,
        "no .B.msl: one team"
    );
    assert!(
        (s["teams"][0]["speed_from_poses_mps"]["p50"]
            .as_f64()
            .unwrap()
            - 1.0)
            .abs()
            < 1e-9
    );

    let junk = dir.join("junk.msl");
    std::fs::write(&junk, "a grocery list\n".repeat(300)).unwrap();
    let out = bin().arg("stats").arg(&junk).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("line 201") && err.contains("not an MSL RefBox event log"),
        "{err}"
    );

    // A worldstate log that is not one: the event log is fine, the team's file is not.
    std::fs::write(dir.join("20260101_120000.A.msl"), "\n{\"teamName\": 3}\n").unwrap();
    let out = bin().arg("stats").arg(&events).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("line 2") && err.contains("worldstate"),
        "{err}"
    );
    let out = bin()
        .arg("stats")
        .arg(dir.join("missing.zip"))
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "a file that is not there is not bad input"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A lab report of whole games goes through the same statistics as a real game's logs: its
/// games' commands laid end to end, as the RefBox would have logged them.
#[test]
fn a_lab_report_s_games_give_the_same_statistics() {
    let dir = std::env::temp_dir().join(format!("dynpush-stats-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let report = dir.join("eval.json");
    let eval = common::stdout_json(
        bin()
            .args([
                "eval",
                "--json",
                "--matches",
                "2",
                "--half-s",
                "30",
                "--profile",
                "falcons-2022",
                "--match",
            ])
            .arg(common::scenario("match-5v5.toml")),
    );
    std::fs::write(&report, eval.to_string()).unwrap();
    let s = stats_json(&report);
    let games = eval["games"].as_array().unwrap();
    let running: f64 = games.iter().map(|g| g["running_s"].as_f64().unwrap()).sum();
    let in_play = s["flow"]["in_play_s"].as_f64().unwrap();
    assert!(
        (in_play - running).abs() < 0.01 * running,
        "{in_play} vs {running}"
    );
    let goals: u64 = games
        .iter()
        .flat_map(|g| g["score"].as_array().unwrap())
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(goals_of(&s), goals as i64, "{s}");
    let restarts = [
        "KICKOFF", "FREEKICK", "GOALKICK", "THROWIN", "CORNER", "PENALTY",
    ];
    let given = games
        .iter()
        .flat_map(|g| g["commands"].as_array().unwrap())
        .filter(|c| restarts.contains(&c["command"].as_str().unwrap()))
        .count() as u64;
    let counted: u64 = s["flow"]["restarts"]
        .as_object()
        .unwrap()
        .iter()
        .filter(|(k, _)| *k != "dropped_ball")
        .flat_map(|(_, v)| v.as_array().unwrap().iter().map(|n| n.as_u64().unwrap()))
        .sum();
    assert_eq!(counted, given, "{s}");
    // No worldstate logs, but each setup's motion summed over its games (setup 1 is team A
    // in game 0 and team B in game 1), as a worldstate log's would be counted.
    let teams = s["teams"].as_array().unwrap();
    assert_eq!(teams.len(), 2, "{s}");
    for (k, t) in teams.iter().enumerate() {
        assert_eq!(t["team_name"], "dynpush@falcons-2022", "{t}");
        let samples = |g: &serde_json::Value, team: usize| {
            g["motion"][team]["speed_from_poses_mps"]["counts"]
                .as_object()
                .unwrap()
                .values()
                .map(|n| n.as_u64().unwrap())
                .sum::<u64>()
        };
        let summed = samples(&games[0], k) + samples(&games[1], 1 - k);
        let v = &t["speed_from_poses_mps"];
        assert_eq!(v["samples"].as_u64().unwrap(), summed, "{t}");
        assert!(summed > 100, "{t}");
        // The Falcons' robots top out at 1.8 m/s (the world's own at 2.5): what their base
        // station reports of them stays near their profile's figure.
        let p99 = v["p99"].as_f64().unwrap();
        assert!(p99 > 1.0 && p99 < 2.2, "{t}");
    }
    // Not a report: exit 2 with a clear error.
    std::fs::write(dir.join("other.json"), "{\"trials\": 3}").unwrap();
    let out = bin()
        .arg("stats")
        .arg(dir.join("other.json"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("eval --match"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A recorded refereed drill (processes, its own network namespace): the referee's commands and
/// the worldstates its base station sent give the game's flow and its robots' speeds, as a real
/// game's logs do.
#[test]
fn a_recorded_game_gives_the_same_statistics() {
    if !common::in_private_netns("a_recorded_game_gives_the_same_statistics") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dynpush-stats-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("drill.mcap");
    let summary = common::stdout_json(
        bin()
            .args(["match", "--port", "0", "--json", "--record"])
            .arg(&file)
            .arg("--scenario")
            .arg(common::scenario("push-no-obstacles.toml")),
    );
    let s = stats_json(&file);
    assert_eq!(goals_of(&s), summary["goals"].as_i64().unwrap(), "{s}");
    assert!(
        s["flow"]["restarts"]["kickoff"][0].as_u64() >= Some(1),
        "{s}"
    );
    assert!(s["flow"]["in_play_s"].as_f64().unwrap() > 1.0, "{s}");
    let teams = s["teams"].as_array().unwrap();
    assert_eq!(teams.len(), 1, "team A's base station only: {s}");
    let a = &teams[0];
    assert!(a["frames"].as_u64().unwrap() > 30, "{a}");
    // The pusher runs and the passer's ball rolls: someone moved at a metre a second.
    assert!(
        a["speed_reported_mps"]["max"].as_f64().unwrap() > 1.0,
        "{a}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
