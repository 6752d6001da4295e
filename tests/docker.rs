//! The docker-compose deployment (`deploy/docker/`): a refereed match with every process in its
//! own container on a private bridge network (the team on its multicast group, masquerading off),
//! from an image built FROM scratch here.
//!
//! Needs a Docker engine and docker-compose. Without them the test says so and passes, unless
//! `DYNPUSH_REQUIRE_DOCKER=1` (set by `.ci/run` whenever `docker info` answers) makes it fail.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn docker_available() -> bool {
    let ok = |c: &mut Command| {
        c.stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    ok(Command::new("docker").arg("info")) && ok(Command::new("docker-compose").arg("version"))
}

/// `docker-compose -p NAME -f FILE down` when dropped, whatever happened.
struct Project {
    name: String,
    file: PathBuf,
}

impl Project {
    fn compose(&self) -> Command {
        let mut c = Command::new("docker-compose");
        c.arg("-p").arg(&self.name).arg("-f").arg(&self.file);
        c
    }
}

impl Drop for Project {
    fn drop(&mut self) {
        let _ = self
            .compose()
            .args(["down", "--volumes", "--timeout", "5"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
    }
}

fn build_image(root: &Path) {
    let out = Command::new("bash")
        .arg(root.join("deploy/docker/build-image.sh"))
        .env("DYNPUSH_BIN", env!("CARGO_BIN_EXE_dynpush"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "build-image.sh: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_refereed_match_in_containers_scores() {
    if !docker_available() {
        assert!(
            std::env::var("DYNPUSH_REQUIRE_DOCKER").as_deref() != Ok("1"),
            "DYNPUSH_REQUIRE_DOCKER=1 but docker or docker-compose does not answer"
        );
        eprintln!("skipped: no docker engine or docker-compose here");
        return;
    }
    let root = repo();
    build_image(&root);
    let project = Project {
        name: format!("dynpush-test-{}", std::process::id()),
        file: root.join("deploy/docker/compose.yml"),
    };
    let up_log = std::env::temp_dir().join(format!("{}-up.log", project.name));
    let mut up = project
        .compose()
        .args(["up", "--abort-on-container-exit", "--exit-code-from", "sim"])
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&up_log).unwrap())
        .spawn()
        .unwrap();
    // The match ends by itself 2.5 s after the push is decided (18 s at most); the bound is for
    // a broken deployment, which then fails here instead of hanging.
    // While it plays: a 30 % drop of robot A2's team datagrams in its container, from the
    // host (nft via nsenter, as README says), and zenoh-cli on the live bus from the host.
    let a2 = wait_for_container(&project, "robot-a2");
    let drop = Command::new("bash")
        .arg(root.join("deploy/netns-team.sh"))
        .args(["drop-container", &a2, "30"])
        .output()
        .unwrap();
    assert!(
        drop.status.success(),
        "drop-container: {}",
        String::from_utf8_lossy(&drop.stderr)
    );
    let shares = common::zenoh_cli().map(|cli| read_shares(&cli));
    let deadline = Instant::now() + Duration::from_secs(120);
    let status = loop {
        if let Some(s) = up.try_wait().unwrap() {
            break s;
        }
        if Instant::now() > deadline {
            let _ = up.kill();
            let _ = up.wait();
            panic!("the compose match did not end within 120 s");
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    let logs = |service: &str| {
        let out = project
            .compose()
            .args(["logs", "--no-color", "--no-log-prefix", service])
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let sim_log = logs("sim");
    let up_text = std::fs::read_to_string(&up_log).unwrap_or_default();
    let _ = std::fs::remove_file(&up_log);
    assert!(
        status.success(),
        "compose up / sim exited with {status}:\n{up_text}\n{sim_log}"
    );
    let summary: serde_json::Value = sim_log
        .lines()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no JSON summary from the sim:\n{sim_log}"));
    assert_eq!(summary["goals"], 1, "{summary}");
    assert_eq!(summary["push_successes"], 1, "{summary}");
    assert_eq!(summary["rejected"], 0, "{summary}");
    // The referee ran the match: kick-off, START, and the goal it saw.
    let refbox_log = logs("refbox");
    for cmd in ["\"KICKOFF\"", "\"START\"", "\"GOAL\""] {
        assert!(
            refbox_log.contains(cmd),
            "refbox never sent {cmd}:\n{refbox_log}"
        );
    }
    // Team A's base station was known by its container address and welcomed.
    let bs_log = logs("basestation-a");
    assert!(bs_log.contains("START"), "{bs_log}");
    // The team's shares crossed the containers on the multicast group: each robot heard the
    // other, and A2 measured the drop it was given.
    for (robot, loss) in [("robot-a1", 0.0..0.05), ("robot-a2", 0.12..0.5)] {
        let log = logs(robot);
        let last: serde_json::Value = log
            .lines()
            .rev()
            .find_map(|l| serde_json::from_str(l).ok())
            .unwrap_or_else(|| panic!("no final status from {robot}:\n{log}"));
        let bus = &last["bus"];
        assert!(bus["received"].as_u64() > Some(20), "{robot}: {bus}");
        let rate = bus["loss_rate"].as_f64().unwrap();
        println!(
            "{robot}: received {} shares on the multicast group, measured loss {:.1} %",
            bus["received"],
            100.0 * rate
        );
        assert!(loss.contains(&rate), "{robot} measured loss {rate}: {bus}");
    }
    if let Some(shares) = shares {
        for id in [1, 2] {
            let v = common::share_of(&shares, id)
                .unwrap_or_else(|| panic!("zenoh-cli saw no share of A{id}: {shares}"));
            assert!(v["share"]["pose"].is_array(), "{v}");
        }
    }
}

/// The id of `service`'s container once it runs.
fn wait_for_container(project: &Project, service: &str) -> String {
    let until = Instant::now() + Duration::from_secs(60);
    while Instant::now() < until {
        let out = project
            .compose()
            .args(["ps", "-q", service])
            .output()
            .unwrap();
        let id = String::from_utf8_lossy(&out.stdout).trim().to_string();
        if !id.is_empty() {
            let running = Command::new("docker")
                .args(["inspect", "--format", "{{.State.Running}}", &id])
                .output()
                .unwrap();
            if String::from_utf8_lossy(&running.stdout).trim() == "true" {
                return id;
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("{service} did not start within 60 s");
}

/// Every robot's latest share as JSON, read by zenoh-cli from the host through the sim's
/// endpoint on the compose network (polled until both robots answer, at most 30 s).
fn read_shares(cli: &Path) -> String {
    let until = Instant::now() + Duration::from_secs(30);
    let mut got = String::new();
    while Instant::now() < until {
        got = common::zenoh_cli_shares(cli, "tcp/10.77.0.2:7447");
        if common::share_of(&got, 1).is_some() && common::share_of(&got, 2).is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    got
}
