//! The docker-compose deployment (`deploy/docker/`): a refereed match with every process in its
//! own container on a private bridge network (the team on its multicast group, masquerading off),
//! from an image built FROM scratch here; and a whole 5v5 game (`compose-5v5.yml`), each team
//! on its own team network.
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

/// Every project these tests start is named `dynpush-test[-kind]-{pid}`: the sweep below knows
/// them by it.
const PROJECT_PREFIX: &str = "dynpush-test";

/// Whether `project` is one of these tests' projects (`dynpush-test[-kind]-{pid}`).
fn is_test_project(project: &str) -> bool {
    project
        .strip_prefix(PROJECT_PREFIX)
        .and_then(|rest| rest.rsplit('-').next())
        .is_some_and(|pid| pid.parse::<u32>().is_ok())
}

impl Project {
    fn new(kind: Option<&str>, file: PathBuf) -> Self {
        let pid = std::process::id();
        let name = match kind {
            Some(k) => format!("{PROJECT_PREFIX}-{k}-{pid}"),
            None => format!("{PROJECT_PREFIX}-{pid}"),
        };
        Project { name, file }
    }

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
        sweep_networks(|project| project == self.name);
    }
}

fn docker_text(args: &[&str]) -> Option<String> {
    let out = Command::new("docker")
        .args(args)
        .stderr(Stdio::null())
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The compose projects of these tests (`PROJECT_PREFIX`) that have a running container on
/// this engine. The engine may be shared with another checkout's run, even from another
/// container whose processes this one cannot see, so a container's state is what tells whether
/// its project is alive, not a pid.
fn running_projects() -> Vec<String> {
    let list = docker_text(&[
        "ps",
        "--filter",
        "label=com.docker.compose.project",
        "--format",
        "{{.Label \"com.docker.compose.project\"}}",
    ])
    .unwrap_or_default();
    let mut projects: Vec<String> = list
        .lines()
        .filter(|p| is_test_project(p))
        .map(str::to_string)
        .collect();
    projects.sort();
    projects.dedup();
    projects
}

/// Waits (at most 15 min, a whole other run's pair of games) until no other run of these tests
/// has its containers up: the projects' networks have fixed subnets, so two at once would
/// overlap, and they would share the host's two cores besides.
fn wait_for_other_runs() {
    let until = Instant::now() + Duration::from_secs(900);
    let mut said = false;
    loop {
        let busy = running_projects();
        if busy.is_empty() {
            return;
        }
        assert!(
            Instant::now() < until,
            "another run's compose projects still run after 15 min: {busy:?}"
        );
        if !said {
            eprintln!("waiting for another run's compose projects to end: {busy:?}");
            said = true;
        }
        std::thread::sleep(Duration::from_secs(1));
    }
}

/// Removes the networks of the compose projects `owned` names that have no running container
/// (an interrupted run's, or this run's own after `down`). An engine can keep a network after
/// `down` with an endpoint whose container is gone ("has active endpoints"); a later test's
/// subnet then overlaps it and its project cannot start. Such an endpoint, and a stopped
/// container left behind, are removed by force first. Only these tests' projects are touched,
/// and never one whose containers run.
fn sweep_networks(owned: impl Fn(&str) -> bool) {
    let Some(list) = docker_text(&[
        "network",
        "ls",
        "--filter",
        "label=com.docker.compose.project",
        "--format",
        "{{.Name}} {{.Label \"com.docker.compose.project\"}}",
    ]) else {
        return;
    };
    let running = running_projects();
    for (network, project) in list.lines().filter_map(|l| l.split_once(' ')) {
        if !is_test_project(project) || !owned(project) || running.iter().any(|r| r == project) {
            continue;
        }
        let label = format!("label=com.docker.compose.project={project}");
        let stopped = docker_text(&["ps", "-aq", "--filter", &label]).unwrap_or_default();
        for container in stopped.split_whitespace() {
            let _ = docker_text(&["rm", "-f", container]);
        }
        let endpoints = docker_text(&[
            "network",
            "inspect",
            "--format",
            "{{range .Containers}}{{.Name}} {{end}}",
            network,
        ])
        .unwrap_or_default();
        for endpoint in endpoints.split_whitespace() {
            let _ = docker_text(&["network", "disconnect", "--force", network, endpoint]);
        }
        if docker_text(&["network", "rm", network]).is_none() {
            eprintln!("could not remove the leftover network {network}");
        }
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

/// The repository with the image built, or `None` (the test is skipped) without docker.
fn docker_ready() -> Option<PathBuf> {
    if !docker_available() {
        assert!(
            std::env::var("DYNPUSH_REQUIRE_DOCKER").as_deref() != Ok("1"),
            "DYNPUSH_REQUIRE_DOCKER=1 but docker or docker-compose does not answer"
        );
        eprintln!("skipped: no docker engine or docker-compose here");
        return None;
    }
    // What an earlier run of these tests left on this engine (an interrupted run, or an
    // endpoint the engine kept): its subnets would overlap this run's. Another run still
    // playing (another checkout's, maybe from another container on a shared engine) is waited
    // for, never touched.
    wait_for_other_runs();
    sweep_networks(|_| true);
    let root = repo();
    build_image(&root);
    Some(root)
}

impl Project {
    /// `compose up` until `service` exits (it ends the match), in the background.
    fn up(&self, service: &str, env: &[(&str, &str)]) -> Up {
        wait_for_other_runs();
        sweep_networks(|project| project != self.name);
        let log = std::env::temp_dir().join(format!("{}-up.log", self.name));
        let child = self
            .compose()
            .args([
                "up",
                "--abort-on-container-exit",
                "--exit-code-from",
                service,
            ])
            .envs(env.iter().copied())
            .stdout(Stdio::null())
            .stderr(std::fs::File::create(&log).unwrap())
            .spawn()
            .unwrap();
        Up { child, log }
    }

    fn logs(&self, service: &str) -> String {
        let out = self
            .compose()
            .args(["logs", "--no-color", "--no-log-prefix", service])
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// A whole game (`compose up` until the RefBox emulator exits, with `env`): it must end
    /// well within 240 s and at the referee's END_GAME; the referee's summary.
    fn play_game(&self, env: &[(&str, &str)]) -> serde_json::Value {
        let (status, up_text) = self.up("refbox", env).wait(Duration::from_secs(240));
        assert!(
            status.success(),
            "compose up / refbox exited with {status}:\n{up_text}"
        );
        // The emulator logs every message as a JSON line too: its summary is the last with a
        // phase.
        let log = self.logs("refbox");
        let referee = log
            .lines()
            .rev()
            .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
            .find(|v| v.get("phase").is_some())
            .unwrap_or_else(|| panic!("no summary from the refbox:\n{log}"));
        assert_eq!(referee["phase"], "EndGame", "{referee}");
        referee
    }

    /// The last line of `service`'s log that is JSON: the summary a process prints as it stops.
    fn last_json(&self, service: &str) -> serde_json::Value {
        let log = self.logs(service);
        log.lines()
            .rev()
            .find_map(|l| serde_json::from_str(l).ok())
            .unwrap_or_else(|| panic!("no JSON from {service}:\n{log}"))
    }
}

/// A running `compose up` and where its output goes.
struct Up {
    child: std::process::Child,
    log: PathBuf,
}

impl Up {
    /// Its exit and output, once it ends within `bound` (a broken deployment fails here
    /// instead of hanging).
    fn wait(mut self, bound: Duration) -> (std::process::ExitStatus, String) {
        let deadline = Instant::now() + bound;
        let status = loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                break s;
            }
            if Instant::now() > deadline {
                let _ = self.child.kill();
                let _ = self.child.wait();
                panic!("the compose match did not end within {bound:?}");
            }
            std::thread::sleep(Duration::from_millis(200));
        };
        let text = std::fs::read_to_string(&self.log).unwrap_or_default();
        let _ = std::fs::remove_file(&self.log);
        (status, text)
    }
}

/// The two compose projects share the image and the host's CPU, so they run one after the
/// other, in this order: run right after the 5v5 project's teardown, the drill was seen (twice in
/// three runs on a 2-core VM) to miss its push in its 18 s, its sim's loop late by a millisecond
/// at the median; run first, it held every time.
#[test]
fn a_refereed_drill_and_then_a_5v5_game_run_in_containers() {
    let Some(root) = docker_ready() else {
        return;
    };
    a_refereed_match_in_containers_scores(&root);
    a_5v5_game_in_containers_runs_both_halves_to_its_end(&root);
    a_5v5_game_in_containers_plays_through_a_router_with_access_control(&root);
}

fn a_refereed_match_in_containers_scores(root: &Path) {
    let project = Project::new(None, root.join("deploy/docker/compose.yml"));
    let up = project.up("sim", &[]);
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
    let (status, up_text) = up.wait(Duration::from_secs(120));
    let logs = |service: &str| project.logs(service);
    let sim_log = logs("sim");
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

fn a_5v5_game_in_containers_runs_both_halves_to_its_end(root: &Path) {
    let project = Project::new(Some("5v5"), root.join("deploy/docker/compose-5v5.yml"));
    // Two halves of 15 s and their stoppages; the bound is for a broken deployment.
    // Each team's shares and referee frames sealed with its own secret, passed by environment.
    let secrets = [
        "5v5 compose team A secret 0001",
        "5v5 compose team B secret 0002",
    ];
    let referee = project.play_game(&[
        ("HALF_S", "15"),
        ("DYNPUSH_TEAM_KEY_A", secrets[0]),
        ("DYNPUSH_TEAM_KEY_B", secrets[1]),
    ]);
    let cmds: Vec<String> = serde_json::from_value(referee["commands"].clone()).unwrap();
    let flow = common::game_flow(&cmds);
    assert_eq!(
        flow,
        ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"],
        "{cmds:?}"
    );
    let score = referee["score"].as_array().expect("a final score");
    let goals = common::goals_given(&cmds);
    assert_eq!(
        score.iter().filter_map(|g| g.as_u64()).sum::<u64>(),
        goals,
        "{referee}"
    );
    let refused = referee["rejected"]
        .as_object()
        .expect("the refbox's counts");
    assert!(
        refused.values().all(|n| n.as_u64() == Some(0)),
        "{refused:?}"
    );
    // Both base stations were known by their addresses and relayed the game.
    for bs in ["basestation-a", "basestation-b"] {
        assert!(
            project.logs(bs).contains("END_GAME"),
            "{bs} never relayed END_GAME"
        );
    }
    // Every robot's motion loop ran the game with its team's key, and each heard its four
    // teammates on its own team's group, nothing rejected.
    for (team, secret) in ["a", "b"].into_iter().zip(secrets) {
        let key = dynpush::proto::TeamKey::from_secret(secret.as_bytes()).unwrap();
        for id in 1..=5 {
            let robot = format!("robot-{team}{id}");
            let last = project.last_json(&robot);
            assert_eq!(
                last["team_key"].as_str(),
                Some(key.id_hex().as_str()),
                "{robot} did not run with its team's key"
            );
            let (motion, bus) = (&last["motion"], &last["bus"]);
            assert!(motion["ticks"].as_u64() > Some(20_000), "{robot}: {motion}");
            assert!(bus["received"].as_u64() > Some(100), "{robot}: {bus}");
            assert_eq!(bus["rejected"].as_u64(), Some(0), "{robot}: {bus}");
            // Heard from all four teammates during the game (at the end some may be gone
            // already: compose stops everyone at once).
            assert_eq!(
                bus["peers"].as_array().map(Vec::len),
                Some(4),
                "{robot}: {bus}"
            );
        }
    }
    println!(
        "compose 5v5: score {score:?}, {} referee commands",
        cmds.len()
    );
}

/// `compose-5v5-acl.yml`: the same game, every process a client of one zenoh router that lets
/// each publish only its own keys, on credentials `dynpush acl` wrote for this run.
fn a_5v5_game_in_containers_plays_through_a_router_with_access_control(root: &Path) {
    let project = Project::new(
        Some("5v5acl"),
        root.join("deploy/docker/compose-5v5-acl.yml"),
    );
    let acl = std::env::temp_dir().join(format!("dynpush-compose-acl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&acl);
    common::write_acl(&acl, "tcp/10.89.0.4:7447", &["--mounted-at", "/acl"]);
    let acl_dir = acl.display().to_string();
    project.play_game(&[("HALF_S", "10"), ("DYNPUSH_ACL_DIR", &acl_dir)]);
    // The robots played on what came through the router: their sensor frames, their
    // teammates' shares on the team group, the referee's commands relayed by the base station.
    for robot in ["robot-a1", "robot-b5"] {
        let last = project.last_json(robot);
        assert!(
            last["motion"]["ticks"].as_u64() > Some(10_000),
            "{robot}: {last}"
        );
        assert_eq!(
            last["referee_mode"], "stand",
            "{robot} after END_GAME: {last}"
        );
    }
    // The router took the whole game in and, everyone keeping to its own keys, refused nothing.
    let router = project.last_json("router");
    assert!(router["received"].as_u64() > Some(100_000), "{router}");
    assert_eq!(router["denied"], serde_json::json!({}), "{router}");
    std::fs::remove_dir_all(&acl).unwrap();
    println!("compose 5v5 with access control: router {router}");
}
