//! Robots obeying the referee, in lockstep with the world (the same brains the daemons run):
//! parking beside the field, keeping clear at the other team's set piece, a substituted robot
//! leaving the field while its partner plays on.

#[path = "common/bus.rs"]
mod bus;
mod common;

use dynpush::brain::RefereeMode;
use dynpush::geom::Vec2;
use dynpush::proto::refbox::{Command, RefereeFrame};
use dynpush::scenario::ScenarioFile;
use dynpush::sim::Lockstep;

fn lockstep() -> Lockstep {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("deploy/scenarios/push-no-obstacles.toml");
    let file = ScenarioFile::load(&p).unwrap();
    Lockstep::new(&file.resolve(3))
}

fn run(ls: &mut Lockstep, seconds: f64) {
    for _ in 0..(seconds * 1000.0) as u64 {
        ls.step();
    }
}

/// The command reaches every brain the way the daemon hands it over: queued, taken at the
/// next tick.
fn tell_all(ls: &mut Lockstep, command: Command, for_us: bool, robot: Option<u8>) {
    ls.referee(|_| RefereeFrame {
        command,
        for_us,
        robot_id: robot,
    });
}

#[test]
fn park_puts_every_robot_beside_the_field() {
    let mut ls = lockstep();
    run(&mut ls, 1.0);
    tell_all(&mut ls, Command::Park, true, None);
    run(&mut ls, 12.0);
    let half_width = ls.side.world.field.half_width();
    for (i, r) in ls.side.world.robots.iter().enumerate() {
        let target = ls.brains[i]
            .referee_mode()
            .target(&ls.side.world.field, r.team, r.id, r.pose, None)
            .unwrap();
        assert!(r.pose.pos.x < -half_width, "robot {i} at {:?}", r.pose.pos);
        assert!(
            r.pose.pos.distance(target.pos) < 0.3,
            "robot {i} at {:?}",
            r.pose.pos
        );
        assert!(
            r.vel.v_mps.norm() < 0.3,
            "robot {i} still at {:?}",
            r.vel.v_mps
        );
    }
}

#[test]
fn the_other_teams_set_piece_keeps_every_robot_3_m_from_the_ball() {
    let mut ls = lockstep();
    run(&mut ls, 2.0);
    tell_all(&mut ls, Command::Stop, true, None);
    tell_all(&mut ls, Command::Freekick, false, None);
    run(&mut ls, 8.0);
    let ball: Vec2 = ls.side.world.ball.pos;
    for (i, r) in ls.side.world.robots.iter().enumerate() {
        assert!(
            r.pose.pos.distance(ball) >= 2.8,
            "robot {i} {:.2} m from the ball",
            r.pose.pos.distance(ball)
        );
    }
    // START: back to play, from the next tick on.
    tell_all(&mut ls, Command::Start, true, None);
    ls.step();
    assert!(ls
        .brains
        .iter()
        .all(|b| b.referee_mode() == RefereeMode::Play));
}

#[test]
fn a_substituted_robot_leaves_and_its_partner_plays_on() {
    let mut ls = lockstep();
    run(&mut ls, 0.5);
    tell_all(&mut ls, Command::Substitution, true, Some(2));
    run(&mut ls, 10.0);
    let half_width = ls.side.world.field.half_width();
    let a2 = &ls.side.world.robots[1];
    assert!(a2.pose.pos.x < -half_width, "A2 at {:?}", a2.pose.pos);
    assert_eq!(ls.brains[1].referee_mode(), RefereeMode::LeaveField);
    assert_eq!(ls.brains[0].referee_mode(), RefereeMode::Play);
}

/// One referee for both drivers: a headless game's world, looked at as the lab's referee looked
/// at it, is published on the bus to the RefBox emulator's automatic referee (the process
/// driver), which must give the very same commands, restarts included, at the same game times.
#[test]
fn the_process_referee_gives_the_restarts_the_lab_gave_on_the_same_world() {
    use std::io::{BufRead, BufReader, Read};
    use std::process::Stdio;

    use dynpush::config::TeamSetup;
    use dynpush::lab::{play_game_watched, GameOptions};
    use dynpush::proto::{encode, Envelope, Team};
    use dynpush::sim::WorldSide;

    if !common::in_private_netns(
        "the_process_referee_gives_the_restarts_the_lab_gave_on_the_same_world",
    ) {
        return;
    }
    let path = common::scenario("match-5v5.toml");
    let scn = ScenarioFile::load(&path).unwrap().resolve(5);
    let half_s = 20.0;
    // The world at time zero, then every view the lab's referee looked at.
    let mut views = vec![WorldSide::new(&scn).referee_view()];
    let lab = play_game_watched(
        &scn,
        &GameOptions {
            half_s,
            teams: ["dynpush".parse::<TeamSetup>().unwrap(); 2],
            faults: Default::default(),
        },
        |ls, _| {
            if ls.side.referee_looks() {
                views.push(ls.side.referee_view());
            }
        },
    );
    let lab_cmds: Vec<String> = lab
        .commands
        .iter()
        .map(|c| match c.team {
            Some(t) => format!("{} {t}", c.command),
            None => c.command.clone(),
        })
        .collect();
    let restarts = |cmds: &[String]| {
        cmds.iter()
            .filter(|c| {
                ["THROWIN", "CORNER", "GOALKICK"]
                    .iter()
                    .any(|k| c.starts_with(k))
            })
            .count()
    };
    assert!(restarts(&lab_cmds) >= 1, "no ball went out: {lab_cmds:?}");

    let (port, zport) = (common::free_port(), common::free_port());
    let log = std::env::temp_dir().join(format!("dynpush-referee-{}.log", std::process::id()));
    let msl_dir = std::env::temp_dir().join(format!("dynpush-referee-msl-{}", std::process::id()));
    let mut child = common::bin()
        .args([
            "refbox",
            "--auto",
            "--game",
            "--exit-after-game",
            "--control-port",
            "0",
        ])
        .args(["--port", &port.to_string(), "--half-s", &half_s.to_string()])
        .args(["--listen", &format!("tcp/127.0.0.1:{zport}")])
        .arg("--log")
        .arg(&log)
        .arg("--msl-log")
        .arg(&msl_dir)
        .stdout(Stdio::piped())
        .spawn()
        .expect("start the refbox");
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut refbox = bus::Kid { child };
    let mut ready = String::new();
    out.read_line(&mut ready).unwrap();
    assert!(ready.contains("ready"), "{ready}");
    // A team must be there for the game to start: a base station from 127.0.0.1 (the
    // localhost team), admitted once its WELCOME comes.
    let mut base = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
    let mut welcome = Vec::new();
    let mut byte = [0u8; 1];
    while base.read_exact(&mut byte).is_ok() && byte[0] != 0 {
        welcome.push(byte[0]);
    }
    assert!(String::from_utf8_lossy(&welcome).contains("WELCOME"));
    // Its base station reports a worldstate, which the official logs keep.
    {
        use std::io::Write;
        let ws = serde_json::json!({"type": "worldstate", "teamName": "TST", "intention": "",
            "robots": [{"id": 1, "pose": [1.0, 2.0, 0.0], "targetPose": [1.0, 2.0, 0.0],
                        "velocity": [0.5, 0.0, 0.0], "intention": "", "batteryLevel": 90.0,
                        "ballEngaged": 0}],
            "balls": [], "obstacles": [], "ageMs": 0});
        let mut frame = serde_json::to_vec(&ws).unwrap();
        frame.push(0);
        base.write_all(&frame).unwrap();
    }
    let probe = bus::Probe::connect(zport);
    let publisher = probe.publisher_when_matched("dynpush/sim/world");
    for (k, w) in views.iter().enumerate() {
        let env = Envelope::new(Team::A, 0, k as u32 + 1, w.t_us, w.clone());
        probe.publish(&publisher, encode(&env));
    }
    let mut summary = String::new();
    out.read_to_string(&mut summary).unwrap();
    let status = refbox.child.wait().unwrap();
    let _ = std::fs::remove_file(&log);
    assert!(status.success(), "{summary}");
    let v: serde_json::Value = serde_json::from_str(summary.trim()).expect("the refbox's summary");
    let process_cmds: Vec<String> = serde_json::from_value(v["commands"].clone()).unwrap();
    assert_eq!(process_cmds, lab_cmds);
    assert_eq!(v["score"], serde_json::json!(lab.score));

    // The official RefBox's logs it wrote read back as the same game: its commands in order,
    // its score, the worldstate the base station sent.
    use dynpush::msl_log::{EventLog, GameFlow, WsLog};
    let files: Vec<_> = std::fs::read_dir(&msl_dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let event_log = files
        .iter()
        .find(|p| p.to_string_lossy().ends_with(".msl") && !p.to_string_lossy().ends_with(".A.msl"))
        .expect("an event log");
    let events = EventLog::parse(&std::fs::read(event_log).unwrap()).unwrap();
    assert!(events.oddities.is_empty(), "{:?}", events.oddities);
    let logged: Vec<String> = events
        .events
        .iter()
        .filter(|e| e.command != Some(dynpush::proto::refbox::Command::Welcome))
        .map(|e| {
            let c = e.command.expect("a known command").wire();
            match e.team {
                Some(t) => format!("{c} {t}"),
                None => c,
            }
        })
        .collect();
    assert_eq!(logged, lab_cmds);
    let flow = GameFlow::of(&events);
    assert_eq!(flow.goals.map(|g| g as u32), lab.score);
    assert!(flow.in_play_s > 0.0);
    let a = event_log.with_extension("A.msl");
    let ws = WsLog::parse(&std::fs::read(&a).unwrap()).unwrap();
    assert!(ws.oddities.is_empty(), "{:?}", ws.oddities);
    assert_eq!(ws.frames.len(), 1);
    assert_eq!(ws.frames[0].robots[0].pos, Some([1.0, 2.0]));
    std::fs::remove_dir_all(&msl_dir).unwrap();
}
