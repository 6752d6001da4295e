//! The live view in a real browser (issue 13): headless Chromium loads the page against a
//! running match; what the page reports it drew is checked against the ground truth recorded
//! in the same match, and its score against the referee's. The replay's controls are driven
//! over the page's own WebSocket.

mod common;

use std::collections::HashMap;
use std::process::{Command, Stdio};

use common::{bin, free_port, http_get, in_private_netns, kill, poll, scenario};
use serde_json::Value;

/// Debian's chromium, or `None` to skip (CI installs it and sets DYNPUSH_REQUIRE_CHROMIUM).
fn chromium() -> Option<String> {
    let found = ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|c| {
            Command::new(c)
                .arg("--version")
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
        });
    assert!(
        found.is_some() || std::env::var_os("DYNPUSH_REQUIRE_CHROMIUM").is_none(),
        "chromium is required here but is not installed"
    );
    if found.is_none() {
        eprintln!("skipped: no headless Chromium here (Debian: apt-get install chromium)");
    }
    found.map(str::to_string)
}

fn headless(browser: &str, url: &str, profile: &std::path::Path) -> std::process::Child {
    Command::new(browser)
        .args([
            "--headless=new",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--window-size=1400,800",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(url)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start chromium")
}

#[test]
fn the_page_shows_the_robots_where_the_sim_has_them_and_the_score_the_referee_gave() {
    let Some(browser) = chromium() else { return };
    if !in_private_netns(
        "the_page_shows_the_robots_where_the_sim_has_them_and_the_score_the_referee_gave",
    ) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dynpush-view-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("drill.mcap");
    let port = free_port();
    let mut game = bin()
        .args([
            "match",
            "--port",
            "0",
            "--full",
            "--duration",
            "14",
            "--json",
        ])
        .args(["--view", &format!("127.0.0.1:{port}")])
        .arg("--scenario")
        .arg(scenario("push-no-obstacles.toml"))
        .arg("--record")
        .arg(&file)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start dynpush match");
    // The view answers once the robots are on the bus.
    let up = poll(30.0, || {
        let f: Value = serde_json::from_str(&http_get(port, "/frame")?).ok()?;
        (f["robots"].as_array()?.len() == 2).then_some(())
    });
    assert!(up.is_some(), "the view never showed two robots");
    let mut page = headless(
        &browser,
        &format!("http://127.0.0.1:{port}/?select=A2"),
        &dir.join("profile"),
    );
    // Every report the page sends while the match runs.
    let mut reports: Vec<Value> = Vec::new();
    let mut last_count = 0;
    let mut stream = Value::Null;
    while game.try_wait().unwrap().is_none() {
        if let Some(r) =
            http_get(port, "/report").and_then(|b| serde_json::from_str::<Value>(&b).ok())
        {
            if r["count"].as_u64().unwrap_or(0) > last_count {
                last_count = r["count"].as_u64().unwrap();
                reports.push(r["last"].clone());
            }
            stream = r["stream"].clone();
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    kill(&mut page);
    let out = game.wait_with_output().unwrap();
    let summary: Value = serde_json::from_slice(&out.stdout).expect("match summary");
    assert!(
        reports.len() >= 5,
        "the page reported {} times",
        reports.len()
    );
    // The page drew the stream at its rate (25 frames a second): counted against the sim's own
    // clock, the world time the frames showed, not the wall clock of this busy machine.
    let drawn = |r: &Value| (r["frames"].as_u64(), r["sim_t_us"].as_u64());
    let (Some((Some(f0), Some(t0))), Some((Some(f1), Some(t1)))) =
        (reports.first().map(drawn), reports.last().map(drawn))
    else {
        panic!("reports without frames or world time: {reports:?}");
    };
    let per_sim_s = (f1 - f0) as f64 / ((t1 - t0) as f64 * 1e-6);
    assert!(
        per_sim_s >= 20.0,
        "{per_sim_s:.1} frames a simulated second; {stream}"
    );
    assert!(f1 > 100, "{:?}", reports.last());

    // Ground truth from the recording, by world time.
    let rec = dynpush::record::Recording::open(&file).unwrap();
    let mut truth: HashMap<u64, Value> = HashMap::new();
    for m in rec
        .messages
        .iter()
        .filter(|m| rec.topic(m) == "dynpush/sim/world")
    {
        let v: Value = serde_json::from_slice(&m.data).unwrap();
        truth.insert(v["body"]["t_us"].as_u64().unwrap(), v["body"].clone());
    }
    let mut checked = 0;
    for r in &reports {
        let Some(w) = r["sim_t_us"].as_u64().and_then(|t| truth.get(&t)) else {
            continue;
        };
        let (cw, ch) = (
            r["canvas"][0].as_f64().unwrap(),
            r["canvas"][1].as_f64().unwrap(),
        );
        // The MSL 2014 field with its 1 m run-off, fitted to the canvas, +y to the right.
        let s = (cw / 20.0).min(ch / 14.0);
        for d in r["robots"].as_array().unwrap() {
            let t = w["robots"]
                .as_array()
                .unwrap()
                .iter()
                .find(|t| t["team"] == d["team"] && t["id"] == d["id"])
                .expect("a drawn robot the sim has");
            let (x, y) = (t["x_m"].as_f64().unwrap(), t["y_m"].as_f64().unwrap());
            let (px, py) = (cw / 2.0 + y * s, ch / 2.0 - x * s);
            assert!((d["px"].as_f64().unwrap() - px).abs() < 0.5, "{d} vs {t}");
            assert!((d["py"].as_f64().unwrap() - py).abs() < 0.5, "{d} vs {t}");
            checked += 1;
        }
    }
    assert!(
        checked >= 6,
        "only {checked} robots matched a recorded ground truth"
    );

    // The score on the page follows the referee's goals.
    let goals = summary["goals"].as_u64().unwrap();
    let texts: Vec<&str> = reports
        .iter()
        .filter_map(|r| r["score_text"].as_str())
        .collect();
    assert!(
        texts.first().is_some_and(|t| t.contains("A 0 – 0 B")),
        "{texts:?}"
    );
    if goals > 0 {
        let i = texts
            .iter()
            .position(|t| t.contains("A 1 – 0 B"))
            .unwrap_or_else(|| panic!("{texts:?}"));
        assert!(
            texts[i..].iter().all(|t| !t.contains("A 0 – 0 B")),
            "{texts:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_replay_pauses_steps_seeks_and_plays() {
    use tungstenite::{connect, Message};
    if !in_private_netns("the_replay_pauses_steps_seeks_and_plays") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dynpush-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("trial.mcap");
    let scn = dynpush::scenario::ScenarioFile::load(&scenario("push-two-obstacles.toml")).unwrap();
    dynpush::lab::record_trial(
        &scn,
        0,
        scn.seed,
        &dynpush::sim::RunOptions::default(),
        std::fs::File::create(&file).unwrap(),
    )
    .unwrap();
    let port = free_port();
    let mut replay = bin()
        .arg("replay")
        .arg(&file)
        .args(["--view", &format!("127.0.0.1:{port}"), "--paused"])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let frame = || -> Option<Value> { serde_json::from_str(&http_get(port, "/frame")?).ok() };
    let first = poll(20.0, || frame().filter(|f| f["view"]["mode"] == "replay"))
        .expect("the replay's view");
    let v = &first["view"];
    let (start, end) = (
        v["start_ns"].as_u64().unwrap(),
        v["end_ns"].as_u64().unwrap(),
    );
    assert_eq!(v["paused"], true);
    assert_eq!(v["at_ns"].as_u64(), Some(start));
    let (mut ws, _) = connect(format!("ws://127.0.0.1:{port}/ws")).expect("the page's WebSocket");
    let at = |f: &Value| f["view"]["at_ns"].as_u64().unwrap();
    // Paused, it stays: the next ten frames the page is streamed (0.4 s of ticks) all show
    // the start.
    for _ in 0..10 {
        let Message::Text(t) = ws.read().expect("a frame") else {
            continue;
        };
        let f: Value = serde_json::from_str(t.as_str()).unwrap();
        assert_eq!(at(&f), start, "a paused replay moved");
    }
    let mut send = |c: &str| ws.send(Message::text(c.to_string())).unwrap();
    // A step moves to the next ground truth (10 ms on) and stays paused.
    send(r#"{"control":"step"}"#);
    let stepped = poll(5.0, || frame().filter(|f| at(f) > start)).expect("a step");
    assert!(
        at(&stepped) - start <= 10_000_000,
        "{}",
        at(&stepped) - start
    );
    assert_eq!(stepped["view"]["paused"], true);
    // Seek forward to the middle, then back to a tenth: the picture is rebuilt from the start.
    send(r#"{"control":"seek","fraction":0.5}"#);
    let mid = start + (end - start) / 2;
    let f = poll(5.0, || frame().filter(|f| at(f).abs_diff(mid) < 1_000_000)).expect("a seek");
    let seen_mid = f["messages"].as_u64().unwrap();
    send(r#"{"control":"seek","fraction":0.1}"#);
    let tenth = start + (end - start) / 10;
    let f = poll(5.0, || {
        frame().filter(|f| at(f).abs_diff(tenth) < 1_000_000)
    })
    .expect("a seek back");
    assert!(f["messages"].as_u64().unwrap() < seen_mid, "{f}");
    // Played at four times the speed, the replay moves on by itself.
    send(r#"{"control":"speed","speed":4}"#);
    send(r#"{"control":"play"}"#);
    let later = poll(5.0, || frame().filter(|f| at(f) > tenth + 400_000_000)).expect("playing");
    assert_eq!(later["view"]["paused"], false);
    assert_eq!(later["view"]["speed"], 4.0);
    // Garbage from a page is ignored, the replay goes on.
    send("not json");
    assert!(poll(5.0, || frame().filter(|f| at(f) > at(&later))).is_some());
    kill(&mut replay);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A real game's RefBox logs in the view (RoboCup 2016, Tech United vs Water): paused 870 s
/// into the logs, between the two goals, the page draws every robot where its team's latest
/// worldstate before that moment puts it (team B's reports turned into team A's frame) on the
/// 22 × 14 m field, and the score the referee had given.
#[test]
fn the_replay_of_a_real_game_draws_its_robots_where_its_logs_put_them() {
    use dynpush::msl_log::{EventLog, WsLog};
    use dynpush::proto::refbox::Command;
    use dynpush::proto::Team;
    use serde_json::json;
    use std::io::Read;
    let Some(browser) = chromium() else { return };
    if !in_private_netns("the_replay_of_a_real_game_draws_its_robots_where_its_logs_put_them") {
        return;
    }
    let game = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("data/msl-refbox/robocup2016-20160703_155014.zip");
    let port = free_port();
    let mut replay = bin()
        .arg("replay")
        .arg(&game)
        .args([
            "--view",
            &format!("127.0.0.1:{port}"),
            "--paused",
            "--start",
            "870",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // The logs as the library reads them, for what the page should show.
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&game).unwrap()).unwrap();
    let mut read = |name: &str| {
        let mut bytes = Vec::new();
        zip.by_name(name).unwrap().read_to_end(&mut bytes).unwrap();
        bytes
    };
    let events = EventLog::parse(&read("20160703_155014.msl")).unwrap();
    let teams = [
        (
            Team::A,
            WsLog::parse(&read("20160703_155014.A.msl")).unwrap(),
        ),
        (
            Team::B,
            WsLog::parse(&read("20160703_155014.B.msl")).unwrap(),
        ),
    ];
    let first = poll(60.0, || {
        let f: Value = serde_json::from_str(&http_get(port, "/frame")?).ok()?;
        (f["view"]["mode"] == "replay" && !f["robots"].as_array()?.is_empty()).then_some(f)
    })
    .expect("the replay's view");
    let at_ms = first["view"]["at_ns"].as_u64().unwrap() / 1_000_000;
    let start_ms = first["view"]["start_ns"].as_u64().unwrap() / 1_000_000;
    assert_eq!(at_ms - start_ms, 870_000);
    let dir = std::env::temp_dir().join(format!("dynpush-msl-view-{}", std::process::id()));
    let mut page = headless(
        &browser,
        &format!("http://127.0.0.1:{port}/"),
        &dir.join("profile"),
    );
    let report = poll(60.0, || {
        let r: Value = serde_json::from_str(&http_get(port, "/report")?).ok()?;
        let last = r["last"].clone();
        (!last["robots"].as_array()?.is_empty()).then_some(last)
    })
    .expect("a report from the page");
    kill(&mut page);
    kill(&mut replay);
    let _ = std::fs::remove_dir_all(&dir);

    // The world the page drew was made at a worldstate's time at most 100 ms before `at`.
    let world_ms = report["sim_t_us"].as_u64().unwrap() / 1000;
    assert!(
        world_ms <= at_ms && at_ms - world_ms <= 100,
        "{world_ms} vs {at_ms}"
    );
    let (cw, ch) = (
        report["canvas"][0].as_f64().unwrap(),
        report["canvas"][1].as_f64().unwrap(),
    );
    // The 22 × 14 m field with its run-off fitted to the canvas, +y to the right.
    let field = &first["field"];
    assert_eq!(
        (&field["length_m"], &field["width_m"]),
        (&json!(22.0), &json!(14.0))
    );
    let runoff = field["runoff_m"].as_f64().unwrap();
    let s = (cw / (22.0 + 2.0 * runoff)).min(ch / (14.0 + 2.0 * runoff));
    let drawn = report["robots"].as_array().unwrap();
    let mut expected = 0;
    for (team, log) in &teams {
        // The team's newest frame by then (equal stamps: the later in the file).
        let newest = log
            .frames
            .iter()
            .enumerate()
            .filter(|(_, f)| f.t_ms <= world_ms)
            .max_by_key(|(i, f)| (f.t_ms, *i))
            .map(|(_, f)| f)
            .expect("a frame before then");
        assert!(world_ms - newest.t_ms < 2_000, "{team}: silent");
        for r in newest.robots.iter().filter(|r| r.pos.is_some()) {
            let [x, y] = r.pos.unwrap();
            let (x, y) = if *team == Team::B { (-x, -y) } else { (x, y) };
            let d = drawn
                .iter()
                .find(|d| d["team"] == team.as_str() && d["id"] == r.id)
                .unwrap_or_else(|| panic!("{team}{} not drawn: {report}", r.id));
            let (px, py) = (cw / 2.0 + y * s, ch / 2.0 - x * s);
            assert!(
                (d["px"].as_f64().unwrap() - px).abs() < 0.5,
                "{d} vs {x}, {y}"
            );
            assert!(
                (d["py"].as_f64().unwrap() - py).abs() < 0.5,
                "{d} vs {x}, {y}"
            );
            expected += 1;
        }
    }
    assert!(expected >= 6, "only {expected} robots with a position");
    assert_eq!(drawn.len(), expected, "{report}");
    // The score: the referee's goals before then (Water's, team B's, at 861 s).
    let goals = |team| {
        events
            .events
            .iter()
            .filter(|e| {
                e.epoch_ms <= at_ms && e.command == Some(Command::Goal) && e.team == Some(team)
            })
            .count()
    };
    let score = format!("A {} – {} B", goals(Team::A), goals(Team::B));
    assert_eq!(score, "A 0 – 1 B");
    assert_eq!(report["score_text"], score.as_str(), "{report}");
}

/// The view's server stands bad clients: garbage, a request that never ends, a 1 MiB header.
#[test]
fn the_view_keeps_serving_through_garbage_half_requests_and_huge_headers() {
    use std::io::{Read, Write};
    use std::net::TcpStream;
    if !in_private_netns("the_view_keeps_serving_through_garbage_half_requests_and_huge_headers") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dynpush-webbad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("trial.mcap");
    let scn = dynpush::scenario::ScenarioFile::load(&scenario("push-no-obstacles.toml")).unwrap();
    dynpush::lab::record_trial(
        &scn,
        0,
        scn.seed,
        &dynpush::sim::RunOptions::default(),
        std::fs::File::create(&file).unwrap(),
    )
    .unwrap();
    let port = free_port();
    let mut replay = bin()
        .arg("replay")
        .arg(&file)
        .args(["--view", &format!("127.0.0.1:{port}"), "--paused"])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let serving = || http_get(port, "/frame").is_some_and(|b| b.contains("\"view\""));
    assert!(
        poll(20.0, || serving().then_some(())).is_some(),
        "the view never answered"
    );
    let answer = |bytes: &[u8]| -> String {
        let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
        s.set_read_timeout(Some(std::time::Duration::from_secs(10)))
            .unwrap();
        // The server may close on us mid-write: what it answered is what counts.
        let _ = s.write_all(bytes);
        let mut got = Vec::new();
        let _ = s.read_to_end(&mut got);
        String::from_utf8_lossy(&got).into_owned()
    };
    // Garbage: refused with a client error (or the connection dropped), never served.
    let garbage = answer(b"\x00\xffNOT HTTP AT ALL\r\n\r\n");
    assert!(!garbage.contains(" 200 "), "{garbage}");
    assert!(serving());
    // A request that stops halfway, left open: the others are served meanwhile.
    let mut half = TcpStream::connect(("127.0.0.1", port)).unwrap();
    half.write_all(b"GET /frame HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
        .unwrap();
    assert!(serving());
    // A 1 MiB header: refused, not buffered without end.
    let mut huge = b"GET /frame HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ".to_vec();
    huge.extend(std::iter::repeat_n(b'a', 1 << 20));
    huge.extend_from_slice(b"\r\n\r\n");
    let big = answer(&huge);
    assert!(
        !big.contains(" 200 "),
        "a 1 MiB header was served: {}",
        &big[..big.len().min(200)]
    );
    assert!(serving());
    // An unknown path is a 404, the page itself is there.
    assert!(
        answer(b"GET /nothing HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n").contains(" 404 ")
    );
    assert!(http_get(port, "/").is_some_and(|p| p.contains("<canvas")));
    drop(half);
    kill(&mut replay);
    let _ = std::fs::remove_dir_all(&dir);
}
