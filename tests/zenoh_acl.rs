//! Zenoh's own access control (`dynpush acl`, `dynpush router`, `match --zenoh-acl`): a process
//! with a robot's credentials tries every publication a robot may not make, and none reaches
//! anyone; strangers and wrong passwords get no session at all; a whole drill plays through
//! the router.

mod common;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Duration;

#[path = "common/bus.rs"]
mod bus;

use bus::{send_signal, Kid};
use common::{bin, free_port, in_private_netns, scenario, write_acl};
use serde_json::Value;
use zenoh::Wait;

type Lines = std::io::Lines<BufReader<std::process::ChildStdout>>;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dynpush-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// `dynpush acl DIR` for the 5v5 roster and a router on `port`; then the router, once ready.
/// Its stdout's lines go back through the returned reader.
fn router(dir: &Path, port: u16) -> (Kid, Lines) {
    write_acl(dir, &format!("tcp/127.0.0.1:{port}"), &[]);
    let mut child = bin()
        .arg("router")
        .arg("--zenoh")
        .arg(dir.join("router.json5"))
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let first = lines.next().expect("router output").unwrap();
    assert!(first.contains(": ready"), "{first}");
    (Kid { child }, lines)
}

/// The router stopped (SIGTERM, as a match stops it): the summary it printed last.
fn router_summary(mut router: Kid, out: Lines) -> Value {
    send_signal(router.pid(), "-TERM");
    assert!(router.child.wait().unwrap().success());
    let last = out
        .map_while(Result::ok)
        .last()
        .expect("the router's summary");
    serde_json::from_str(&last).unwrap()
}

async fn open_as(dir: &Path, user: &str) -> zenoh::Result<zenoh::Session> {
    let cfg = zenoh::Config::from_file(dir.join(format!("{user}.json5")))?;
    zenoh::open(cfg).await
}

const FORGED: &[u8] = b"forged";

/// Every put robot A2 has no right to: a teammate's share and wheels, both teams' referee,
/// the sim's sensor frames and world, the referee's ball placement.
const FORBIDDEN_PUTS: [&str; 8] = [
    "dynpush/team/A/1/share",
    "dynpush/sim/A/1/cmd",
    "dynpush/team/A/referee",
    "dynpush/team/B/referee",
    "dynpush/sim/A/1/vision",
    "dynpush/sim/A/2/vision",
    "dynpush/sim/world",
    "dynpush/sim/place",
];

/// A queryable on `key` that answers `who`, declared by session `s`.
async fn answer_as(
    s: &zenoh::Session,
    key: &'static str,
    who: &'static str,
) -> zenoh::query::Queryable<()> {
    s.declare_queryable(key)
        .callback(move |q: zenoh::query::Query| {
            let _ = q.reply(key, who).wait();
        })
        .await
        .unwrap()
}

/// Every answer `s` gets to a query on `key`, as text.
async fn answers(s: &zenoh::Session, key: &str) -> Vec<String> {
    let replies = s.get(key).timeout(Duration::from_secs(5)).await.unwrap();
    let mut got = Vec::new();
    while let Ok(r) = replies.recv_async().await {
        let s = r.result().expect("a reply, not an error");
        got.push(String::from_utf8_lossy(&s.payload().to_bytes()).into_owned());
    }
    got
}

#[test]
fn a_robot_cannot_speak_as_a_teammate_the_referee_or_the_sim_and_strangers_get_no_session() {
    if !in_private_netns(
        "a_robot_cannot_speak_as_a_teammate_the_referee_or_the_sim_and_strangers_get_no_session",
    ) {
        return;
    }
    let dir = temp_dir("acl-test");
    let port = free_port();
    let (router, router_out) = router(&dir, port);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    rt.block_on(async {
        // A1 listens to everything, as any robot or watcher may.
        let a1 = open_as(&dir, "robot-A1").await.unwrap();
        let sub = a1.declare_subscriber("dynpush/**").await.unwrap();
        let tokens = a1
            .liveliness()
            .declare_subscriber("dynpush/team/**")
            .await
            .unwrap();
        let a2 = open_as(&dir, "robot-A2").await.unwrap();
        let watcher = open_as(&dir, "watcher").await.unwrap();
        let sim = open_as(&dir, "sim").await.unwrap();
        let base = open_as(&dir, "basestation-A").await.unwrap();
        // The declarations' way through the router, before anyone puts: each allowed
        // process's own liveliness token is seen once it has come through.
        let _sim_status = answer_as(&sim, "dynpush/sim/status", "sim").await;
        let _forged_status = answer_as(&a2, "dynpush/sim/status", "forged").await;
        // The referee's current mode, for a robot that starts late: the base station's to
        // answer, not a robot's.
        let _base_referee = answer_as(&base, "dynpush/team/A/referee", "base").await;
        let _forged_referee = answer_as(&a2, "dynpush/team/A/referee", "forged").await;
        let _forged_token = a2
            .liveliness()
            .declare_token("dynpush/team/A/1/alive")
            .await
            .unwrap();
        let _own_token = a2
            .liveliness()
            .declare_token("dynpush/team/A/2/alive")
            .await
            .unwrap();
        let t = tokio::time::timeout(Duration::from_secs(10), tokens.recv_async())
            .await
            .expect("A2's own token")
            .unwrap();
        assert_eq!(
            t.key_expr().as_str(),
            "dynpush/team/A/2/alive",
            "a token on a teammate's key came through first"
        );

        for key in FORBIDDEN_PUTS {
            a2.put(key, FORGED).await.unwrap();
            watcher.put(key, FORGED).await.unwrap();
        }
        // What may pass: the sim's frame, the base station's command, A2's own share; A2's
        // comes after its forged puts on the same link, so they had their chance to arrive
        // (the watcher's, which may put nothing, are in the router's count below).
        sim.put("dynpush/sim/A/1/vision", b"sim".as_slice())
            .await
            .unwrap();
        base.put("dynpush/team/A/referee", b"base".as_slice())
            .await
            .unwrap();
        watcher
            .put("dynpush/team/A/2/share", b"watcher-done".as_slice())
            .await
            .unwrap();
        a2.put("dynpush/team/A/2/share", b"a2-done".as_slice())
            .await
            .unwrap();
        let mut got: Vec<(String, Vec<u8>)> = Vec::new();
        let has = |got: &[(String, Vec<u8>)], p: &[u8]| got.iter().any(|(_, x)| x == p);
        while !(has(&got, b"a2-done") && has(&got, b"sim") && has(&got, b"base")) {
            let s = tokio::time::timeout(Duration::from_secs(10), sub.recv_async())
                .await
                .unwrap_or_else(|_| panic!("A2's own share never came; got {got:?}"))
                .unwrap();
            got.push((s.key_expr().to_string(), s.payload().to_bytes().to_vec()));
        }
        let forged: Vec<_> = got.iter().filter(|(_, p)| p == FORGED).collect();
        assert!(forged.is_empty(), "forged puts came through: {forged:?}");
        assert!(
            !got.iter().any(|(_, p)| p == b"watcher-done"),
            "a watcher put on a robot's key: {got:?}"
        );

        // The sim's status has one answer, the sim's: A2's queryable never got declared.
        assert_eq!(
            answers(&a1, "dynpush/sim/status").await,
            ["sim"],
            "answers to the sim's status"
        );
        assert_eq!(
            answers(&a1, "dynpush/team/A/referee").await,
            ["base"],
            "answers to the referee's current mode"
        );

        // Strangers: no credentials, a wrong password.
        let mut stranger = zenoh::Config::from_file(dir.join("robot-A1.json5")).unwrap();
        stranger
            .insert_json5("transport/auth/usrpwd", "{}")
            .unwrap();
        // Refused at once, not after the configs' 10 s of retrying.
        stranger.insert_json5("connect/timeout_ms", "0").unwrap();
        assert!(zenoh::open(stranger).await.is_err(), "a stranger got in");
        let mut wrong = zenoh::Config::from_file(dir.join("robot-A1.json5")).unwrap();
        wrong
            .insert_json5("transport/auth/usrpwd/password", "\"guess\"")
            .unwrap();
        wrong.insert_json5("connect/timeout_ms", "0").unwrap();
        assert!(zenoh::open(wrong).await.is_err(), "a wrong password got in");
        for s in [a1, a2, watcher, sim, base] {
            s.close().await.unwrap();
        }
    });
    drop(rt);

    // The router's own count of what it refused, printed as it stops.
    let v = router_summary(router, router_out);
    let denied = |k: &str| v["denied"][k].as_u64().unwrap_or(0);
    // A2's and the watcher's forbidden puts, and the watcher's on A2's key.
    assert!(denied("put") > 2 * FORBIDDEN_PUTS.len() as u64, "{v}");
    assert!(
        denied("declare") >= 3,
        "the two queryables and the token: {v}"
    );
    assert!(v["received"].as_u64().unwrap() > 0, "{v}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_drill_plays_through_the_router_with_each_process_on_its_own_credentials() {
    if !in_private_netns(
        "a_drill_plays_through_the_router_with_each_process_on_its_own_credentials",
    ) {
        return;
    }
    let out = bin()
        .args([
            "match",
            "--zenoh-acl",
            "--port",
            "0",
            "--no-view",
            "--json",
            "--scenario",
        ])
        .arg(scenario("push-no-obstacles.toml"))
        .output()
        .expect("run dynpush match");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    common::assert_conforms_to(&v, "match-summary");
    assert_eq!(v["score"], serde_json::json!([1, 0]), "{v}");
    for r in v["robots"].as_array().unwrap() {
        assert!(r["bus"]["received"].as_u64().unwrap() > 10, "{r}");
    }
    // Nobody in the match tried what it may not: the router refused nothing.
    let router = &v["zenoh_router"];
    assert!(router["received"].as_u64().unwrap() > 1000, "{v}");
    let refused: u64 = router["denied"]
        .as_object()
        .unwrap()
        .values()
        .map(|n| n.as_u64().unwrap())
        .sum();
    assert_eq!(refused, 0, "{router}");
    assert!(
        v["children"]
            .as_array()
            .unwrap()
            .iter()
            .any(|c| c["name"] == "router" && c["exit"] == 0),
        "{v}"
    );
    // The credentials were for that match only.
    assert!(!stderr.contains("password"), "{stderr}");
}

#[test]
fn the_stock_zenoh_tool_reads_with_a_watchers_credentials_and_may_not_put() {
    if !in_private_netns("the_stock_zenoh_tool_reads_with_a_watchers_credentials_and_may_not_put") {
        return;
    }
    let Some(cli) = common::zenoh_cli() else {
        println!("zenoh-cli not installed: skipped (CI installs it)");
        return;
    };
    let dir = temp_dir("acl-cli");
    let port = free_port();
    let (router, router_out) = router(&dir, port);
    // A robot daemon as the router's client, on its own credentials.
    let mut robot = bin()
        .args(["robot", "--team", "A", "--id", "1", "--scenario"])
        .arg(scenario("push-no-obstacles.toml"))
        .arg("--zenoh")
        .arg(dir.join("robot-A1.json5"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let err = BufReader::new(robot.stderr.take().unwrap());
    let robot = Kid { child: robot };
    let mut err = err.lines();
    assert!(
        err.by_ref()
            .map_while(Result::ok)
            .any(|l| l.contains(": up (")),
        "the robot never came up"
    );
    std::thread::spawn(move || err.for_each(drop));
    let tool = |args: &[&str]| {
        std::process::Command::new(&cli)
            .arg("--config")
            .arg(dir.join("watcher.json5"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = tool(&["liveliness", "get", "-k", "dynpush/**", "-t", "2"]);
    let listed = String::from_utf8_lossy(&out.stdout);
    assert!(listed.contains("dynpush/team/A/1/alive"), "{listed}");
    let out = tool(&[
        "get",
        "-s",
        "dynpush/team/A/1/status",
        "--decoder",
        "json",
        "--line",
        "{value}",
    ]);
    let status: Value =
        serde_json::from_slice(out.stdout.split(|&b| b == b'\n').next().unwrap_or_default())
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    assert_eq!(status["name"], "A1", "{status}");
    // The watcher may read, not speak as the referee.
    let out = tool(&["put", "-k", "dynpush/team/A/referee", "-v", "junk"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Without credentials the tool gets no session.
    let out = std::process::Command::new(&cli)
        .args([
            "--mode",
            "client",
            "--connect",
            &format!("tcp/127.0.0.1:{port}"),
        ])
        .args(["--cfg", "scouting/multicast/enabled:false"])
        .args(["get", "-s", "dynpush/**/status"])
        .output()
        .unwrap();
    assert!(!out.status.success(), "a stranger read the status");
    drop(robot);
    let v = router_summary(router, router_out);
    assert_eq!(v["denied"]["put"], 1, "the watcher's put: {v}");
    std::fs::remove_dir_all(&dir).unwrap();
}
