//! A robot's calibration file (docs/src/guide/robot-config.md#calibration): refused with its key
//! before anything starts when it is wrong, and applied by the brain the daemon builds (through
//! its boot record, so a rerun of a traced robot applies it too): a robot whose camera sits
//! turned and off centre, and whose wheels over-read, is localised where it really is.

mod common;

use common::{bin, scenario};
use dynpush::brain::BrainInputs;
use dynpush::calibration::Calibration;
use dynpush::proto::sim_to_robot::{OdometryFrame, PoseMsg, VisionFrame};
use dynpush::proto::Team;
use dynpush::record::trace::BootSpec;

const CALIBRATION: &str = "[camera]\noffset_m = [0.08, -0.03]\nrotation_rad = 0.12\n\
    [odometry]\nscale = [1.06, 0.95, 1.03]\n[kicker]\ntable = [[0.0, 0.0], [100.0, 90.0]]\n";

#[test]
fn a_bad_calibration_file_exits_2_naming_its_key() {
    let dir = std::env::temp_dir().join(format!("dynpush-cal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("a2.toml");
    std::fs::write(&bad, "[odometry]\nscale = [1.0, 3.0, 1.0]\n").unwrap();
    let out = bin()
        .args(["robot", "--team", "A", "--id", "2", "--scenario"])
        .arg(scenario("push-no-obstacles.toml"))
        .arg("--calibration")
        .arg(&bad)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("odometry.scale (vy)") && err.contains("a2.toml"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_calibrated_brain_finds_the_robot_where_it_is() {
    let text = std::fs::read_to_string(scenario("push-no-obstacles.toml")).unwrap();
    let boot = |calibration_toml: Option<String>| BootSpec {
        team: Team::A,
        id: 2,
        scenario_source: "push-no-obstacles".into(),
        scenario_toml: text.clone(),
        seed: 1,
        planner: dynpush::config::Planner::Dynpush,
        push_skill: true,
        share_hz: 10.0,
        wait_for_start: false,
        calibration_toml,
    };
    let cal = Calibration::parse("a2.toml", CALIBRATION).unwrap();
    // Where the robot really is, and what its uncalibrated hardware says.
    let truth = PoseMsg {
        x_m: 1.5,
        y_m: -2.0,
        heading_rad: 0.7,
    };
    let seen = VisionFrame {
        capture_us: 1_000,
        self_pose: Some(truth),
        ball: None,
        obstacles: vec![],
    };
    let seen = cal.distort_vision(&seen);
    let wheels = cal.distort_odometry(&OdometryFrame {
        stamp_us: 1_000,
        vx_mps: 0.0,
        vy_mps: 0.0,
        omega_radps: 0.0,
        ball_held: false,
    });
    let pose_of = |calibration: Option<String>| {
        let (_, mut brain) = boot(calibration).brain().unwrap();
        brain.tick(
            1_000,
            &BrainInputs {
                vision: std::slice::from_ref(&seen),
                odometry: std::slice::from_ref(&wheels),
                team: &[],
            },
        );
        let s = brain.status(1_000);
        (s.pose, s.calibrated)
    };
    let (pose, calibrated) = pose_of(Some(CALIBRATION.into()));
    assert!(calibrated);
    assert!((pose[0] - truth.x_m).abs() < 1e-9, "{pose:?}");
    assert!((pose[1] - truth.y_m).abs() < 1e-9, "{pose:?}");
    assert!((pose[2] - truth.heading_rad).abs() < 1e-9, "{pose:?}");
    // Without it, the robot believes the camera: 8.5 cm and 0.12 rad off.
    let (pose, calibrated) = pose_of(None);
    assert!(!calibrated);
    let off = (pose[0] - truth.x_m).hypot(pose[1] - truth.y_m);
    assert!(off > 0.08, "{pose:?}");
    assert!(
        (pose[2] - truth.heading_rad - 0.12).abs() < 1e-9,
        "{pose:?}"
    );
}

/// In the lab: both robots of the two-obstacle drill with the example file's imperfections
/// (camera 6 cm off centre and 0.08 rad turned, wheels 4–6 % off, kicker 11 % strong) miss
/// pushes; their brains applying the same file make them score as ideal robots do.
#[test]
fn in_the_lab_an_uncalibrated_pair_scores_less_than_a_calibrated_one() {
    let cal = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("deploy/robots/calibration-example.toml");
    let cal = cal.display().to_string();
    let run = |calibrated: bool| {
        let mut args = vec![
            "--trials".to_string(),
            "60".into(),
            "--imperfect".into(),
            format!("A1={cal}"),
            "--imperfect".into(),
            format!("A2={cal}"),
        ];
        if calibrated {
            args.push("--calibrated".into());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        common::eval_json(&scenario("push-two-obstacles.toml"), &args)["successes"]
            .as_u64()
            .unwrap()
    };
    let (uncalibrated, calibrated) = (run(false), run(true));
    println!("successes of 60: uncalibrated {uncalibrated}, calibrated {calibrated}");
    assert!(calibrated >= 58, "{calibrated}");
    assert!(
        uncalibrated + 5 <= calibrated,
        "{uncalibrated} vs {calibrated}"
    );
    // A robot the scenario lacks, or a file that is not a calibration: exit 2 naming it.
    for (arg, says) in [
        (format!("A7={cal}"), "no robot A7"),
        ("A2=/nonexistent.toml".to_string(), "/nonexistent.toml"),
        ("A2".to_string(), "ROBOT=FILE"),
    ] {
        let out = bin()
            .args(["eval", "--trials", "1", "--imperfect", &arg, "--scenario"])
            .arg(scenario("push-two-obstacles.toml"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{arg}: {err}");
        assert!(err.contains(says), "{arg}: {err}");
    }
}

/// The sim gives a robot the file's imperfections too (`sim --imperfect`): headless, the run
/// with an imperfect passer is another run than the ideal one; a robot the scenario lacks, or a
/// file that is not one, is refused before anything runs.
#[test]
fn the_sim_gives_a_robot_a_calibration_file_s_imperfections() {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("deploy/robots/calibration-example.toml");
    let run = |extra: &[String]| {
        common::without_timing(common::stdout_json(
            bin()
                .args(["sim", "--headless", "--json", "--scenario"])
                .arg(scenario("push-two-obstacles.toml"))
                .args(extra),
        ))
    };
    let imperfect = ["--imperfect".to_string(), format!("A1={}", file.display())];
    let ideal = run(&[]);
    let off = run(&imperfect);
    assert_ne!(ideal, off, "the imperfect passer's run is another run");
    assert_eq!(off, run(&imperfect), "and the same one every time");
    let refused = |args: &[String]| {
        let out = bin()
            .args(["sim", "--headless", "--scenario"])
            .arg(scenario("push-two-obstacles.toml"))
            .args(args)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let err = refused(&["--imperfect".into(), format!("B7={}", file.display())]);
    assert!(err.contains("no robot B7"), "{err}");
    let err = refused(&["--imperfect".into(), "A1=/nonexistent.toml".into()]);
    assert!(err.contains("--imperfect A1="), "{err}");
}
