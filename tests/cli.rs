//! The `dynpush` binary on the scenario files in `deploy/scenarios/`: the physics checks again
//! through the CLI, determinism of the report, and clear errors for bad input.

mod common;

use common::{bin, scenario};
use std::path::PathBuf;
use std::process::Output;

use serde_json::Value;

const E: f64 = 0.71;

fn sim_json(file: &std::path::Path, seed: Option<u64>) -> Value {
    let mut c = bin();
    c.args(["sim", "--headless", "--json", "--scenario"])
        .arg(file);
    if let Some(s) = seed {
        c.args(["--seed", &s.to_string()]);
    }
    let out = c.output().expect("run dynpush");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON report")
}

fn v2(v: &Value) -> [f64; 2] {
    [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn contacts(r: &Value) -> Vec<&Value> {
    r["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "contact" && e["robot"].is_string())
        .collect()
}

#[test]
fn report_has_the_contract_fields() {
    let r = sim_json(&scenario("static-bounce.toml"), None);
    for k in [
        "scenario",
        "seed",
        "sim_time_s",
        "wall_time_s",
        "events",
        "final",
    ] {
        assert!(r.get(k).is_some(), "missing {k}");
    }
    assert_eq!(r["scenario"], "static-bounce");
    assert_eq!(r["seed"], 7);
    assert!((r["sim_time_s"].as_f64().unwrap() - 2.0).abs() < 1e-9);
    let robot = &r["final"]["robots"][0];
    assert_eq!(robot["name"], "A2");
    assert_eq!(robot["pose"].as_array().unwrap().len(), 3);
    assert!(r["final"]["ball"]["pos"].is_array() && r["final"]["ball"]["vel"].is_array());
    let e = contacts(&r)[0];
    for k in ["t", "kind", "robot", "face", "ball_vel_in", "ball_vel_out"] {
        assert!(e.get(k).is_some(), "event lacks {k}");
    }
}

#[test]
fn static_bounce_comes_back_mirrored_times_e() {
    let r = sim_json(&scenario("static-bounce.toml"), None);
    let c = contacts(&r);
    assert_eq!(c.len(), 1);
    assert_eq!(c[0]["face"], "right");
    let (vin, out, n) = (
        v2(&c[0]["ball_vel_in"]),
        v2(&c[0]["ball_vel_out"]),
        v2(&c[0]["normal"]),
    );
    assert!((dot(out, n) + E * dot(vin, n)).abs() < 1e-9);
    // Square on: it comes straight back.
    assert!(out[0].abs() < 1e-9 && out[1] < 0.0);
}

#[test]
fn the_robots_own_filter_follows_the_bounce_off_its_face() {
    // The ball bounces off the robot that watches it: a body in the ball's reach, so the
    // filter frees the velocity and ends with the ball going back the way it came.
    let r = sim_json(&scenario("static-bounce.toml"), None);
    let status = &r["final"]["robots"][0]["status"];
    let stats = &status["ball_filter"];
    assert!(stats["manoeuvres"].as_u64().unwrap() >= 1, "{stats}");
    assert_eq!(stats["manoeuvres_out_of_reach"], 0, "{stats}");
    assert!(stats["updates"].as_u64().unwrap() > 50, "{stats}");
    // The estimate is a `Vec2` ({x, y}); the truth an array.
    let vel_y = status["ball"]["vel"]["y"].as_f64().unwrap();
    let truth = v2(&r["final"]["ball"]["vel"]);
    assert!(
        truth[1] < -0.5 && (vel_y - truth[1]).abs() < 0.2,
        "{vel_y} vs {truth:?}"
    );
}

#[test]
fn oblique_bounce_loses_energy_within_friction() {
    let r = sim_json(&scenario("oblique-bounce.toml"), None);
    let c = contacts(&r);
    assert!(!c.is_empty());
    let (vin, out, n) = (
        v2(&c[0]["ball_vel_in"]),
        v2(&c[0]["ball_vel_out"]),
        v2(&c[0]["normal"]),
    );
    let t = [-n[1], n[0]];
    assert!(dot(out, out) <= dot(vin, vin));
    assert!(
        (dot(out, n) + E * dot(vin, n)).abs() < 1e-9,
        "normal part × e"
    );
    let loss = dot(vin, t).abs() - dot(out, t).abs();
    assert!(
        loss >= 0.0 && loss <= 0.1 * (1.0 + E) * dot(vin, n).abs() + 1e-9,
        "tangential loss {loss}"
    );
}

#[test]
fn moving_face_adds_its_speed() {
    let r = sim_json(&scenario("moving-face.toml"), None);
    let c = contacts(&r);
    assert_eq!(c[0]["face"], "left");
    let (vin, out, u, n) = (
        v2(&c[0]["ball_vel_in"]),
        v2(&c[0]["ball_vel_out"]),
        v2(&c[0]["face_vel"]),
        v2(&c[0]["normal"]),
    );
    assert!(dot(u, n) > 1.0, "the face was moving into the ball: {u:?}");
    let expect = (1.0 + E) * dot(u, n) - E * dot(vin, n);
    assert!((dot(out, n) - expect).abs() < 1e-9);
    assert!(
        dot(out, out).sqrt() > dot(vin, vin).sqrt(),
        "a moving face adds speed"
    );
}

#[test]
fn fast_ball_bounces_off_and_stays_on_its_side() {
    let r = sim_json(&scenario("fast-ball.toml"), None);
    let c = contacts(&r);
    assert!(!c.is_empty());
    assert!(v2(&c[0]["ball_vel_in"])[1] > 7.0);
    // The robot stands at y = 0: the ball never gets past it.
    assert!(r["final"]["ball"]["pos"][1].as_f64().unwrap() < 0.0);
}

#[test]
fn kick_pass_kicks_at_the_asked_speed() {
    let r = sim_json(&scenario("kick-pass.toml"), None);
    let kicks: Vec<&Value> = r["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["kind"] == "kick")
        .collect();
    assert_eq!(kicks.len(), 1);
    let out = v2(&kicks[0]["ball_vel_out"]);
    let speed = out[0].hypot(out[1]);
    assert!((speed - 4.0).abs() < 0.4, "kick speed {speed}");
    // Toward the target (3, 3) from near (0, -2): within a few degrees.
    let dir = out[1].atan2(out[0]).to_degrees();
    assert!((dir - 59.0).abs() < 6.0, "kick direction {dir}°");
}

#[test]
fn goto_reaches_its_target_around_the_obstacle() {
    for seed in [1, 2, 3] {
        let r = sim_json(&scenario("goto-around.toml"), Some(seed));
        let p = &r["final"]["robots"][0]["pose"];
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(x.hypot(y - 3.0) < 0.05, "seed {seed}: ended at ({x}, {y})");
        assert!((p[2].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 0.05);
    }
}

fn without_wall_time(mut v: Value) -> String {
    v.as_object_mut().unwrap().remove("wall_time_s");
    serde_json::to_string(&v).unwrap()
}

#[test]
fn same_seed_gives_the_same_report_byte_for_byte() {
    for (file, seed) in [("kick-pass.toml", 4), ("goto-around.toml", 9)] {
        let a = without_wall_time(sim_json(&scenario(file), Some(seed)));
        let b = without_wall_time(sim_json(&scenario(file), Some(seed)));
        assert_eq!(a, b, "{file}");
        let c = without_wall_time(sim_json(&scenario(file), Some(seed + 1)));
        assert_ne!(a, c, "{file}: another seed draws another run");
    }
}

fn bad(text: &str) -> (Output, String, PathBuf) {
    let dir = std::env::temp_dir().join(format!("dynpush-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!(
        "bad-{:x}.toml",
        text.len() * 31 + text.bytes().map(|b| b as usize).sum::<usize>()
    ));
    std::fs::write(&path, text).unwrap();
    let out = bin()
        .args(["sim", "--headless", "--scenario"])
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).trim().to_string();
    (out, err, path)
}

const GOOD: &str =
    "duration_s = 1.0\n[[robot]]\nteam = \"A\"\nid = 1\nrole = \"idle\"\npose = [0.0, 0.0, 0.0]\n";

#[test]
fn bad_scenarios_get_one_clear_line_and_exit_2() {
    let cases = [
        (format!("{GOOD}colour = \"red\"\n"), "colour", "unknown key"),
        (
            GOOD.replace("duration_s = 1.0", "duration_s = \"long\""),
            "duration_s",
            "expected a number",
        ),
        (
            GOOD.replace("[0.0, 0.0, 0.0]", "[0.0, 12.0, 0.0]"),
            "robot[0].pose",
            "outside",
        ),
        (
            GOOD.replace("\"idle\"", "\"striker\""),
            "robot[0].role",
            "unknown role `striker`",
        ),
        (
            GOOD.replace("id = 1", "id = 1\nspeed = 3.0"),
            "robot[0].speed",
            "does not apply",
        ),
        (
            format!("{GOOD}[params.ball]\nradius = 0.2\n"),
            "params.ball",
            "unknown field `radius`",
        ),
        (
            format!("{GOOD}[params.contact]\nrestitution = 1.5\n"),
            "params.contact.restitution",
            "[0, 1]",
        ),
        (
            GOOD.replace("[0.0, 0.0, 0.0]", "[0.0, 0.0]"),
            "robot[0].pose",
            "expected 3 numbers",
        ),
        (
            format!("{GOOD}[ball]\npos = {{ min = [0.0, 0.0] }}\n"),
            "ball.pos.max",
            "missing",
        ),
        (
            "duration_s = 1.0\n[[robot]\n".to_string(),
            "line 2",
            "invalid TOML",
        ),
        (
            GOOD.replace("duration_s = 1.0\n", ""),
            "duration_s",
            "missing",
        ),
        (
            format!("field = \"msl1999\"\n{GOOD}"),
            "field",
            "unknown field `msl1999`",
        ),
        (
            format!("{GOOD}field = \"msl2023\"\n"),
            "robot[0].field",
            "unknown key",
        ),
        (
            GOOD.replace("\"idle\"", "\"attacker_main\""),
            "robot",
            "needs an attacker_assist",
        ),
        (
            format!("push_target = [0.0, 25.0]\n{GOOD}"),
            "push_target",
            "outside",
        ),
        (
            format!("{GOOD}[params.contact]\nmodel = \"magic\"\n"),
            "params.contact.model",
            "unknown variant",
        ),
        (
            format!("{GOOD}[ball]\nvel = [0.0, 1e9]\n"),
            "ball.vel",
            "must lie within",
        ),
        (
            format!("{GOOD}[params.vision]\nrate_hz = 1e9\n"),
            "params.vision.rate_hz",
            "at most",
        ),
        (
            format!("{GOOD}[params.robot]\nv_max_mps = inf\n"),
            "params.robot.v_max_mps",
            "positive",
        ),
        (
            format!("{GOOD}{}", "[[obstacle]]\npos = [1.0, 1.0]\n".repeat(25)),
            "obstacle",
            "more than 24 obstacles",
        ),
        (
            format!("{GOOD}[[obstacle]]\npos = [1.0, 1.0]\ncount = {{ min = 3, max = 1 }}\n"),
            "obstacle[0].count",
            "min must not exceed max",
        ),
        (
            format!("{GOOD}[[obstacle]]\npos = [1.0, 1.0]\ncount = -1\n"),
            "obstacle[0].count",
            "expected an integer",
        ),
        (
            format!("{GOOD}[[obstacle]]\npos = [1.0, 1.0]\ncount = 20\n[[obstacle]]\npos = [2.0, 1.0]\ncount = {{ min = 0, max = 5 }}\n"),
            "obstacle[1].count",
            "more than 24 obstacles in all",
        ),
        (
            format!("{GOOD}[[obstacle]]\npos = [1.0, 1.0]\nclearance_m = 9.0\n"),
            "obstacle[0].clearance_m",
            "[0, 5]",
        ),
        (
            (2..=26).fold(GOOD.to_string(), |t, i| {
                format!("{t}[[robot]]\nteam = \"B\"\nid = {i}\npose = [1.0, 1.0, 0.0]\n")
            }),
            "robot",
            "more than 24 robots",
        ),
        (
            GOOD.replace("\"idle\"", "\"drive\"\nvel = [0.0, 0.0, nan]"),
            "robot[0].vel",
            "finite",
        ),
    ];
    for (text, key, what) in cases {
        let (out, err, path) = bad(&text);
        assert_eq!(out.status.code(), Some(2), "{key}: {err}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
        assert!(
            err.contains(&path.display().to_string()),
            "names the file: {err}"
        );
        assert!(err.contains(key), "names `{key}`: {err}");
        assert!(err.contains(what), "says `{what}`: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn missing_file_and_bad_flags_exit_2() {
    let out = bin()
        .args(["sim", "--headless", "--scenario", "/nonexistent/x.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.toml"));
    let out = bin()
        .args([
            "sim",
            "--headless",
            "--scenario",
            "x.toml",
            "--seed",
            "minus-one",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = bin().args(["warp"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

/// Every numeric flag of every command: not a number, not finite, negative where it must not
/// be, absurdly large → exit 2 naming the flag, before anything starts.
#[test]
fn every_numeric_flag_rejects_bad_numbers_by_name() {
    let scn = scenario("push-no-obstacles.toml").display().to_string();
    let robot = ["robot", "--team", "A", "--id", "1", "--scenario", &scn];
    let sim = ["sim", "--scenario", &scn];
    let eval = ["eval", "--scenario", &scn];
    let cases: Vec<(&[&str], &str, &[&str])> = vec![
        (&sim, "--duration", &["NaN", "inf", "-1", "0", "1e300"]),
        (&sim, "--end-when-decided", &["NaN", "-1", "1e300"]),
        (&sim, "--world-hz", &["NaN", "0", "1e9"]),
        (&sim, "--trace-ms", &["0", "-5", "1e300"]),
        (&["match"], "--duration", &["NaN", "-1", "1e300"]),
        (&["match"], "--loss", &["NaN", "-0.1", "1.1"]),
        (&["match"], "--delay-ms", &["NaN", "-1", "1e9"]),
        (&["match"], "--share-hz", &["NaN", "0", "1000"]),
        (&robot, "--loss", &["inf", "2"]),
        (&robot, "--delay-ms", &["-3", "1e12"]),
        (&robot, "--share-hz", &["0.1", "inf"]),
        (&robot, "--duration", &["-1", "NaN"]),
        (&eval, "--trials", &["0", "-1", "1e12", "99999999"]),
        (&eval, "--loss", &["NaN", "1.5"]),
        (&eval, "--delay-ms", &["-3", "inf"]),
        (&eval, "--latency-ms", &["-3"]),
        (&eval, "--threads", &["0", "100000"]),
        (&["refbox"], "--half-s", &["NaN", "0", "1e300"]),
        (&["refbox"], "--duration", &["-1"]),
        (
            &["basestation", "--team", "A"],
            "--worldstate-hz",
            &["0", "NaN", "1e9"],
        ),
        (&["basestation", "--team", "A"], "--duration", &["inf"]),
        (&["bench"], "--seconds", &["NaN", "0", "1e300"]),
    ];
    for (prefix, flag, values) in cases {
        for v in values {
            // `--flag=-1`: a bare `-1` would be read as a flag of its own.
            let out = bin()
                .args(prefix)
                .arg(format!("{flag}={v}"))
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{prefix:?} {flag} {v}: {err}");
            assert!(
                err.contains(flag) || err.contains(&flag.replace("latency-ms", "delay-ms")),
                "{prefix:?} {flag} {v}: the error names no flag: {err}"
            );
        }
    }
}

#[test]
fn every_shipped_scenario_checks_out() {
    let out = bin().arg("check").arg(scenario("")).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    assert!(text.contains("0 with errors"), "{text}");
    assert!(!text.contains("\nerror"), "{text}");
}

#[test]
fn bad_input_to_the_real_time_commands_exits_2_before_touching_the_network() {
    let scn = scenario("push-no-obstacles.toml");
    let dir = std::env::temp_dir().join(format!("dynpush-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad_cfg = dir.join("robot.toml");
    std::fs::write(&bad_cfg, "scenario = \"x.toml\"\nshare_hzz = 10\n").unwrap();
    let bad_state = dir.join("state.json");
    std::fs::write(&bad_state, "{\"version\": 1, \"game\": \"over\"}").unwrap();
    let refbox_resume = |state: &std::path::Path| -> Vec<String> {
        vec![
            "refbox".into(),
            "--control-port".into(),
            "0".into(),
            "--state".into(),
            state.display().to_string(),
            "--resume".into(),
        ]
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (refbox_resume(&bad_state), "a broken referee state"),
        (refbox_resume(&dir.join("none.json")), "--resume: the state"),
        (vec!["refbox".into(), "--resume".into()], "--state"),
        (
            vec![
                "robot".into(),
                "--team".into(),
                "A".into(),
                "--id".into(),
                "1".into(),
            ],
            "no scenario",
        ),
        (
            vec![
                "robot".into(),
                "--team".into(),
                "A".into(),
                "--id".into(),
                "9".into(),
                "--scenario".into(),
                scn.display().to_string(),
            ],
            "has no robot A9",
        ),
        (
            vec![
                "robot".into(),
                "--team".into(),
                "A".into(),
                "--id".into(),
                "1".into(),
                "--config".into(),
                bad_cfg.display().to_string(),
            ],
            "share_hzz",
        ),
        (
            vec![
                "robot".into(),
                "--team".into(),
                "A".into(),
                "--id".into(),
                "1".into(),
                "--scenario".into(),
                scn.display().to_string(),
                "--loss".into(),
                "1.5".into(),
            ],
            "--loss",
        ),
        (
            vec![
                "sim".into(),
                "--scenario".into(),
                scn.display().to_string(),
                "--zenoh".into(),
                "/nonexistent/zenoh.json5".into(),
            ],
            "/nonexistent/zenoh.json5",
        ),
        (
            vec![
                "sim".into(),
                "--scenario".into(),
                scn.display().to_string(),
                "--listen".into(),
                "nonsense".into(),
            ],
            "listen",
        ),
        (vec!["match".into(), "--loss".into(), "2".into()], "--loss"),
        (
            vec![
                "match".into(),
                "--scenario".into(),
                "/nonexistent.toml".into(),
            ],
            "nonexistent",
        ),
    ];
    for (args, expect) in cases {
        let out = bin().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expect),
            "{args:?}: expected `{expect}` in: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_command_shows_an_example_in_its_help() {
    let top = bin().arg("--help").output().unwrap();
    let text = String::from_utf8_lossy(&top.stdout).to_string();
    assert!(text.contains("Examples:"), "{text}");
    // The subcommands as the top-level help lists them.
    let commands: Vec<String> = text
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .filter(|c| c != "help")
        .collect();
    assert!(commands.len() >= 12, "{commands:?}");
    for c in commands {
        let out = bin().args([c.as_str(), "--help"]).output().unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{c}");
        assert!(
            help.contains("Example:\n  dynpush "),
            "`dynpush {c} --help` has no example: {help}"
        );
    }
}

/// `dynpush keygen` makes a secret only its owner can read and never overwrites one; a robot
/// given a secret too short to be a key refuses to start, with the file's name, and exits 2.
#[test]
fn keygen_makes_an_owner_only_secret_and_short_secrets_are_refused() {
    use std::os::unix::fs::PermissionsExt;
    let dir = std::env::temp_dir().join(format!("dynpush-keygen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("team.key");
    let _ = std::fs::remove_file(&file);
    let out = bin().arg("keygen").arg(&file).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stdout).to_string();
    let secret = std::fs::read_to_string(&file).unwrap();
    assert_eq!(secret.trim().len(), 64, "{secret}");
    assert!(
        !said.contains(secret.trim()),
        "the secret is never printed: {said}"
    );
    let mode = std::fs::metadata(&file).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o600);
    let again = bin().arg("keygen").arg(&file).output().unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        secret,
        "not overwritten"
    );

    let short = dir.join("short.key");
    std::fs::write(&short, "too short\n").unwrap();
    let out = bin()
        .args(["robot", "--team", "A", "--id", "1", "--scenario"])
        .arg(scenario("push-no-obstacles.toml"))
        .arg("--team-key-file")
        .arg(&short)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("short.key") && err.contains("at least 16"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn access_control_files_need_a_good_endpoint_and_the_router_needs_its_config() {
    let dir = std::env::temp_dir().join(format!("dynpush-acl-cli-{}", std::process::id()));
    let out = bin()
        .arg("acl")
        .arg(&dir)
        .args(["--router", "not an endpoint"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--router"), "{err}");
    assert!(!dir.exists(), "nothing written for a bad endpoint");
    let out = bin().arg("router").output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--zenoh"), "{err}");
    // Only a match through a router has a router to restart.
    let out = bin()
        .args(["match", "--restart", "router@5"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--zenoh-acl"), "{err}");
    let out = bin()
        .args(["acl", "/proc/dynpush-cannot-be-here"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
