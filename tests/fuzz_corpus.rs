//! The fuzzers' corpora (`fuzz/corpus/<target>/`), replayed through the same entry points the
//! fuzz targets call (`dynpush::decoders`), so a decoder that regresses on an input the fuzzer
//! once found shows on every CI run, without a nightly toolchain or libFuzzer.

use std::path::{Path, PathBuf};

fn corpus(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target)
}

#[test]
fn every_corpus_replays_without_a_panic() {
    for (name, entry) in dynpush::decoders::ENTRIES {
        let dir = corpus(name);
        let mut n = 0;
        for file in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let bytes = std::fs::read(file.unwrap().path()).unwrap();
            entry(&bytes);
            n += 1;
        }
        assert!(n >= 3, "{}: only {n} inputs", dir.display());
        println!("{name}: {n} inputs replayed");
    }
}

/// Writes the seed inputs of each corpus (valid frames, messages and files of every kind).
/// Run by hand when a wire type changes: `cargo test --release --test fuzz_corpus -- --ignored`.
#[test]
#[ignore]
fn write_the_seed_corpora() {
    use dynpush::proto::refbox::{Command, Message, RefereeFrame};
    use dynpush::proto::robot_to_sim::RobotCommand;
    use dynpush::proto::sim_to_robot::{
        BallSeen, ObstacleSeen, OdometryFrame, PoseMsg, VisionFrame,
    };
    use dynpush::proto::team::{
        BallShare, KickShare, ObstacleShare, PushShare, RoleTag, TeamShare,
    };
    use dynpush::proto::{encode, Envelope, Team};
    let put = |target: &str, name: &str, bytes: &[u8]| {
        let dir = corpus(target);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join(format!("seed-{name}")), bytes).unwrap();
    };
    let t = 1_765_000_000_000_000u64;
    let share = TeamShare {
        t_us: t,
        pose: [1.0, -2.0, 0.5],
        vel: [0.3, 0.1],
        ball: Some(BallShare {
            pos: [0.5, 1.5],
            vel: [0.0, 2.0],
            pos_sigma_m: 0.05,
            vel_sigma_mps: 0.1,
            decel_mps2: 0.6,
            held: false,
        }),
        role: RoleTag::AttackerMain,
        push: PushShare {
            intercept: Some([2.0, 6.0]),
            arrival_speed_mps: 2.5,
            kick: Some(KickShare {
                t_us: t,
                from: [0.0, 0.0],
                vel: [1.0, 4.0],
            }),
            ..PushShare::new(5, 1, [0.0, 9.0])
        },
        obstacles: (0..5)
            .map(|k| ObstacleShare::new([k as f64, 3.0], [0.2, 0.0], 0.05, 0.25, 0.01))
            .collect(),
    };
    put(
        "wire_frame",
        "share",
        &encode(&Envelope::new(Team::A, 2, 7, t, share)),
    );
    let vision = VisionFrame {
        capture_us: t,
        self_pose: Some(PoseMsg {
            x_m: 1.0,
            y_m: 2.0,
            heading_rad: 0.3,
        }),
        ball: Some(BallSeen { x_m: 0.0, y_m: 1.0 }),
        obstacles: vec![ObstacleSeen {
            x_m: 3.0,
            y_m: 4.0,
            radius_m: 0.26,
        }],
    };
    put(
        "wire_frame",
        "vision",
        &encode(&Envelope::new(Team::A, 1, 1, t, vision)),
    );
    let odom = OdometryFrame {
        stamp_us: t,
        vx_mps: 0.5,
        vy_mps: 0.0,
        omega_radps: 1.0,
        ball_held: true,
    };
    put(
        "wire_frame",
        "odom",
        &encode(&Envelope::new(Team::B, 3, 9, t, odom)),
    );
    let cmd = RobotCommand {
        vx_mps: 1.0,
        kick_effort: 40.0,
        handler_on: true,
        ..RobotCommand::HALT
    };
    put(
        "wire_frame",
        "cmd",
        &encode(&Envelope::new(Team::A, 1, 2, t, cmd)),
    );
    let referee = RefereeFrame {
        command: Command::Kickoff,
        for_us: true,
        robot_id: None,
    };
    put(
        "wire_frame",
        "referee",
        &encode(&Envelope::new(Team::A, 0, 3, t, referee)),
    );

    let msgs = [
        Message {
            command: Command::Welcome,
            target_team: "224.16.32.127".into(),
            robot_id: None,
        },
        Message {
            command: Command::Kickoff,
            target_team: "224.16.32.127".into(),
            robot_id: None,
        },
        Message {
            command: Command::Substitution,
            target_team: String::new(),
            robot_id: Some(3),
        },
    ];
    let mut stream = vec![7u8];
    for m in &msgs {
        stream.extend(m.to_frame());
    }
    put("refbox_stream", "commands", &stream);
    let ws = br#"{"type":"worldstate","teamName":"dynpush","intention":"push","robots":[{"id":1,"pose":[0,0,0],"targetPose":[0,0,0],"velocity":[0,0,0],"intention":"x","batteryLevel":100,"ballEngaged":0}],"balls":[],"obstacles":[],"ageMs":0}"#;
    let mut w = vec![64u8];
    w.extend_from_slice(ws);
    w.push(0);
    put("refbox_stream", "worldstate", &w);
    put(
        "refbox_stream",
        "garbage",
        b"\x01{\"command\":\x00not json\x00{}\x00",
    );

    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/scenarios");
    for f in std::fs::read_dir(scenarios).unwrap() {
        let p = f.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        put("scenario_file", &name, &std::fs::read(&p).unwrap());
    }
    put(
        "refbox_script",
        "match",
        b"# a half\n0 FIRST_HALF\n1 KICKOFF A\n3 START\n10 STOP\n10.5 GOAL A\n11 SUBSTITUTION A 3\n12 IS_ALIVE B 2\n20 HALF_TIME\n",
    );
    put("refbox_script", "short", b"0.5 DROP_BALL\n1 START\n");
    put("refbox_script", "bad", b"1 START\n0 STOP\nx JUMP A 1 2\n");
    let teams = Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/refbox/msl_teams.json");
    put("team_table", "official", &std::fs::read(&teams).unwrap());
    put(
        "team_table",
        "small",
        br#"[{"longame24":"localhost","UnicastAddr":"127.0.0.*","Team":"localhost","shortname8":"local","MulticastAddr":"224.16.32.127"}]"#,
    );
    put("team_table", "empty", b"[]");
    for p in [
        "deploy/zenoh/loopback.json5",
        "deploy/zenoh/team-network.json5",
        "deploy/docker/zenoh-multicast.json5",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(p);
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        put("zenoh_config", &name, &std::fs::read(&path).unwrap());
    }
    put(
        "zenoh_config",
        "endpoint",
        b"tcp/127.0.0.1:7447\n{ mode: \"peer\" }\n",
    );
}
