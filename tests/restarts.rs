//! Restarts mid-game (issue 32): a process of a whole 5v5 game killed with SIGKILL at a moment
//! of play and started again with its own command line, namespace and key (`dynpush match
//! --restart NAME@S`), one kind per test: a robot daemon, a base station, the sim server, the
//! RefBox emulator. Each game runs in a private network namespace, one game at a time (fourteen
//! processes on two cores are enough at once).

mod common;

use std::sync::Mutex;

use common::{bin, game_flow, in_private_netns, pid_alive};
use serde_json::Value;

static ONE_GAME_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Held by each test around its re-run inside the namespace, so the games never overlap.
fn one_game_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_GAME_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

/// A keyed 5v5 game of 2 × 15 s with `restart`; its summary, checked for what every game
/// with a restart must show: the game played to its end, the restart done, the killed process
/// gone and every child stopped.
fn game_with_restart(restart: &str) -> Value {
    game_with_restart_and(restart, &[])
}

/// `game_with_restart`, the match given `extra` flags too.
fn game_with_restart_and(restart: &str, extra: &[&str]) -> Value {
    let out = bin()
        .args([
            "match",
            "--format",
            "5v5",
            "--half-s",
            "15",
            "--port",
            "0",
            "--json",
            "--no-view",
            "--restart",
            restart,
        ])
        .args(extra)
        .output()
        .expect("run dynpush match --restart");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    common::assert_conforms_to(&v, "match-summary");
    let cmds: Vec<String> = serde_json::from_value(v["referee"]["commands"].clone()).unwrap();
    assert_eq!(
        game_flow(&cmds),
        ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"],
        "{cmds:?}"
    );
    let restarts = v["restarts"].as_array().expect("restarts");
    assert_eq!(restarts.len(), 1, "{restarts:?}");
    let r = &restarts[0];
    let name = restart.split('@').next().unwrap();
    assert_eq!(r["name"], name, "{r}");
    let (old, new) = (
        r["old_pid"].as_u64().unwrap(),
        r["new_pid"].as_u64().unwrap(),
    );
    assert_ne!(old, new, "{r}");
    assert!(
        !pid_alive(old as u32),
        "the killed {name} is still there: {r}"
    );
    for c in v["children"].as_array().unwrap() {
        assert!(!pid_alive(c["pid"].as_u64().unwrap() as u32), "{c}");
        assert_eq!(c["exit"].as_i64(), Some(0), "{c}");
    }
    let child = v["children"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .expect("the restarted child is a child of the match");
    assert_eq!(child["pid"].as_u64(), Some(new), "{child}");
    v
}

/// Every robot noticed its sensors go quiet and stood safe, then played on once they spoke
/// again: not safe at the end, its loop never stopped.
fn every_robot_stood_safe_and_played_on(v: &Value) {
    for r in v["robots"].as_array().unwrap() {
        let s = &r["sensors"];
        let silences =
            s["odometry_silences"].as_u64().unwrap() + s["vision_silences"].as_u64().unwrap();
        assert!(silences >= 1, "{r}");
        assert_eq!(s["safe_state"], false, "{r}");
        assert!(r["motion"]["ticks"].as_u64().unwrap() > 20_000, "{r}");
    }
}

fn robot<'a>(v: &'a Value, name: &str) -> &'a Value {
    v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap_or_else(|| panic!("no {name}: {v}"))
}

#[test]
fn a_robot_killed_mid_game_rejoins_takes_a_role_and_the_team_agrees() {
    let _one = one_game_at_a_time();
    if !in_private_netns("a_robot_killed_mid_game_rejoins_takes_a_role_and_the_team_agrees") {
        return;
    }
    // 12 s in: the first half is on (the referee's START comes about 6 s after the sim).
    let v = game_with_restart("A3@12");
    let a3 = robot(&v, "A3");
    // The new life played the rest of the game, heard its team and held a role of the five.
    assert!(a3["motion"]["ticks"].as_u64().unwrap() > 10_000, "{a3}");
    assert!(a3["bus"]["received"].as_u64().unwrap() > 50, "{a3}");
    let roles = a3["roles"].as_object().expect("roles held");
    assert!(
        roles
            .iter()
            .any(|(k, s)| k != "-" && s.as_f64().unwrap_or(0.0) > 0.3),
        "{a3}"
    );
    // The new life asked its base station for the referee's mode of the game on (START came
    // at about 6 s) instead of standing until the next command.
    assert!(
        a3["bus"]["referee_caught_up"].as_u64() >= Some(1),
        "A3 was not told the game was on: {a3}"
    );
    // The keyed team took the new socket at once: nobody refused anything.
    for r in v["robots"].as_array().unwrap() {
        assert_eq!(r["bus"]["rejected"].as_u64(), Some(0), "{r}");
    }
    // The base station heard A3 come back, and the team agreed on the roles again.
    let rejoins = v["rejoins"]["A"].as_array().expect("team A's rejoins");
    let back = rejoins
        .iter()
        .find(|j| j["robot"] == 3)
        .unwrap_or_else(|| panic!("A3's return unheard: {rejoins:?}"));
    let agreed = back["agreed_after_ms"]
        .as_f64()
        .unwrap_or_else(|| panic!("the team never agreed again: {back}"));
    println!("A3 back: the team agreed {agreed:.0} ms after its first share");
    assert!(agreed < 3_000.0, "{back}");
}

#[test]
fn a_base_station_killed_mid_game_comes_back_and_its_robots_follow_the_referee_again() {
    let _one = one_game_at_a_time();
    if !in_private_netns(
        "a_base_station_killed_mid_game_comes_back_and_its_robots_follow_the_referee_again",
    ) {
        return;
    }
    let v = game_with_restart("basestation-B@12");
    // The new station reached the RefBox again and relayed the rest of the game: team B's
    // robots end in the same referee state as team A's, and refused nothing from it (it
    // stamps on the team clock, which went on).
    let end = robot(&v, "A1")["referee_mode"].clone();
    assert!(!end.is_null(), "{v}");
    for r in v["robots"].as_array().unwrap() {
        assert_eq!(r["referee_mode"], end, "{r}");
        assert_eq!(r["bus"]["rejected"].as_u64(), Some(0), "{r}");
    }
    // Its own summary covers its new life: it heard the team's roles.
    assert!(
        v["role_agreement"]["B"]["play_s"].as_f64().unwrap() > 5.0,
        "{v}"
    );
}

#[test]
fn the_sim_killed_mid_game_comes_back_and_the_robots_stand_safe_while_it_is_gone() {
    let _one = one_game_at_a_time();
    if !in_private_netns(
        "the_sim_killed_mid_game_comes_back_and_the_robots_stand_safe_while_it_is_gone",
    ) {
        return;
    }
    let v = game_with_restart("sim@14");
    every_robot_stood_safe_and_played_on(&v);
    // The new sim ran the rest of the game.
    assert!(
        v["sim"]["world_loop"]["ticks"].as_u64().unwrap() > 10_000,
        "{}",
        v["sim"]
    );
}

#[test]
fn the_refbox_killed_mid_game_goes_on_with_its_game_from_a_stop() {
    let _one = one_game_at_a_time();
    if !in_private_netns("the_refbox_killed_mid_game_goes_on_with_its_game_from_a_stop") {
        return;
    }
    let v = game_with_restart("refbox@10");
    // One game across both lives (the flow checked above has one FIRST_HALF): the new
    // emulator took the score, the part and the clock from its state file, and play went on
    // from a STOP and a dropped ball once the base stations were back.
    let cmds: Vec<String> = serde_json::from_value(v["referee"]["commands"].clone()).unwrap();
    let resumed = cmds
        .windows(2)
        .position(|w| w[0] == "STOP" && w[1] == "DROP_BALL");
    assert!(resumed.is_some(), "{cmds:?}");
    let goals = cmds.iter().filter(|c| c.starts_with("GOAL ")).count() as u64;
    let score = v["score"].as_array().expect("score");
    assert_eq!(
        score.iter().map(|s| s.as_u64().unwrap()).sum::<u64>(),
        goals,
        "{cmds:?}"
    );
    let end = robot(&v, "A1")["referee_mode"].clone();
    assert!(!end.is_null(), "{v}");
    for r in v["robots"].as_array().unwrap() {
        assert_eq!(r["referee_mode"], end, "{r}");
        assert_eq!(r["bus"]["rejected"].as_u64(), Some(0), "{r}");
    }
}

#[test]
fn the_zenoh_router_killed_mid_game_comes_back_and_every_client_reconnects() {
    let _one = one_game_at_a_time();
    if !in_private_netns("the_zenoh_router_killed_mid_game_comes_back_and_every_client_reconnects")
    {
        return;
    }
    let v = game_with_restart_and("router@14", &["--zenoh-acl"]);
    // With the router gone the sim's frames stopped; zenoh's clients reconnect by themselves.
    every_robot_stood_safe_and_played_on(&v);
    for r in v["robots"].as_array().unwrap() {
        assert_eq!(r["referee_mode"], "stand", "after END_GAME: {r}");
    }
    // The new router carried the rest of the game and refused nothing.
    let router = &v["zenoh_router"];
    assert!(router["received"].as_u64().unwrap() > 10_000, "{router}");
    assert_eq!(router["denied"], serde_json::json!({}), "{router}");
}
