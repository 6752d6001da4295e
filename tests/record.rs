//! Recordings (issue 13): a whole 5v5 game recorded as processes reads back in an independent
//! MCAP reader with the counts the recorder reported, and every robot's brain, fed its
//! recorded inputs, gives the recorded outputs tick for tick; a lab trial recorded again from
//! its seed is the same trial.

mod common;

use std::collections::BTreeMap;

use common::{bin, eval_json, failures_of, in_private_netns, python_with, scenario};
use serde_json::Value;

#[test]
fn a_recorded_5v5_game_reads_back_elsewhere_and_every_brain_reruns_identically() {
    if !in_private_netns(
        "a_recorded_5v5_game_reads_back_elsewhere_and_every_brain_reruns_identically",
    ) {
        return;
    }
    let dir = std::env::temp_dir().join(format!("dynpush-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("game.mcap");
    let out = bin()
        .args([
            "match",
            "--format",
            "5v5",
            "--half-s",
            "6",
            "--port",
            "0",
            "--no-view",
            "--json",
        ])
        .arg("--record")
        .arg(&file)
        .output()
        .expect("run dynpush match --record");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    let rec = &v["recording"];
    assert_eq!(rec["dropped"], 0, "{rec}");
    assert!(rec["rejected"].as_object().unwrap().is_empty(), "{rec}");
    let per_topic: BTreeMap<String, u64> =
        serde_json::from_value(rec["per_topic"].clone()).unwrap();
    // Every kind of message, of every robot: sensor frames, commands, shares (off the teams'
    // multicast groups), statuses, plans, traces; ground truth, placements, both teams' referee.
    for team in ["A", "B"] {
        for id in 1..=5 {
            for k in [
                "sim/{t}/{i}/vision",
                "sim/{t}/{i}/odom",
                "sim/{t}/{i}/cmd",
                "team/{t}/{i}/share",
                "team/{t}/{i}/status",
                "team/{t}/{i}/plan",
                "team/{t}/{i}/trace",
                "team/{t}/{i}/boot",
            ] {
                let key = format!(
                    "dynpush/{}",
                    k.replace("{t}", team).replace("{i}", &id.to_string())
                );
                assert!(
                    per_topic.get(&key).copied().unwrap_or(0) > 0,
                    "{key} missing: {per_topic:?}"
                );
            }
        }
        assert!(
            per_topic[&format!("dynpush/team/{team}/referee")] >= 4,
            "{per_topic:?}"
        );
    }
    // Ground truth for the whole game: what the recorder kept and what it counted as missed
    // (from the sim's sequence numbers) make up what the sim published. How much is kept
    // depends on the load: 40-60 % of it here, with ten daemons on 2 cores (a fixed floor of
    // 500 kept made this test fail on a busy run).
    let published = v["sim"]["world_published"].as_u64().unwrap();
    assert!(published > 0, "{v}");
    let kept = per_topic["dynpush/sim/world"];
    let missed = rec["missed"]["dynpush/sim/world"].as_u64().unwrap_or(0);
    assert!(kept > 0, "{per_topic:?}");
    assert!(
        (kept + missed) as f64 >= 0.95 * published as f64 && kept + missed <= published + 1,
        "kept {kept} + missed {missed} against {published} published"
    );
    assert!(per_topic["dynpush/sim/place"] >= 1, "{per_topic:?}");

    // The independent reader sees what the recorder wrote.
    if let Some(py) = python_with("mcap") {
        let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/read_mcap.py");
        let o = std::process::Command::new(py)
            .arg(script)
            .arg(&file)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let r: Value = serde_json::from_slice(&o.stdout).unwrap();
        let counts: BTreeMap<String, u64> = serde_json::from_value(r["counts"].clone()).unwrap();
        assert_eq!(counts, per_topic);
        assert_eq!(r["statistics_messages"], rec["messages"]);
        assert!(r["chunk_indexes"].as_u64().unwrap() >= 1, "{r}");
        assert!(
            r["invalid"].as_array().unwrap().is_empty(),
            "{}",
            r["invalid"]
        );
        assert!(
            r["backwards"].as_object().unwrap().is_empty(),
            "{}",
            r["backwards"]
        );
        assert_eq!(r["log_start_ns"], rec["start_ns"]);
        assert_eq!(r["log_end_ns"], rec["end_ns"]);
        assert_eq!(r["schemas"]["dynpush/sim/world"], "dynpush.WorldSnapshot");
        assert_eq!(r["schemas"]["dynpush/team/B/worldstate"], "MSLWMD");
        assert_eq!(r["encodings"]["dynpush/team/A/3/share"], "json");
        // The recording spans the game: from before the first half to after its end.
        let span_s =
            (rec["end_ns"].as_u64().unwrap() - rec["start_ns"].as_u64().unwrap()) as f64 * 1e-9;
        assert!(span_s > 12.0, "{span_s}");
    }

    // Every robot's brain, rebuilt from its boot record and fed its recorded inputs.
    let o = bin()
        .arg("replay")
        .arg(&file)
        .args(["--rerun", "all", "--json"])
        .output()
        .expect("run dynpush replay --rerun");
    let r: Value = serde_json::from_slice(&o.stdout).expect("rerun JSON");
    assert!(o.status.success(), "{r}");
    assert_eq!(r["identical"], true, "{r}");
    let robots = r["file_robots"].as_array().unwrap();
    assert_eq!(robots.len(), 10, "{r}");
    for x in robots {
        assert_eq!(x["result"]["verdict"], "identical", "{x}");
        assert!(x["result"]["ticks"].as_u64().unwrap() > 10_000, "{x}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_changed_input_is_found_at_its_tick_and_a_damaged_recording_is_refused() {
    use dynpush::record::rerun::{rerun, Rerun};
    use dynpush::record::trace::BootSpec;
    use dynpush::record::Recording;
    use dynpush::sim::Lockstep;

    // The lab's lockstep records the same ticks a traced daemon publishes.
    let path = scenario("push-no-obstacles.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let file = dynpush::scenario::ScenarioFile::parse("push-no-obstacles", &text).unwrap();
    let scn = file.resolve(file.seed);
    let mut ls = Lockstep::new(&scn);
    ls.record_ticks();
    for _ in 0..3000 {
        ls.step();
    }
    let r = &scn.robots[0];
    let boot = BootSpec {
        team: r.team,
        id: r.id,
        scenario_source: "push-no-obstacles".into(),
        scenario_toml: text,
        seed: file.seed,
        planner: dynpush::config::Planner::Dynpush,
        push_skill: true,
        share_hz: 10.0,
        wait_for_start: false,
        calibration_toml: None,
    };
    let mut ticks = ls.recording.as_ref().unwrap().ticks[0].clone();
    assert_eq!(
        rerun(&boot, &ticks).unwrap(),
        Rerun::Identical { ticks: 3000 }
    );
    // One odometry frame a little different: the rerun names the first tick that moved.
    let k = ticks
        .iter()
        .position(|t| {
            t.tick > 1500
                && t.inputs
                    .iter()
                    .any(|i| matches!(i, dynpush::brain::BrainInput::Odometry(_)))
        })
        .unwrap();
    for i in &mut ticks[k].inputs {
        if let dynpush::brain::BrainInput::Odometry(o) = i {
            o.vx_mps += 0.5;
        }
    }
    match rerun(&boot, &ticks).unwrap() {
        Rerun::Differs { tick, field, .. } => {
            assert!(tick >= ticks[k].tick, "{tick}");
            assert!(
                field.starts_with("cmd") || field.starts_with("share"),
                "{field}"
            );
        }
        other => panic!("a changed input went unnoticed: {other:?}"),
    }
    // A trace with a gap, or one that starts late, is refused rather than compared.
    let mut gap = ls.recording.as_ref().unwrap().ticks[0].clone();
    gap.remove(10);
    assert!(rerun(&boot, &gap)
        .unwrap_err()
        .to_string()
        .contains("missing"));
    assert!(rerun(&boot, &gap[20..])
        .unwrap_err()
        .to_string()
        .contains("starts at tick"));

    // A recording cut short, or not one at all, is a clear error from `dynpush replay`.
    let dir = std::env::temp_dir().join(format!("dynpush-damaged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.mcap");
    let (_, stats) = dynpush::lab::record_trial(
        &file,
        0,
        file.seed,
        &dynpush::sim::RunOptions::default(),
        std::fs::File::create(&good).unwrap(),
    )
    .unwrap();
    let bytes = std::fs::read(&good).unwrap();
    assert_eq!(bytes.len() as u64, stats.bytes);
    assert!(Recording::parse(&bytes).is_ok());
    for (name, data) in [
        ("cut.mcap", &bytes[..bytes.len() / 3]),
        ("junk.mcap", &b"not a recording"[..]),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, data).unwrap();
        let o = bin()
            .arg("replay")
            .arg(&p)
            .args(["--rerun", "all"])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("corrupt") || err.contains("truncated") || err.contains("not an MCAP"),
            "{name}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_lab_trial_recorded_from_its_seed_is_the_same_trial() {
    let file = dynpush::scenario::ScenarioFile::load(&scenario("push-two-obstacles.toml")).unwrap();
    let opts = dynpush::sim::RunOptions::default();
    for index in 0..3 {
        let seed = dynpush::lab::trial_seed(file.seed, index);
        let plain = dynpush::lab::run_trial(&file, index, seed, &opts, false);
        let mut buf = Vec::new();
        let (again, stats) =
            dynpush::lab::record_trial(&file, index, seed, &opts, &mut buf).unwrap();
        assert_eq!(again.outcome, plain.outcome);
        assert_eq!(again.sim_time_s, plain.sim_time_s);
        let rec = dynpush::record::Recording::parse(&buf).unwrap();
        let worlds = rec
            .messages
            .iter()
            .filter(|m| rec.topic(m) == "dynpush/sim/world")
            .count();
        // Ground truth every 10 ms of the trial (the referee's look, as the sim server
        // publishes it).
        let expect = (plain.sim_time_s / 0.01).round() as i64;
        assert!((worlds as i64 - expect).abs() <= 1, "{worlds} vs {expect}");
        assert!(rec
            .messages
            .iter()
            .any(|m| rec.topic(m) == "dynpush/team/A/1/share"));
        assert!(rec.messages.iter().any(|m| rec.topic(m).ends_with("/plan")));
        assert_eq!(stats.messages as usize, rec.messages.len());
    }
}

#[test]
fn eval_writes_each_failed_trial_as_a_recording_that_replays() {
    let dir = std::env::temp_dir().join(format!("dynpush-failures-{}", std::process::id()));
    // The report's first pusher speed law fails often: failures to write.
    let v = eval_json(
        &scenario("push-no-obstacles.toml"),
        &[
            "--trials",
            "12",
            "--planner",
            "report2013",
            "--record-failures",
            dir.to_str().unwrap(),
        ],
    );
    // Failures only: a declined trial is not recorded.
    let failed = failures_of(&v);
    assert!(failed > 0, "no failure to record: {v}");
    let written = v["recorded_failures"].as_array().unwrap();
    assert_eq!(written.len() as u64, failed);
    for w in written {
        let path = std::path::PathBuf::from(w["file"].as_str().unwrap());
        assert!(path.starts_with(&dir), "{w}");
        let rec = dynpush::record::Recording::open(&path).unwrap();
        assert_eq!(rec.messages.len() as u64, w["messages"].as_u64().unwrap());
        assert!(rec
            .messages
            .iter()
            .any(|m| rec.topic(m) == "dynpush/sim/world"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
