//! The RefBox emulator over raw sockets, as a base station sees it: byte-exact framing, the
//! team table, glued and split messages, garbage, and a hand-sent command.

mod common;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::path::Path;
use std::process::{Child, Stdio};
use std::time::Duration;

use common::{bin, free_port};

struct Refbox {
    child: Child,
    port: u16,
    control: u16,
}

impl Drop for Refbox {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(extra: &[&str], log: &Path) -> Refbox {
    start_scored(extra, log, free_port())
}

fn start_scored(extra: &[&str], log: &Path, score_port: u16) -> Refbox {
    let (port, control) = (free_port(), free_port());
    let mut child = bin()
        .args([
            "refbox",
            "--port",
            &port.to_string(),
            "--control-port",
            &control.to_string(),
        ])
        .args(["--score-client", &format!("127.0.0.1:{score_port}")])
        .arg("--log")
        .arg(log)
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .expect("start refbox");
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 20];
    out.read_exact(&mut first)
        .expect("the refbox says it is ready");
    assert!(first.starts_with(b"dynpush refbox: rea"));
    Refbox {
        child,
        port,
        control,
    }
}

fn connect(port: u16) -> TcpStream {
    let s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    s
}

/// Reads one NUL-terminated message, byte for byte.
fn read_msg(s: &mut TcpStream) -> Vec<u8> {
    let mut out = Vec::new();
    let mut b = [0u8; 1];
    loop {
        s.read_exact(&mut b).expect("a message from the refbox");
        out.push(b[0]);
        if b[0] == 0 {
            return out;
        }
    }
}

fn send(rb: &Refbox, args: &[&str]) -> std::process::Output {
    bin()
        .args(["refbox", "send"])
        .args(args)
        .args(["--to", &format!("127.0.0.1:{}", rb.control)])
        .output()
        .unwrap()
}

fn temp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("dynpush-refbox-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn welcome_targets_and_broadcast_are_byte_exact() {
    let dir = temp("exact");
    let rb = start(&[], &dir.join("log.jsonl"));
    let mut a = connect(rb.port);
    assert_eq!(
        read_msg(&mut a),
        b"{\"command\":\"WELCOME\",\"targetTeam\":\"224.16.32.127\"}\0"
    );
    let mut b = connect(rb.port);
    assert_eq!(
        read_msg(&mut b),
        b"{\"command\":\"WELCOME\",\"targetTeam\":\"224.16.32.127:1\"}\0",
        "a second connection of the same team gets :1"
    );
    assert!(send(&rb, &["FIRST_HALF"]).status.success());
    for s in [&mut a, &mut b] {
        assert_eq!(
            read_msg(s),
            b"{\"command\":\"FIRST_HALF\",\"targetTeam\":\"\"}\0"
        );
    }
    assert!(send(&rb, &["KICKOFF", "B"]).status.success());
    for s in [&mut a, &mut b] {
        assert_eq!(
            read_msg(s),
            b"{\"command\":\"KICKOFF\",\"targetTeam\":\"224.16.32.127:1\"}\0",
            "every team gets every command and filters on targetTeam"
        );
    }
    let refused = send(&rb, &["KICKOFF", "A"]);
    assert_eq!(
        refused.status.code(),
        Some(2),
        "a set piece during a set piece"
    );
    assert!(String::from_utf8_lossy(&refused.stderr).contains("not allowed"));
    assert!(send(&rb, &["IS_ALIVE", "A", "3"]).status.success());
    assert_eq!(
        read_msg(&mut a),
        b"{\"command\":\"IS_ALIVE\",\"targetTeam\":\"224.16.32.127\",\"robotID\":3}\0"
    );
    let bad = send(&rb, &["JUMP"]);
    assert_eq!(bad.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn glued_split_garbage_and_a_megabyte_leave_the_server_and_other_teams_fine() {
    let dir = temp("garbage");
    let log = dir.join("log.jsonl");
    let rb = start(&[], &log);
    let mut a = connect(rb.port);
    read_msg(&mut a);
    let mut b = connect(rb.port);
    read_msg(&mut b);
    let ws = |n: u32| {
        format!(
            "{{\"type\":\"worldstate\",\"teamName\":\"t\",\"intention\":\"{n}\",\"robots\":[],\
             \"balls\":[],\"obstacles\":[],\"ageMs\":0}}\0"
        )
    };
    // Two glued in one write, one split over three writes.
    a.write_all(format!("{}{}", ws(1), ws(2)).as_bytes())
        .unwrap();
    let three = ws(3);
    let (x, y) = three.split_at(10);
    let (y, z) = y.split_at(20);
    for part in [x, y, z] {
        a.write_all(part.as_bytes()).unwrap();
        a.flush().unwrap();
        std::thread::sleep(Duration::from_millis(20));
    }
    a.write_all(b"garbage\0{\"type\":\"worldstate\"\0[1]\0\xff\xfe\0")
        .unwrap();
    a.write_all(&vec![b'x'; 1 << 20]).unwrap();
    a.write_all(b"\0").unwrap();
    // Well-formed, but a robot 1 km off the field: rejected as implausible.
    a.write_all(b"{\"type\":\"worldstate\",\"robots\":[{\"pose\":[0,1000,0]}]}\0")
        .unwrap();
    a.write_all(ws(4).as_bytes()).unwrap();
    // The other team is unaffected and the server still answers.
    assert!(send(&rb, &["FIRST_HALF"]).status.success());
    assert_eq!(
        read_msg(&mut b),
        b"{\"command\":\"FIRST_HALF\",\"targetTeam\":\"\"}\0"
    );
    assert_eq!(
        read_msg(&mut a),
        b"{\"command\":\"FIRST_HALF\",\"targetTeam\":\"\"}\0"
    );
    // The log has every good worldstate and every rejection.
    let mut text = String::new();
    for _ in 0..100 {
        text = std::fs::read_to_string(&log).unwrap();
        if text.contains("\"intention\":\"4\"") {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let got: Vec<&str> = lines
        .iter()
        .filter(|l| l["dir"] == "in")
        .map(|l| l["worldstate"]["intention"].as_str().unwrap())
        .collect();
    assert_eq!(got, ["1", "2", "3", "4"]);
    let rejected = lines.iter().filter(|l| l["dir"] == "in_rejected").count();
    assert_eq!(
        rejected, 6,
        "garbage, unterminated JSON, not an object, not UTF-8, 1 MiB, off the field: {text}"
    );
    assert!(
        text.contains("worldstate.robots.pose: off_field"),
        "the implausible worldstate names its field: {text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_address_outside_the_team_table_is_refused() {
    let dir = temp("table");
    let table = dir.join("teams.json");
    std::fs::write(
        &table,
        r#"[{"Team": "only-one", "UnicastAddr": "127.0.0.2", "MulticastAddr": "224.16.32.99"}]"#,
    )
    .unwrap();
    let rb = start(
        &["--teams", table.to_str().unwrap(), "--bind", "0.0.0.0"],
        &dir.join("log.jsonl"),
    );
    // From 127.0.0.1: not in this table, closed without a word.
    let mut stranger = connect(rb.port);
    let mut buf = [0u8; 64];
    assert_eq!(stranger.read(&mut buf).unwrap_or(0), 0);
    // From 127.0.0.2 (a socket bound there first): welcomed as its team.
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let std_stream = rt.block_on(async {
        let sock = tokio::net::TcpSocket::new_v4().unwrap();
        sock.bind("127.0.0.2:0".parse().unwrap()).unwrap();
        let s = sock
            .connect(format!("127.0.0.1:{}", rb.port).parse().unwrap())
            .await
            .unwrap();
        s.into_std().unwrap()
    });
    std_stream.set_nonblocking(false).unwrap();
    std_stream
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    let mut member = std_stream;
    assert_eq!(
        read_msg(&mut member),
        b"{\"command\":\"WELCOME\",\"targetTeam\":\"224.16.32.99\"}\0"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_script_drives_the_game_on_its_clock() {
    let dir = temp("script");
    let script = dir.join("kickoff.txt");
    std::fs::write(
        &script,
        "# the first kick-off\n0.5 FIRST_HALF\n0.6 KICKOFF A\n0.7 START\n",
    )
    .unwrap();
    let rb = start(
        &["--script", script.to_str().unwrap()],
        &dir.join("log.jsonl"),
    );
    let mut a = connect(rb.port);
    read_msg(&mut a);
    assert_eq!(
        read_msg(&mut a),
        b"{\"command\":\"FIRST_HALF\",\"targetTeam\":\"\"}\0"
    );
    assert_eq!(
        read_msg(&mut a),
        b"{\"command\":\"KICKOFF\",\"targetTeam\":\"224.16.32.127\"}\0"
    );
    assert_eq!(
        read_msg(&mut a),
        b"{\"command\":\"START\",\"targetTeam\":\"\"}\0"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_refbox_input_files_exit_2() {
    let dir = temp("badfiles");
    let script = dir.join("bad.txt");
    std::fs::write(&script, "1 START\n2 JUMP\n").unwrap();
    let table = dir.join("teams.json");
    std::fs::write(&table, "{not json").unwrap();
    for (args, expect) in [
        (
            vec!["refbox", "--script", script.to_str().unwrap()],
            "line 2",
        ),
        (
            vec!["refbox", "--teams", table.to_str().unwrap()],
            "team table",
        ),
        (vec!["refbox", "--score-client", "nowhere"], "ip:port"),
        (vec!["basestation", "--team", "C"], "unknown team"),
        (vec!["refbox", "send", "JUMP"], "unknown command"),
    ] {
        let out = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expect),
            "{args:?}: expected `{expect}` in {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_score_client_gets_teams_every_50_ms_and_an_event_per_command() {
    let dir = temp("score");
    let udp = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    udp.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let rb = start_scored(
        &[],
        &dir.join("log.jsonl"),
        udp.local_addr().unwrap().port(),
    );
    let mut a = connect(rb.port);
    read_msg(&mut a);
    assert!(send(&rb, &["FIRST_HALF"]).status.success());
    let mut buf = [0u8; 4096];
    let (mut teams, mut event) = (0, None);
    while event.is_none() || teams < 3 {
        let n = udp.recv(&mut buf).expect("score-client datagrams");
        let v: serde_json::Value = serde_json::from_slice(&buf[..n]).unwrap();
        match v["type"].as_str() {
            Some("teams") => teams += 1,
            Some("event") => event = Some(v),
            other => panic!("unexpected score-client message type {other:?}"),
        }
    }
    let e = event.unwrap();
    assert!(
        e["command"] == "WELCOME" || e["command"] == "FIRST_HALF",
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
