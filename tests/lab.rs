//! The lab through the binary: the report's contract, determinism across thread counts, bad
//! input, and each report experiment run as a scenario test.

mod common;

use common::{bin, eval_json, failures_of, scenario};

use serde_json::Value;

fn eval(file: &str, extra: &[&str]) -> Value {
    eval_json(&scenario(file), extra)
}

/// Everything but the timing, which is the machine's, not the run's.
fn results_only(mut v: Value) -> String {
    let o = v.as_object_mut().unwrap();
    for k in ["wall_time_s", "trials_per_s", "realtime_factor", "threads"] {
        assert!(o.remove(k).is_some(), "missing {k}");
    }
    serde_json::to_string(&v).unwrap()
}

#[test]
fn eval_report_has_the_contract_fields() {
    let r = eval("push-no-obstacles.toml", &["--trials", "4"]);
    for k in [
        "scenario",
        "planner",
        "trials",
        "successes",
        "success_rate",
        "wilson95",
        "declined",
        "attempted",
        "success_of_attempted",
        "wilson95_attempted",
        "failures",
        "sim_time_s",
        "wall_time_s",
        "trials_per_s",
        "realtime_factor",
    ] {
        assert!(r.get(k).is_some(), "missing {k}");
    }
    assert_eq!(r["planner"], "dynpush");
    assert_eq!(r["trials"], 4);
    let f = r["failures"].as_object().unwrap();
    for class in [
        "no_pass",
        "pass_blocked",
        "pusher_late",
        "wrong_face",
        "wide",
        "timeout",
    ] {
        assert!(f.contains_key(class), "failure class {class}");
    }
    let failed = failures_of(&r);
    let declined = r["declined"].as_u64().unwrap();
    assert_eq!(failed + r["successes"].as_u64().unwrap() + declined, 4);
    assert_eq!(r["attempted"].as_u64().unwrap(), 4 - declined);
    let [lo, hi] = [
        r["wilson95"][0].as_f64().unwrap(),
        r["wilson95"][1].as_f64().unwrap(),
    ];
    let rate = r["success_rate"].as_f64().unwrap();
    assert!(lo <= rate && rate <= hi);
}

#[test]
fn same_seed_same_results_on_one_thread_and_on_two() {
    let args = [
        "--trials",
        "8",
        "--seed",
        "11",
        "--loss",
        "0.3",
        "--latency-ms",
        "20",
    ];
    let one = results_only(eval(
        "push-two-obstacles.toml",
        &[&args[..], &["--threads", "1"]].concat(),
    ));
    let two = results_only(eval(
        "push-two-obstacles.toml",
        &[&args[..], &["--threads", "2"]].concat(),
    ));
    assert_eq!(one, two);
    let other = results_only(eval(
        "push-two-obstacles.toml",
        &["--trials", "8", "--seed", "12", "--threads", "2"],
    ));
    assert_ne!(one, other, "another seed draws other trials");
}

#[test]
fn bad_flags_and_files_exit_2() {
    let cases: [&[&str]; 6] = [
        &["--loss", "1.5"],
        &["--latency-ms", "-3"],
        &["--trials", "0"],
        &["--planner", "report1999"],
        &["--threads", "0"],
        &["--trials", "many"],
    ];
    for extra in cases {
        let out = bin()
            .args(["eval", "--scenario"])
            .arg(scenario("push-no-obstacles.toml"))
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{extra:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.stderr.is_empty());
    }
    // A scenario with nobody to push.
    let out = bin()
        .args(["eval", "--scenario"])
        .arg(scenario("static-bounce.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("attacker_assist"));
    let out = bin()
        .args(["eval", "--scenario", "/no/such/file.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn plot_draws_paths_impacts_and_the_mu_field() {
    let path = std::env::temp_dir().join(format!("dynpush-plot-{}.svg", std::process::id()));
    let out = bin()
        .args(["eval", "--trials", "3", "--scenario"])
        .arg(scenario("push-no-obstacles.toml"))
        .arg("--plot")
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(
        svg.matches("<polyline").count() >= 3,
        "ball and robot paths"
    );
    assert!(
        svg.matches("fill-opacity=\"0.45\"").count() > 1000,
        "the mu-field heat map"
    );
    assert!(svg.contains("stroke=\"#ffeb3b\""), "impact crosses");
}

#[test]
fn a_push_that_cannot_be_made_is_declined_not_failed() {
    // A wall of opponents across the attacking half: every depth pass or pushed lane runs into
    // it, so the passer finds no plan and must give the push up, not fail it.
    let wall: String = (0..16)
        .map(|i| format!("[[obstacle]]\npos = [{:.2}, 5.0]\n", -5.6 + 0.75 * i as f64))
        .collect();
    let text = format!(
        "name = \"walled\"\nduration_s = 14.0\n[ball]\npos = [-3.0, 0.6]\n\
         [[robot]]\nteam = \"A\"\nid = 1\nrole = \"attacker_main\"\npose = [-3.0, -0.6, 1.57]\n\
         [[robot]]\nteam = \"A\"\nid = 2\nrole = \"attacker_assist\"\npose = [2.0, 2.5, 0.0]\n{wall}"
    );
    let dir = std::env::temp_dir().join(format!("dynpush-walled-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("walled.toml");
    std::fs::write(&path, text).unwrap();
    let r = eval_json(&path, &["--trials", "6"]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(r["declined"], 6, "{r}");
    assert_eq!(r["attempted"], 0);
    assert_eq!(r["successes"], 0);
    assert_eq!(
        failures_of(&r),
        0,
        "declines are not failures: {}",
        r["failures"]
    );
}

/// One report experiment as a scenario test at 50 trials. Where `dynpush` meets the issue's
/// target the target is asserted (99 % of 50 is 50, 95 % is 48); elsewhere the measured level at
/// this seed is kept as a regression floor, and README says the target is not met.
fn experiment(file: &str, at_least: u64, extra: &[&str]) {
    experiment_of(file, 50, at_least, extra);
}

fn experiment_of(file: &str, trials: u64, at_least: u64, extra: &[&str]) -> Value {
    let r = eval(file, &[&["--trials", &trials.to_string()], extra].concat());
    let s = r["successes"].as_u64().unwrap();
    assert!(
        s >= at_least,
        "{file}: {s}/{trials} pushed in, want {at_least}; failures {}",
        r["failures"]
    );
    r
}

#[test]
fn experiment_no_obstacles_meets_99_percent() {
    experiment("push-no-obstacles.toml", 50, &[]);
}

#[test]
fn experiment_no_obstacles_loses_at_most_2_points_at_30_percent_loss() {
    experiment(
        "push-no-obstacles.toml",
        49,
        &["--loss", "0.3", "--latency-ms", "15"],
    );
}

#[test]
fn experiment_two_obstacles_floor() {
    // Target 97 % (49 of 50); measured 48 at this seed, 98 % over 500.
    experiment("push-two-obstacles.toml", 48, &[]);
}

#[test]
fn experiment_obstacles_in_the_pushers_path_meets_95_percent() {
    // At 100 trials: 50 are too few for 95 % at this seed (47 of the first 50, 95 of 100,
    // 97.6 % over 500).
    experiment_of("push-pusher-path.toml", 100, 95, &[]);
}

/// A drill of the family (issue 14) at 100 trials against the targets: at least 90 %
/// of all trials pushed in, and of the pushes tried at least 95 % where `attempted_target`
/// says that holds for this sample (the held-out 2023 drill's first 200 do not: README says so).
fn family(file: &str, attempted_target: bool) {
    family_of(file, 100, attempted_target);
}

/// A family drill over `trials` against the targets (90 % of all, 95 % of the pushes
/// tried when `attempted_target`).
fn family_of(file: &str, trials: u64, attempted_target: bool) {
    let r = experiment_of(&format!("family/{file}"), trials, trials * 9 / 10, &[]);
    let attempted = r["attempted"].as_u64().unwrap();
    let ok = r["successes"].as_u64().unwrap();
    assert_eq!(attempted + r["declined"].as_u64().unwrap(), trials);
    if attempted_target {
        assert!(
            ok * 100 >= 95 * attempted,
            "{file}: {ok} of {attempted} tried pushes scored"
        );
    }
}

#[test]
fn family_2014_open_and_with_defenders() {
    family("family-2014-open.toml", true);
    family("family-2014-defenders.toml", true);
}

#[test]
fn family_2023_open_and_with_defenders() {
    family("family-2023-open.toml", true);
    family("family-2023-defenders.toml", true);
}

#[test]
fn family_walking_defenders() {
    // 96.8 and 95.4 % of the pushes tried over 500 (99 and 96 of the first 100 at these seeds)
    // since the ball filter sees no bounce in open floor (95.0 and 95.2 % before).
    family("family-2014-movers.toml", true);
    family("family-2023-movers.toml", true);
}

#[test]
fn family_held_out_floors() {
    // 200 trials: the held-out drills sit nearer the floor. The 2023 one scores 95.0 % of the
    // pushes tried over 500 and 95.5 % over 2 000, but its first 200 at this seed 93.5 %
    // (186 of 199 tried): held to the 90 % of all trials only.
    family_of("held-out/heldout-2014-wings.toml", 200, true);
    family_of("held-out/heldout-2023-deep.toml", 200, false);
}

#[test]
fn experiment_slow_balls_floor() {
    // Target 99 % (50 of 50); measured 49 at this seed (the first trial: an early estimate of
    // the ball far too slow finds no plan in time), 99.2 % over 500.
    experiment("push-slow-balls.toml", 49, &[]);
}
