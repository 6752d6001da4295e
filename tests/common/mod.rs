//! Helpers shared by the integration tests: the binary, the scenario files, and running a
//! networked test inside a private network namespace.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dynpush"))
}

pub fn scenario(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("deploy/scenarios")
        .join(name)
}

/// `dynpush eval --json --scenario FILE ARGS…`: it must succeed; its report.
pub fn eval_json(file: &std::path::Path, args: &[&str]) -> serde_json::Value {
    stdout_json(
        bin()
            .args(["eval", "--json", "--scenario"])
            .arg(file)
            .args(args),
    )
}

/// What `cmd` prints as JSON, once it has succeeded (its stderr in the failure otherwise).
pub fn stdout_json(cmd: &mut Command) -> serde_json::Value {
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The fields of a lab report that say how a run was run, not what it found.
pub const TIMING: [&str; 5] = [
    "wall_time_s",
    "trials_per_s",
    "realtime_factor",
    "threads",
    "realtime_per_core",
];

/// A lab report without its timing fields, at every depth: what a merge must reproduce.
pub fn without_timing(mut v: serde_json::Value) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                for k in TIMING {
                    m.remove(k);
                }
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

/// The trials a lab report counts as failed, over all classes.
pub fn failures_of(report: &serde_json::Value) -> u64 {
    report["failures"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum()
}

static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

const NETNS_ENV: &str = "DYNPUSH_TEST_IN_NETNS";

/// Networked tests run inside a private network namespace (only `lo`, nothing leaves the
/// machine): the test re-executes itself under `unshare -n` and returns `false` in the outer
/// process, `true` inside, where it brings `lo` up first. As root this is a plain network
/// namespace; otherwise a user namespace maps us to root in it.
pub fn in_private_netns(test: &str) -> bool {
    in_namespaces(test, &[])
}

/// The bridge's address in the test's namespace, where the sim and the base stations live.
pub const HOST_ADDR: &str = "10.77.0.254";
/// The robots' namespaces are this prefix and their names (`dp-A1`).
pub const NETNS_PREFIX: &str = "dp-";

/// Like `in_private_netns`, in a private mount namespace too, with one network namespace per
/// name in `hosts` on a bridge (`deploy/netns-team.sh up dp- A1 A2 ...`): the k-th at
/// 10.77.0.k on its `eth0`, this namespace at `HOST_ADDR`. All of it vanishes with the test.
pub fn in_private_hosts(test: &str, hosts: &[&str]) -> bool {
    in_namespaces(test, hosts)
}

/// `deploy/netns-team.sh` with `args`, asserting it succeeded.
pub fn netns_team(args: &[&str]) {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/deploy/netns-team.sh");
    let out = Command::new("bash")
        .arg(script)
        .args(args)
        .output()
        .expect("run deploy/netns-team.sh");
    assert!(
        out.status.success(),
        "netns-team.sh {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn in_namespaces(test: &str, hosts: &[&str]) -> bool {
    if std::env::var_os(NETNS_ENV).is_some() {
        let up = Command::new("ip")
            .args(["link", "set", "lo", "up"])
            .status()
            .expect("run ip");
        assert!(
            up.success(),
            "ip link set lo up failed inside the namespace"
        );
        if !hosts.is_empty() {
            std::fs::create_dir_all("/run/netns").expect("mkdir /run/netns");
            let mounted = Command::new("mount")
                .args(["-t", "tmpfs", "none", "/run/netns"])
                .status()
                .expect("run mount");
            assert!(mounted.success(), "mount a tmpfs on /run/netns");
            let mut args = vec!["up", NETNS_PREFIX];
            args.extend_from_slice(hosts);
            netns_team(&args);
        }
        return true;
    }
    // One networked test at a time: each runs real-time processes that share the two cores.
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let exe = std::env::current_exe().expect("test binary");
    let root = unsafe_geteuid() == 0;
    let mut c = Command::new("unshare");
    if !root {
        c.arg("--map-root-user");
    }
    c.arg("--net");
    if !hosts.is_empty() {
        c.args(["--mount", "--propagation", "private"]);
    }
    c.arg("--")
        .arg(exe)
        .args(["--exact", test, "--nocapture", "--test-threads", "1"])
        .env(NETNS_ENV, "1");
    let out = c.output().expect("run unshare (util-linux)");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{test} inside a private network namespace failed:\n{stdout}\n{stderr}"
    );
    // Shown with --nocapture: what the test measured inside.
    print!("{stdout}");
    assert!(
        stdout.contains("1 passed"),
        "{test} did not run inside the namespace:\n{stdout}\n{stderr}"
    );
    false
}

fn unsafe_geteuid() -> u32 {
    // `id -u` keeps the tests free of unsafe code.
    Command::new("id")
        .arg("-u")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(1)
}

/// True while a process with this pid exists (zombies included: they are not reaped yet).
pub fn pid_alive(pid: u32) -> bool {
    std::path::Path::new(&format!("/proc/{pid}")).exists()
}

/// `dynpush acl DIR` for the 5v5 roster, the router at `router`, with `extra` flags; it must
/// succeed.
pub fn write_acl(dir: &std::path::Path, router: &str, extra: &[&str]) {
    let out = bin()
        .arg("acl")
        .arg(dir)
        .arg("--scenario")
        .arg(scenario("match-5v5.toml"))
        .args(["--router", router])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "dynpush acl: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A TCP port on 127.0.0.1 that was free a moment ago.
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// zenoh-cli (PyPI), the stock tool a team would use: `ZENOH_CLI` names its `zenoh` script, else
/// `zenoh` on PATH. CI installs it into a venv and sets `DYNPUSH_REQUIRE_ZENOH_CLI=1`, so there
/// a missing tool fails the test instead of skipping it.
pub fn zenoh_cli() -> Option<std::path::PathBuf> {
    let candidate = std::env::var_os("ZENOH_CLI")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| "zenoh".into());
    let works = Command::new(&candidate)
        .arg("--help")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if works {
        return Some(candidate);
    }
    assert!(
        std::env::var_os("DYNPUSH_REQUIRE_ZENOH_CLI").is_none(),
        "zenoh-cli is required here but {} does not run",
        candidate.display()
    );
    eprintln!(
        "skipped: zenoh-cli does not run as `{}` (pip install zenoh-cli; ZENOH_CLI names it)",
        candidate.display()
    );
    None
}

/// zenoh-cli as a client of `endpoint` (`tcp/127.0.0.1:7447`), never scouting; its stdout.
pub fn zenoh_cli_run(cli: &std::path::Path, endpoint: &str, args: &[&str]) -> String {
    let out = Command::new(cli)
        .args(["--mode", "client", "--connect", endpoint])
        .args(["--cfg", "scouting/multicast/enabled:false"])
        .args(args)
        .output()
        .expect("run zenoh-cli");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Every robot's latest share of team A, read with zenoh-cli through `endpoint`: one
/// `{key} {json}` line per robot that answered.
pub fn zenoh_cli_shares(cli: &std::path::Path, endpoint: &str) -> String {
    zenoh_cli_run(
        cli,
        endpoint,
        &[
            "get",
            "-s",
            "dynpush/team/A/*/share",
            "--decoder",
            "json",
            "--line",
            "{key} {value}",
        ],
    )
}

/// Robot A`id`'s share in what `zenoh_cli_shares` printed, as JSON (`None`: it did not answer).
pub fn share_of(got: &str, id: u8) -> Option<serde_json::Value> {
    let line = got
        .lines()
        .find(|l| l.starts_with(&format!("dynpush/team/A/{id}/share ")))?;
    Some(serde_json::from_str(line.split_once(' ')?.1).expect("a share as JSON"))
}

/// The parts of a game among a referee's commands, in order.
pub fn game_flow(cmds: &[String]) -> Vec<&str> {
    cmds.iter()
        .map(String::as_str)
        .filter(|c| ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"].contains(c))
        .collect()
}

/// The referee's goals among `cmds` ("GOAL A", "GOAL B"; not "GOALKICK A", which a prefix
/// match counted: a whole game with a goal kick and no goal failed that way).
pub fn goals_given(cmds: &[String]) -> u64 {
    cmds.iter()
        .filter(|c| c.split_whitespace().next() == Some("GOAL"))
        .count() as u64
}

/// The referee's goals for `team` ("GOAL A") among `cmds`.
pub fn goals_for(cmds: &[String], team: &str) -> u64 {
    cmds.iter()
        .filter(|c| {
            let mut w = c.split_whitespace();
            w.next() == Some("GOAL") && w.next() == Some(team)
        })
        .count() as u64
}

/// A Python that imports `module` (`DYNPUSH_PYTHON`, else `python3`); `None` to skip, except
/// where `DYNPUSH_REQUIRE_PYTHON_TOOLS` says CI installed them.
pub fn python_with(module: &str) -> Option<std::path::PathBuf> {
    let py = std::env::var_os("DYNPUSH_PYTHON")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| "python3".into());
    let ok = Command::new(&py)
        .args(["-c", &format!("import {module}")])
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if ok {
        return Some(py);
    }
    assert!(
        std::env::var_os("DYNPUSH_REQUIRE_PYTHON_TOOLS").is_none(),
        "{} cannot import {module}, which CI installs",
        py.display()
    );
    eprintln!(
        "skipped: {} cannot import the PyPI module `{module}` (pip install {module}; \
         DYNPUSH_PYTHON names another interpreter)",
        py.display()
    );
    None
}

/// An HTTP GET on 127.0.0.1 (`None` while nothing answers): the body.
pub fn http_get(port: u16, path: &str) -> Option<String> {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).ok()?;
    s.set_read_timeout(Some(std::time::Duration::from_secs(5)))
        .ok()?;
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n"
    )
    .ok()?;
    let mut out = String::new();
    s.read_to_string(&mut out).ok()?;
    let (head, body) = out.split_once("\r\n\r\n")?;
    head.starts_with("HTTP/1.1 200").then(|| body.to_string())
}

/// Polls `f` every 100 ms until it gives `Some`, for at most `secs`.
pub fn poll<T>(secs: f64, mut f: impl FnMut() -> Option<T>) -> Option<T> {
    let until = std::time::Instant::now() + std::time::Duration::from_secs_f64(secs);
    while std::time::Instant::now() < until {
        if let Some(v) = f() {
            return Some(v);
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    None
}

/// Kills a child by its pid and reaps it.
pub fn kill(child: &mut std::process::Child) {
    let _ = child.kill();
    let _ = child.wait();
}

/// Validates `doc` against the JSON `schema` file with the PyPI `jsonschema` (skipped, and
/// said so, without it); panics with the validator's message when it does not conform.
pub fn assert_conforms(doc: &serde_json::Value, schema: &std::path::Path) {
    let Some(py) = python_with("jsonschema") else {
        return;
    };
    let file = std::env::temp_dir().join(format!(
        "dynpush-doc-{}-{}.json",
        std::process::id(),
        schema
            .file_stem()
            .map_or("doc".into(), |s| s.to_string_lossy())
    ));
    std::fs::write(&file, doc.to_string()).unwrap();
    let out = Command::new(py)
        .args([
            "-c",
            "import json, sys, jsonschema; \
             jsonschema.validate(json.load(open(sys.argv[1])), json.load(open(sys.argv[2])))",
        ])
        .arg(&file)
        .arg(schema)
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&file);
    assert!(
        out.status.success(),
        "{} does not conform to {}: {}",
        doc,
        schema.display(),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Validates `doc` against the schema `dynpush schema NAME` prints (its own types').
pub fn assert_conforms_to(doc: &serde_json::Value, name: &str) {
    let out = bin().args(["schema", name]).output().unwrap();
    assert!(out.status.success(), "dynpush schema {name}");
    let path =
        std::env::temp_dir().join(format!("dynpush-{}-{name}.schema.json", std::process::id()));
    std::fs::write(&path, &out.stdout).unwrap();
    assert_conforms(doc, &path);
    let _ = std::fs::remove_file(&path);
}
