//! The real processes on a real (private) network: the sim server, robot daemons and `dynpush
//! match`, each test inside its own network namespace so nothing can leave the machine.

mod common;

use std::io::{BufRead, BufReader};
use std::process::Stdio;
use std::sync::mpsc;
use std::time::{Duration, Instant};

#[path = "common/bus.rs"]
mod bus;

use bus::{send_signal, start_sim, Kid, Probe};
use common::{
    bin, free_port, in_private_netns, pid_alive, scenario, share_of, zenoh_cli, zenoh_cli_run,
    zenoh_cli_shares,
};
use dynpush::clock::Clock;
use dynpush::clock::TeamClock;
use dynpush::proto::team::TeamShare;
use dynpush::proto::{encode, Envelope, Team, PROTOCOL_VERSION};
use serde_json::Value;

/// The RefBox emulator on `port` (control port `control`, 0 for none), logging to `log`; returns
/// once it says it is ready.
fn start_refbox(port: u16, control: u16, log: &std::path::Path) -> Kid {
    let mut child = bin()
        .args([
            "refbox",
            "--port",
            &port.to_string(),
            "--control-port",
            &control.to_string(),
        ])
        .arg("--log")
        .arg(log)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.contains("ready"), "{first}");
    Kid { child }
}

fn start_robot(port: u16, scn: &str, id: u8) -> Kid {
    start_robot_with(port, scn, id, &[])
}

fn start_robot_with(port: u16, scn: &str, id: u8, extra: &[&str]) -> Kid {
    let child = bin()
        .args([
            "robot",
            "--team",
            "A",
            "--id",
            &id.to_string(),
            "--scenario",
        ])
        .arg(scenario(scn))
        .args(["--connect", &format!("tcp/127.0.0.1:{port}")])
        .args(extra)
        .stdout(Stdio::null())
        .spawn()
        .expect("start robot");
    Kid { child }
}

/// Every one of `kinds` counted at least once among a robot status's rejected frames.
fn assert_counted(status: &Value, kinds: &[&str]) {
    let counted = &status["bus"]["rejected_by_kind"];
    for kind in kinds {
        assert!(
            counted[kind].as_u64() >= Some(1),
            "{kind} not counted: {counted}"
        );
    }
}

/// Team A's multicast group as the daemons join it by default (docs/src/architecture/keys.md: the team table's
/// group for 127.0.0.*), on `lo` of the test's private namespace.
const GROUP_A: &str = "224.16.32.127:7450";

/// A socket that sends to the team group over `lo`, like a teammate on this host.
fn group_sender() -> std::net::UdpSocket {
    let s = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    s.set_multicast_ttl_v4(1).unwrap();
    s
}

#[test]
fn a_refereed_two_robot_match_scores_restarts_and_leaves_no_child_behind() {
    if !in_private_netns("a_refereed_two_robot_match_scores_restarts_and_leaves_no_child_behind") {
        return;
    }
    let out = bin()
        .args(["match", "--port", "0", "--json", "--scenario"])
        .arg(scenario("push-no-obstacles.toml"))
        .output()
        .expect("run dynpush match");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    common::assert_conforms_to(&v, "match-summary");
    assert!(v["goals"].as_u64().unwrap() >= 1, "{v}");
    assert!(v["push_successes"].as_u64().unwrap() >= 1, "{v}");
    // Under the automatic referee: the kick-off, the goal counted, the other team's kick-off.
    assert_eq!(v["score"], serde_json::json!([1, 0]), "{v}");
    let cmds: Vec<String> = serde_json::from_value(v["referee"]["commands"].clone()).unwrap();
    let at = |c: &str| {
        cmds.iter()
            .position(|x| x == c)
            .unwrap_or_else(|| panic!("no {c}: {cmds:?}"))
    };
    assert!(
        at("FIRST_HALF") < at("KICKOFF A") && at("KICKOFF A") < at("START"),
        "{cmds:?}"
    );
    assert!(
        at("START") < at("GOAL A") && at("GOAL A") < at("KICKOFF B"),
        "{cmds:?}"
    );
    assert_eq!(cmds[at("GOAL A") - 1], "STOP", "{cmds:?}");
    let robots = v["robots"].as_array().unwrap();
    assert_eq!(robots.len(), 2);
    for r in robots {
        assert!(r["motion"]["ticks"].as_u64().unwrap() > 1000, "{r}");
        assert!(r["bus"]["sent"].as_u64().unwrap() > 10, "{r}");
        assert!(r["bus"]["received"].as_u64().unwrap() > 10, "{r}");
        assert_eq!(r["bus"]["rejected"].as_u64(), Some(0), "{r}");
    }
    // The match gave the team a key of its own: the shares and the referee's commands the
    // robots took (they played) were sealed with it.
    assert!(
        robots[0]["team_key"].as_str().is_some_and(|k| k.len() == 8),
        "{v}"
    );
    assert_eq!(robots[0]["team_key"], robots[1]["team_key"], "{v}");
    for c in v["children"].as_array().unwrap() {
        let pid = c["pid"].as_u64().unwrap() as u32;
        assert!(!pid_alive(pid), "child {c} still there");
        // Each shut down cleanly on SIGTERM (robots: halt, undeclare, exit 0) or finished.
        assert_eq!(c["exit"].as_i64(), Some(0), "child {c}");
    }
}

#[test]
fn ctrl_c_on_match_stops_every_child() {
    if !in_private_netns("ctrl_c_on_match_stops_every_child") {
        return;
    }
    let mut child = bin()
        .args(["match", "--port", "0", "--json", "--scenario"])
        .arg(scenario("push-no-obstacles.toml"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start match");
    let err = child.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel::<String>();
    std::thread::spawn(move || {
        for line in BufReader::new(err).lines().map_while(Result::ok) {
            let _ = tx.send(line);
        }
    });
    let mut pids = Vec::new();
    let mut up = 0;
    let until = Instant::now() + Duration::from_secs(30);
    while up < 2 && Instant::now() < until {
        let Ok(line) = rx.recv_timeout(Duration::from_secs(1)) else {
            continue;
        };
        if let Some(p) = line.split(" pid ").nth(1) {
            pids.push(p.trim().parse::<u32>().unwrap());
        }
        if line.contains(": up (") {
            up += 1;
        }
    }
    assert_eq!(up, 2, "both robots came up");
    assert_eq!(
        pids.len(),
        6,
        "sim, live view, refbox, base station and two robots started: {pids:?}"
    );
    send_signal(child.id(), "-INT");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    for pid in pids {
        assert!(!pid_alive(pid), "child {pid} outlived the match");
    }
}

/// The sim and the push pair of the no-obstacle scenario, returned once the play is engaged:
/// both robots agreed and drive to their positions.
struct EngagedPair {
    _sim: Kid,
    _passer: Kid,
    pusher: Kid,
    probe: Probe,
}

/// The sim and the push pair of the no-obstacle scenario, as they start, and a probe on the bus.
struct Pair {
    port: u16,
    sim: Kid,
    passer: Kid,
    pusher: Kid,
    probe: Probe,
}

fn start_pair() -> Pair {
    start_pair_in("push-no-obstacles.toml")
}

fn start_pair_in(scn: &str) -> Pair {
    let port = free_port();
    let sim = start_sim(port, scn);
    let passer = start_robot(port, scn, 1);
    let pusher = start_robot(port, scn, 2);
    Pair {
        port,
        sim,
        passer,
        pusher,
        probe: Probe::connect(port),
    }
}

fn engaged_pair() -> EngagedPair {
    let Pair {
        sim,
        passer,
        pusher,
        probe,
        ..
    } = start_pair();
    probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(20), |v| {
        matches!(
            v["push_state"].as_str(),
            Some("drive_to_position" | "wait_for_pass")
        )
    });
    EngagedPair {
        _sim: sim,
        _passer: passer,
        pusher,
        probe,
    }
}

#[test]
fn killing_the_pusher_aborts_the_passer_and_the_sim_halts_it() {
    if !in_private_netns("killing_the_pusher_aborts_the_passer_and_the_sim_halts_it") {
        return;
    }
    let EngagedPair {
        _sim,
        _passer,
        mut pusher,
        probe,
    } = engaged_pair();
    let killed_us = TeamClock.now_us();
    send_signal(pusher.pid(), "-KILL");
    let _ = pusher.child.wait();
    let v = probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(3), |v| {
        v["last_abort"] == "partner vanished"
    });
    // Event order, not wall time: the abort came after the kill, and for the kill's reason
    // (the presence token gone), not a handshake timeout. How fast is the benchmark's figure.
    let abort_us = v["last_abort_us"].as_u64().unwrap();
    assert!(abort_us >= killed_us, "aborted before the kill: {v}");
    println!(
        "passer aborted {:.1} ms after the pusher was killed",
        (abort_us - killed_us) as f64 * 1e-3
    );
    let sim = probe.wait_for("dynpush/sim/status", Duration::from_secs(2), |v| {
        v["robots"][1]["halted"] == true
    });
    // The pusher commanded its wheels up to its death: the silence the watchdog halted it for
    // began no earlier than the kill.
    let since_kill_ms = TeamClock.now_us().saturating_sub(killed_us) as f64 * 1e-3;
    let silence_ms = sim["robots"][1]["silence_ms"].as_f64().unwrap();
    assert!(
        silence_ms <= since_kill_ms + 5.0,
        "{silence_ms} ms silent, killed {since_kill_ms} ms ago: {sim}"
    );
    assert!(sim["robots"][1]["halts"].as_u64() >= Some(1), "{sim}");
    assert_eq!(
        sim["robots"][0]["halted"], false,
        "the passer still drives: {sim}"
    );
}

#[test]
fn a_frozen_pusher_is_given_up_and_driven_again_when_it_thaws() {
    if !in_private_netns("a_frozen_pusher_is_given_up_and_driven_again_when_it_thaws") {
        return;
    }
    let EngagedPair {
        _sim,
        _passer,
        pusher,
        probe,
    } = engaged_pair();
    // A frozen process keeps its link open: only silence (the handshake's partner timeout) and,
    // later, the link lease can tell.
    let frozen_us = TeamClock.now_us();
    send_signal(pusher.pid(), "-STOP");
    let v = probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(3), |v| {
        v["last_abort_us"].as_u64() > Some(frozen_us)
    });
    let why = v["last_abort"].as_str().unwrap_or_default().to_string();
    let after_ms = (v["last_abort_us"].as_u64().unwrap() - frozen_us) as f64 * 1e-3;
    println!("passer gave up a frozen pusher after {after_ms:.0} ms ({why})");
    assert!(why == "partner lost" || why == "partner vanished", "{v}");
    probe.wait_for("dynpush/sim/status", Duration::from_secs(2), |v| {
        v["robots"][1]["halted"] == true
    });
    send_signal(pusher.pid(), "-CONT");
    // Its commands return: the sim lets it drive again.
    probe.wait_for("dynpush/sim/status", Duration::from_secs(5), |v| {
        v["robots"][1]["halted"] == false
    });
}

fn share_frame(team: Team, robot: u8, version: u16) -> Vec<u8> {
    share_frame_with(team, robot, version, TeamClock.now_us(), |_| {})
}

fn share_frame_with(
    team: Team,
    robot: u8,
    version: u16,
    stamp_us: u64,
    edit: impl FnOnce(&mut TeamShare),
) -> Vec<u8> {
    let mut share = TeamShare {
        t_us: stamp_us,
        pose: [0.0; 3],
        vel: [0.0; 2],
        ball: None,
        role: dynpush::proto::team::RoleTag::Other,
        push: dynpush::proto::team::PushShare::new(0, 0, [0.0, 9.0]),
        obstacles: Vec::new(),
    };
    edit(&mut share);
    let mut bytes = encode(&Envelope {
        version: PROTOCOL_VERSION,
        team,
        robot,
        seq: 0,
        stamp_us,
        body: share,
    });
    bytes[..2].copy_from_slice(&version.to_le_bytes());
    bytes
}

#[test]
fn bad_frames_on_the_team_keys_are_rejected_and_counted() {
    if !in_private_netns("bad_frames_on_the_team_keys_are_rejected_and_counted") {
        return;
    }
    let port = free_port();
    let scn = "push-no-obstacles.toml";
    let _sim = start_sim(port, scn);
    // The zenoh team bus: shares arrive on the share keys.
    let robot = start_robot_with(port, scn, 1, &["--team-bus", "zenoh"]);
    let probe = Probe::connect(port);
    let key = "dynpush/team/A/1/status";
    let before = probe.wait_for(key, Duration::from_secs(20), |v| {
        v["motion"]["ticks"].as_u64() > Some(0)
    });
    let mut trailing = share_frame(Team::A, 7, PROTOCOL_VERSION);
    trailing.push(0);
    let frames: Vec<(&str, Vec<u8>)> = vec![
        (
            "dynpush/team/A/7/share",
            b"garbage, not bincode at all".to_vec(),
        ),
        ("dynpush/team/A/7/share", vec![1]),
        (
            "dynpush/team/A/7/share",
            share_frame(Team::B, 7, PROTOCOL_VERSION),
        ),
        (
            "dynpush/team/A/7/share",
            share_frame(Team::A, 7, PROTOCOL_VERSION + 1),
        ),
        ("dynpush/team/A/7/share", vec![0x5a; 20 * 1024]),
        ("dynpush/team/A/7/share", trailing),
        (
            "dynpush/team/A/8/share",
            share_frame(Team::A, 7, PROTOCOL_VERSION),
        ),
        (
            "dynpush/team/A/7/share",
            share_frame_with(Team::A, 7, PROTOCOL_VERSION, TeamClock.now_us(), |s| {
                s.pose[0] = f64::NAN
            }),
        ),
        (
            "dynpush/team/A/7/share",
            share_frame_with(Team::A, 7, PROTOCOL_VERSION, TeamClock.now_us(), |s| {
                s.pose[1] = 1e6
            }),
        ),
        (
            "dynpush/team/A/7/share",
            share_frame_with(Team::A, 7, PROTOCOL_VERSION, 0, |_| {}),
        ),
        (
            "dynpush/sim/A/1/vision",
            [&PROTOCOL_VERSION.to_le_bytes()[..], b"not a frame"].concat(),
        ),
        ("dynpush/sim/A/1/cmd", b"junk".to_vec()),
    ];
    for (k, f) in frames {
        probe.put(k, f);
    }
    let v = probe.wait_for(key, Duration::from_secs(5), |v| {
        v["bus"]["rejected"].as_u64() >= Some(11)
    });
    assert_counted(
        &v,
        &[
            "malformed",
            "truncated",
            "wrong_team",
            "wrong_version",
            "oversize",
            "trailing_bytes",
            "key_mismatch",
            "non_finite",
            "off_field",
            "bad_time",
        ],
    );
    // Still running: the motion loop went on, and nothing bad reached the team worldmodel.
    assert_eq!(v["bus"]["received"].as_u64(), Some(0), "{v}");
    let ticks = v["motion"]["ticks"]
        .as_u64()
        .max(before["motion"]["ticks"].as_u64());
    probe.wait_for(key, Duration::from_secs(3), |v| {
        v["motion"]["ticks"].as_u64() > ticks
    });
    assert!(pid_alive(robot.pid()));
    probe.wait_for("dynpush/sim/status", Duration::from_secs(3), |v| {
        v["rejected"].as_u64() >= Some(1)
    });
}

#[test]
fn bad_datagrams_on_the_team_group_are_rejected_by_kind() {
    if !in_private_netns("bad_datagrams_on_the_team_group_are_rejected_by_kind") {
        return;
    }
    let Pair {
        sim: _sim,
        passer: robot,
        pusher: teammate,
        probe,
        ..
    } = start_pair();
    let key = "dynpush/team/A/1/status";
    // A1 hears A2 on the group first: A2's id is bound to A2's socket.
    probe.wait_for(key, Duration::from_secs(20), |v| {
        v["bus"]["present"] == serde_json::json!([2])
    });
    let tx = group_sender();
    let now = TeamClock.now_us();
    let good7 = share_frame_with(Team::A, 7, PROTOCOL_VERSION, now, |_| {});
    let datagrams: Vec<Vec<u8>> = vec![
        b"garbage, not bincode at all".to_vec(),
        [
            &PROTOCOL_VERSION.to_le_bytes()[..],
            b"the right version, then nonsense",
        ]
        .concat(),
        vec![1],
        share_frame(Team::B, 7, PROTOCOL_VERSION),
        share_frame(Team::A, 7, PROTOCOL_VERSION + 1),
        vec![0x5a; 20 * 1024],
        share_frame_with(Team::A, 7, PROTOCOL_VERSION, now, |s| s.vel[0] = f64::NAN),
        // A7 is new: taken, then the same datagram again is a replay.
        good7.clone(),
        good7,
        // A2 is alive on another socket: this one claiming to be A2 is an impostor.
        share_frame_with(Team::A, 2, PROTOCOL_VERSION, now + 1, |_| {}),
    ];
    for d in &datagrams {
        tx.send_to(d, GROUP_A).unwrap();
    }
    let v = probe.wait_for(key, Duration::from_secs(5), |v| {
        v["bus"]["rejected"].as_u64() >= Some(8)
    });
    assert_counted(
        &v,
        &[
            "malformed",
            "truncated",
            "wrong_team",
            "wrong_version",
            "oversize",
            "non_finite",
            "replayed",
            "source_mismatch",
        ],
    );
    assert!(
        v["bus"]["channel"]["datagrams_in"].as_u64() >= Some(datagrams.len() as u64),
        "{v}"
    );
    // A7 joined with its one good datagram (and leaves by its silence); A2 is still A2.
    assert!(v["bus"]["channel"]["joins"].as_u64() >= Some(2), "{v}");
    assert!(
        v["bus"]["present"]
            .as_array()
            .unwrap()
            .contains(&serde_json::json!(2)),
        "{v}"
    );
    assert!(pid_alive(robot.pid()) && pid_alive(teammate.pid()));
}

#[test]
fn a_late_and_a_restarted_robot_are_heard_on_the_team_group_with_no_manual_step() {
    if !in_private_netns(
        "a_late_and_a_restarted_robot_are_heard_on_the_team_group_with_no_manual_step",
    ) {
        return;
    }
    let port = free_port();
    let scn = "push-no-obstacles.toml";
    let _sim = start_sim(port, scn);
    let _a1 = start_robot(port, scn, 1);
    let probe = Probe::connect(port);
    let present = |id: u8, who: u8| {
        probe.wait_for(
            &format!("dynpush/team/A/{id}/status"),
            Duration::from_secs(20),
            |v| {
                v["bus"]["present"]
                    .as_array()
                    .is_some_and(|p| p.iter().any(|x| x.as_u64() == Some(u64::from(who))))
            },
        )
    };
    probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(20), |v| {
        v["motion"]["ticks"].as_u64() > Some(0)
    });
    // A2 joins late: each hears the other, whoever came first.
    let mut a2 = start_robot(port, scn, 2);
    present(1, 2);
    present(2, 1);
    // A2 dies; A1 sees it leave by its silence (and by its token), then A2 restarts from
    // scratch on a new socket with its sequence from 0, and is heard again.
    send_signal(a2.pid(), "-KILL");
    let _ = a2.child.wait();
    let gone = probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(10), |v| {
        v["bus"]["present"] == serde_json::json!([])
    });
    assert!(
        gone["bus"]["channel"]["leaves"].as_u64() >= Some(1),
        "{gone}"
    );
    let _a2 = start_robot(port, scn, 2);
    let back = present(1, 2);
    present(2, 1);
    assert!(
        back["bus"]["channel"]["joins"].as_u64() >= Some(2),
        "{back}"
    );
    // The new life's shares are taken, not refused as replays of the old one.
    let before = back["bus"]["received"].as_u64().unwrap();
    probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(5), |v| {
        v["bus"]["received"].as_u64() > Some(before + 5)
    });
    let v = probe.status("dynpush/team/A/1/status").unwrap();
    assert_eq!(v["bus"]["rejected_by_kind"]["replayed"], Value::Null, "{v}");
}

#[test]
fn at_30_percent_loss_the_play_is_decided_and_the_loss_is_seen() {
    if !in_private_netns("at_30_percent_loss_the_play_is_decided_and_the_loss_is_seen") {
        return;
    }
    let out = bin()
        .args([
            "match",
            "--port",
            "0",
            "--json",
            "--loss",
            "0.3",
            "--scenario",
        ])
        .arg(scenario("push-no-obstacles.toml"))
        .output()
        .expect("run dynpush match");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    // The handshake completes or aborts cleanly: a pass was made (not a vacuous pass of the
    // check below) and every attempt begun has its verdict.
    let attempts = v["push_attempts"].as_u64().unwrap();
    assert!(attempts >= 1, "no pass was made: {}", v["robots"]);
    assert_eq!(
        v["outcomes"].as_array().unwrap().len() as u64,
        attempts,
        "{v}"
    );
    for r in v["robots"].as_array().unwrap() {
        let bus = &r["bus"];
        let rate = bus["loss_rate"].as_f64().unwrap();
        assert!(bus["lost"].as_u64().unwrap() > 0, "{r}");
        assert!(
            (0.1..0.5).contains(&rate),
            "loss rate {rate} seen by {}",
            r["name"]
        );
    }
}

#[test]
fn zenoh_cli_lists_the_live_robots_and_reads_their_status() {
    if !in_private_netns("zenoh_cli_lists_the_live_robots_and_reads_their_status") {
        return;
    }
    let Some(cli) = zenoh_cli() else {
        println!("zenoh-cli not installed: skipped (CI installs it)");
        return;
    };
    let port = free_port();
    let endpoint = format!("tcp/127.0.0.1:{port}");
    let mut m = bin()
        .args([
            "match",
            "--full",
            "--duration",
            "60",
            "--port",
            &port.to_string(),
        ])
        .arg("--scenario")
        .arg(scenario("push-no-obstacles.toml"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start match");
    let err = m.stderr.take().unwrap();
    let (tx, rx) = mpsc::channel::<()>();
    std::thread::spawn(move || {
        for line in BufReader::new(err).lines().map_while(Result::ok) {
            if line.contains(": up (") {
                let _ = tx.send(());
            }
        }
    });
    let kid = Kid { child: m };
    for _ in 0..2 {
        rx.recv_timeout(Duration::from_secs(30)).expect("robots up");
    }
    // Liveliness: both robots' tokens (the status queryables can take a moment to propagate).
    let until = Instant::now() + Duration::from_secs(10);
    let mut listed = String::new();
    while Instant::now() < until {
        listed = zenoh_cli_run(
            &cli,
            &endpoint,
            &["liveliness", "get", "-k", "dynpush/**", "-t", "1"],
        );
        if listed.contains("dynpush/team/A/1/alive") && listed.contains("dynpush/team/A/2/alive") {
            break;
        }
    }
    assert!(listed.contains("dynpush/team/A/1/alive"), "{listed}");
    assert!(listed.contains("dynpush/team/A/2/alive"), "{listed}");
    let got = zenoh_cli_run(
        &cli,
        &endpoint,
        &[
            "get",
            "-s",
            "dynpush/team/A/2/status",
            "--decoder",
            "json",
            "--line",
            "{value}",
        ],
    );
    let v: Value = serde_json::from_str(got.lines().next().unwrap_or("")).expect("status JSON");
    assert_eq!(v["name"], "A2", "{v}");
    assert_eq!(v["role"], "attacker_assist", "{v}");
    assert!(v["motion"]["ticks"].as_u64() > Some(0), "{v}");
    // Every robot's latest share, readable, with its team-channel counters (the wire carries
    // bincode datagrams on the team's multicast group).
    let got = zenoh_cli_shares(&cli, &endpoint);
    for id in [1, 2] {
        let v = share_of(&got, id).unwrap_or_else(|| panic!("no share of A{id}: {got}"));
        assert!(v["share"]["pose"].is_array(), "{v}");
        assert!(v["team_channel"]["datagrams_out"].as_u64() > Some(0), "{v}");
    }
    drop(kid);
}

#[test]
fn the_referee_stops_and_starts_the_robots_and_the_worldstate_validates() {
    if !in_private_netns("the_referee_stops_and_starts_the_robots_and_the_worldstate_validates") {
        return;
    }
    let Pair {
        port,
        sim: _sim,
        passer: _a1,
        pusher: _a2,
        probe,
    } = start_pair_in("push-two-obstacles.toml");
    let dir = std::env::temp_dir().join(format!("dynpush-referee-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("refbox.jsonl");
    let (rb_port, control) = (free_port(), free_port());
    let _refbox = start_refbox(rb_port, control, &log);
    let _bs = Kid {
        child: bin()
            .args([
                "basestation",
                "--team",
                "A",
                "--refbox",
                &format!("127.0.0.1:{rb_port}"),
            ])
            .args(["--connect", &format!("tcp/127.0.0.1:{port}")])
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    };
    // The base station's worldstates reach the RefBox with both robots in them, and the
    // team's merged obstacles (the scenario has two).
    let until = Instant::now() + Duration::from_secs(20);
    let mut ws = Value::Null;
    while Instant::now() < until {
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        if let Some(v) = text
            .lines()
            .filter_map(|l| serde_json::from_str::<Value>(l).ok())
            .filter(|l| l["dir"] == "in")
            .map(|l| l["worldstate"].clone())
            .find(|w| {
                w["robots"].as_array().is_some_and(|r| r.len() == 2)
                    && w["obstacles"].as_array().is_some_and(|o| o.len() == 2)
            })
        {
            ws = v;
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(
        ws.is_object(),
        "no worldstate with both robots and both obstacles reached the refbox"
    );
    let schema =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/refbox/MSLWMD-schema.json");
    common::assert_conforms(&ws, &schema);
    let send = |args: &[&str]| {
        let out = bin()
            .args(["refbox", "send"])
            .args(args)
            .args(["--to", &format!("127.0.0.1:{control}")])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    for c in [
        &["FIRST_HALF"][..],
        &["KICKOFF", "A"],
        &["START"],
        &["STOP"],
    ] {
        send(c);
    }
    for id in [1, 2] {
        let v = probe.wait_for(
            &format!("dynpush/team/A/{id}/status"),
            Duration::from_secs(2),
            |v| v["referee_stopped"] == true,
        );
        let cmd: Vec<f64> = serde_json::from_value(v["last_cmd"].clone()).unwrap();
        assert_eq!(cmd, [0.0, 0.0, 0.0], "A{id} commands a halt after STOP");
    }
    send(&["START"]);
    probe.wait_for("dynpush/team/A/1/status", Duration::from_secs(2), |v| {
        v["referee_stopped"] == false
    });
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_base_station_reconnects_when_the_refbox_comes_back() {
    if !in_private_netns("the_base_station_reconnects_when_the_refbox_comes_back") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dynpush-reconnect-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rb_port = free_port();
    let refbox = |log: &std::path::Path| start_refbox(rb_port, 0, log);
    let accepted = |log: &std::path::Path| {
        let until = Instant::now() + Duration::from_secs(15);
        while Instant::now() < until {
            let text = std::fs::read_to_string(log).unwrap_or_default();
            if text.contains("\"dir\":\"accepted\"") && text.contains("\"dir\":\"in\"") {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!("the base station did not connect and send a worldstate: {log:?}");
    };
    let (log1, log2) = (dir.join("first.jsonl"), dir.join("second.jsonl"));
    let first = refbox(&log1);
    let _bs = Kid {
        child: bin()
            .args([
                "basestation",
                "--team",
                "A",
                "--refbox",
                &format!("127.0.0.1:{rb_port}"),
            ])
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    };
    accepted(&log1);
    drop(first);
    // The same RefBox restarted on the same port: the base station finds it again.
    let _second = refbox(&log2);
    accepted(&log2);
    std::fs::remove_dir_all(&dir).ok();
}

/// A key file for a test (mode 600, as `dynpush keygen` makes it) holding `secret`.
fn key_file(dir: &std::path::Path, name: &str, secret: &str) -> std::path::PathBuf {
    use std::os::unix::fs::PermissionsExt;
    let p = dir.join(name);
    std::fs::write(&p, format!("{secret}\n")).unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
    p
}

/// A keyed team (issue 32): every forgery a stranger on the group or the zenoh router can make
/// is refused and counted by its kind, the genuine teammate stays bound to its id, an old
/// genuine frame sent again once the teammate fell silent is a replay, and the teammate's own
/// restart is taken with no manual step.
#[test]
fn a_keyed_team_refuses_forged_replayed_and_foreign_frames_and_takes_a_restart() {
    use dynpush::proto::refbox::{Command, RefereeFrame};
    use dynpush::proto::{seal, TeamKey};
    if !in_private_netns(
        "a_keyed_team_refuses_forged_replayed_and_foreign_frames_and_takes_a_restart",
    ) {
        return;
    }
    let dir = tempfile_dir("keyed-team");
    let secret = "a test secret for team A, 32+ bytes";
    let file = key_file(&dir, "a.key", secret);
    let key = TeamKey::from_secret(secret.as_bytes()).unwrap();
    let theirs = TeamKey::from_secret(b"another team's secret, as long").unwrap();
    let port = free_port();
    let scn = "push-no-obstacles.toml";
    let _sim = start_sim(port, scn);
    let keyed = ["--team-key-file", file.to_str().unwrap()];
    let a1 = start_robot_with(port, scn, 1, &keyed);
    let mut a2 = start_robot_with(port, scn, 2, &keyed);
    let probe = Probe::connect(port);
    let status = "dynpush/team/A/1/status";
    // The keyed pair hears each other: their own sealed shares are taken.
    let up = probe.wait_for(status, Duration::from_secs(20), |v| {
        v["bus"]["present"] == serde_json::json!([2]) && v["bus"]["received"].as_u64() > Some(3)
    });
    assert_eq!(up["bus"]["rejected"].as_u64(), Some(0), "{up}");
    assert_eq!(up["team_key"], Value::String(key.id_hex()), "{up}");

    // A genuine A2 datagram, caught off the group as anyone on the LAN can (sharing the
    // port with the robots, as they share it with each other).
    let listen = group_listener();
    let mut buf = [0u8; 65_536];
    let caught = loop {
        let (n, _) = listen.recv_from(&mut buf).unwrap();
        let env = dynpush::proto::decode::<TeamShare>(
            &buf[..n],
            dynpush::proto::Expect::default().with_key(Some(key)),
        )
        .unwrap();
        if env.robot == 2 {
            break buf[..n].to_vec();
        }
    };

    let tx = group_sender();
    let now = TeamClock.now_us();
    let mut altered = seal(
        &key,
        &share_frame_with(Team::A, 7, PROTOCOL_VERSION, now, |_| {}),
    );
    let last = altered.len() - 1;
    altered[last] ^= 0x40;
    let datagrams: Vec<Vec<u8>> = vec![
        // A stranger's share, and one claiming to be A2 with a newer sequence: no tag.
        share_frame_with(Team::A, 7, PROTOCOL_VERSION, now, |_| {}),
        share_frame_with(Team::A, 2, PROTOCOL_VERSION, now + 1, |_| {}),
        // Another team on the same group and port, with its own key.
        seal(
            &theirs,
            &share_frame_with(Team::A, 2, PROTOCOL_VERSION, now + 2, |_| {}),
        ),
        // A sealed share altered on the way.
        altered,
        // A2's genuine share sent again from another socket while A2 is alive.
        caught.clone(),
        // Garbage is no sealed frame either.
        b"garbage".to_vec(),
    ];
    for d in &datagrams {
        tx.send_to(d, GROUP_A).unwrap();
    }
    // The referee key: a frame without the tag, then a genuine one twice.
    let stop = |t: u64| {
        let f = RefereeFrame {
            command: Command::Stop,
            for_us: true,
            robot_id: None,
        };
        seal(&key, &encode(&Envelope::new(Team::A, 0, 1, t, f)))
    };
    let referee = probe.publisher_when_matched("dynpush/team/A/referee");
    let plain_stop = encode(&Envelope::new(
        Team::A,
        0,
        1,
        TeamClock.now_us(),
        RefereeFrame {
            command: Command::Stop,
            for_us: true,
            robot_id: None,
        },
    ));
    probe.publish(&referee, plain_stop);
    let genuine = stop(TeamClock.now_us());
    probe.publish(&referee, genuine.clone());
    probe.publish(&referee, genuine);
    let v = probe.wait_for(status, Duration::from_secs(5), |v| {
        v["bus"]["rejected"].as_u64() >= Some(8)
    });
    assert_counted(
        &v,
        &[
            "untagged",
            "other_key",
            "bad_tag",
            "source_mismatch",
            "referee_replayed",
        ],
    );
    // Two shares, the garbage and the plain STOP.
    assert!(
        v["bus"]["rejected_by_kind"]["untagged"].as_u64() >= Some(4),
        "{v}"
    );
    // Nothing forged got in: A7 never joined, A2 is still A2, and the one genuine STOP holds.
    let peers: Vec<&str> = v["bus"]["peers"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|p| p["peer"].as_str())
        .collect();
    assert_eq!(peers, ["A2"], "{v}");
    assert_eq!(v["bus"]["present"], serde_json::json!([2]), "{v}");
    probe.wait_for(status, Duration::from_secs(3), |v| {
        v["referee_stopped"] == Value::Bool(true)
    });

    // A2 dies; once A1 has given it up, its old share sent again is a replay, not a restart.
    send_signal(a2.pid(), "-KILL");
    let _ = a2.child.wait();
    probe.wait_for(status, Duration::from_secs(10), |v| {
        v["bus"]["present"] == serde_json::json!([])
    });
    tx.send_to(&caught, GROUP_A).unwrap();
    let v = probe.wait_for(status, Duration::from_secs(5), |v| {
        v["bus"]["rejected_by_kind"]["replayed"].as_u64() >= Some(1)
    });
    assert_eq!(v["bus"]["present"], serde_json::json!([]), "{v}");
    // A2's own restart (a new socket, its sequence from 0) is heard with no manual step.
    a2 = start_robot_with(port, scn, 2, &keyed);
    probe.wait_for(status, Duration::from_secs(20), |v| {
        v["bus"]["present"] == serde_json::json!([2])
    });
    assert!(pid_alive(a1.pid()) && pid_alive(a2.pid()));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A socket on team A's group that receives what the robots send to it.
fn group_listener() -> std::net::UdpSocket {
    use socket2::{Domain, Protocol, Socket, Type};
    let group: std::net::Ipv4Addr = "224.16.32.127".parse().unwrap();
    let s = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP)).unwrap();
    s.set_reuse_address(true).unwrap();
    s.set_reuse_port(true).unwrap();
    s.bind(&std::net::SocketAddrV4::new(group, 7450).into())
        .unwrap();
    s.join_multicast_v4(&group, &std::net::Ipv4Addr::LOCALHOST)
        .unwrap();
    let s: std::net::UdpSocket = s.into();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s
}

/// A fresh directory under the system's temporary one, for this test's files.
fn tempfile_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dynpush-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}
