//! The team network on real packets (issue 11): each robot in its own network namespace on a
//! bridge (`deploy/netns-team.sh`), the team group's datagrams dropped by nftables inside a
//! robot's namespace, a robot partitioned, frozen, killed and restarted. Everything runs in the
//! test's private namespaces: nothing reaches the machine's interfaces. The outcomes are
//! asserted; how fast things happen is printed here and measured by `deploy/fault-bench.sh`.

#[path = "common/bus.rs"]
mod bus;
mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use bus::{send_signal, start_sim_on, Kid, Probe};
use common::{bin, free_port, in_private_hosts, netns_team, scenario, HOST_ADDR, NETNS_PREFIX};
use serde_json::Value;

const SCN: &str = "push-no-obstacles.toml";
/// Team A's group port, fixed so a person reading the rules sees it; the drop rules match the
/// team groups by address anyway.
const TEAM_PORT: &str = "7450";

/// `dynpush match` with its robots in their namespaces; its JSON summary.
fn netns_match(extra: &[&str]) -> Value {
    let out = bin()
        .args(["match", "--port", "0", "--json", "--netns", NETNS_PREFIX])
        .args(["--host-addr", HOST_ADDR, "--team-port", TEAM_PORT])
        .args(extra)
        .arg("--scenario")
        .arg(scenario(SCN))
        .output()
        .expect("run dynpush match");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON summary")
}

#[test]
fn real_packet_drop_is_measured_within_five_points_and_every_push_is_decided() {
    if !in_private_hosts(
        "real_packet_drop_is_measured_within_five_points_and_every_push_is_decided",
        &["A1", "A2"],
    ) {
        return;
    }
    for pct in [10u32, 30, 50] {
        for robot in ["A1", "A2"] {
            netns_team(&["drop", NETNS_PREFIX, robot, &pct.to_string()]);
        }
        // 50 shares/s: about 700 datagrams per receiver in the match, so the measured rate's
        // binomial spread (≈1.3 points pooled at 30 %) sits well inside the ±5 points.
        let v = netns_match(&["--share-hz", "50"]);
        let (mut lost, mut heard) = (0u64, 0u64);
        for r in v["robots"].as_array().unwrap() {
            lost += r["bus"]["lost"].as_u64().unwrap();
            heard += r["bus"]["received"].as_u64().unwrap();
        }
        let measured = lost as f64 / (lost + heard).max(1) as f64;
        println!(
            "drop {pct} %: receivers measured {:.1} % of {} shares lost; {} push(es), outcomes {}",
            100.0 * measured,
            lost + heard,
            v["push_attempts"],
            v["outcomes"]
        );
        assert!(heard > 200, "too few shares to judge: {v}");
        assert!(
            (measured - pct as f64 / 100.0).abs() <= 0.05,
            "drop {pct} %: measured {measured:.3}: {}",
            v["robots"]
        );
        // Every push begun has its verdict (scored, or aborted with a reason): none is stuck.
        let attempts = v["push_attempts"].as_u64().unwrap();
        assert_eq!(
            v["outcomes"].as_array().unwrap().len() as u64,
            attempts,
            "{v}"
        );
        assert!(attempts >= 1, "drop {pct} %: no pass was made: {v}");
        // Each verdict has its times, in order: play began, the pass, the verdict.
        let start = v["play_started_s"].as_f64().expect("play started");
        let decisions = v["decisions"].as_array().unwrap();
        assert_eq!(decisions.len() as u64, attempts, "{v}");
        for d in decisions {
            let kick = d["kick_s"].as_f64().unwrap();
            assert!(
                start <= kick && kick <= d["verdict_s"].as_f64().unwrap(),
                "{d}"
            );
        }
    }
}

/// A robot daemon in its namespace (`dp-A2`), on the sim at `HOST_ADDR:port`.
fn start_robot_in(port: u16, id: u8) -> Kid {
    let child = Command::new("nsenter")
        .arg(format!("--net=/run/netns/{NETNS_PREFIX}A{id}"))
        .arg("--")
        .arg(env!("CARGO_BIN_EXE_dynpush"))
        .args([
            "robot",
            "--team",
            "A",
            "--id",
            &id.to_string(),
            "--scenario",
        ])
        .arg(scenario(SCN))
        .args(["--connect", &format!("tcp/{HOST_ADDR}:{port}")])
        .args(["--listen", "tcp/0.0.0.0:0", "--team-iface", "eth0"])
        .args(["--team-port", TEAM_PORT])
        .stdout(Stdio::null())
        .spawn()
        .expect("start robot (nsenter from util-linux)");
    // nsenter execs the daemon in place (no --fork): the pid is the robot's own.
    Kid { child }
}

fn ms(since: Instant) -> u128 {
    since.elapsed().as_millis()
}

fn present_ids(v: &Value) -> Vec<u64> {
    v["bus"]["present"]
        .as_array()
        .map(|p| p.iter().filter_map(Value::as_u64).collect())
        .unwrap_or_default()
}

#[test]
fn a_partitioned_frozen_killed_and_restarted_robot_rejoins_with_no_manual_step() {
    if !in_private_hosts(
        "a_partitioned_frozen_killed_and_restarted_robot_rejoins_with_no_manual_step",
        &["A1", "A2"],
    ) {
        return;
    }
    let port = free_port();
    let _sim = start_sim_on(HOST_ADDR, port, SCN);
    let _a1 = start_robot_in(port, 1);
    let mut a2 = start_robot_in(port, 2);
    let probe = Probe::connect_to(HOST_ADDR, port);
    let status = |id: u8| format!("dynpush/team/A/{id}/status");
    let long = Duration::from_secs(20);
    let hears =
        |id: u8, who: u64| probe.wait_for(&status(id), long, |v| present_ids(v).contains(&who));
    let lost =
        |id: u8, who: u64| probe.wait_for(&status(id), long, |v| !present_ids(v).contains(&who));
    hears(1, 2);
    hears(2, 1);

    // A partition: all of A2's team datagrams dropped, both ways, for 3 s. Each side sees the
    // other fall silent; the zenoh links to the sim stay up (another flow), so only the
    // shares' silence can tell.
    netns_team(&["cut", NETNS_PREFIX, "A2"]);
    let cut = Instant::now();
    lost(1, 2);
    println!("partition: A1 gave A2 up {} ms after the cut", ms(cut));
    lost(2, 1);
    let held = Duration::from_secs(3).saturating_sub(cut.elapsed());
    // The partition's length is the scenario, not a wait for an event.
    std::thread::sleep(held);
    netns_team(&["heal", NETNS_PREFIX, "A2"]);
    let healed = Instant::now();
    let back = hears(1, 2);
    hears(2, 1);
    println!(
        "partition: A1 heard A2 again {} ms after the heal",
        ms(healed)
    );
    assert!(
        back["bus"]["channel"]["leaves"].as_u64() >= Some(1),
        "{back}"
    );

    // Frozen: A2 stops sending mid-share; it is given up, and heard again when it thaws.
    send_signal(a2.pid(), "-STOP");
    let frozen = Instant::now();
    lost(1, 2);
    println!("freeze: A1 gave A2 up {} ms after SIGSTOP", ms(frozen));
    send_signal(a2.pid(), "-CONT");
    let thawed = Instant::now();
    hears(1, 2);
    println!("freeze: A1 heard A2 again {} ms after SIGCONT", ms(thawed));

    // Killed, then restarted in its namespace: a new life with its sequence from 0, taken at
    // once (not refused as a replay of the old one), and A2 hears A1.
    send_signal(a2.pid(), "-KILL");
    let killed = Instant::now();
    let _ = a2.child.wait();
    lost(1, 2);
    println!("kill: A1 gave A2 up {} ms after SIGKILL", ms(killed));
    let joins_before = probe.status(&status(1)).unwrap()["bus"]["channel"]["joins"]
        .as_u64()
        .unwrap();
    let restarted = Instant::now();
    let _a2 = start_robot_in(port, 2);
    let back = hears(1, 2);
    println!(
        "restart: A1 heard the new A2 {} ms after it was started (its start-up included)",
        ms(restarted)
    );
    hears(2, 1);
    assert!(
        back["bus"]["channel"]["joins"].as_u64() > Some(joins_before),
        "{back}"
    );
    let before = back["bus"]["received"].as_u64().unwrap();
    let v = probe.wait_for(&status(1), Duration::from_secs(5), |v| {
        v["bus"]["received"].as_u64() > Some(before + 5)
    });
    assert_eq!(v["bus"]["rejected_by_kind"]["replayed"], Value::Null, "{v}");
}
