//! Robot profiles reach the world: a team given a real team's profile drives, turns and sees
//! by that profile's figures, the other team by the world's own, on one field.

use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::Team;
use dynpush::scenario::ScenarioFile;
use dynpush::sensors::SensorFrame;
use dynpush::sim::WorldSide;

const TWO_ROBOTS: &str = r#"
name = "profiles"
field = "msl2014"
duration_s = 5.0
seed = 3

[profiles]
A = "falcons-2022"

[[robot]]
team = "A"
id = 1
role = "goto"
pose = [-3.0, -5.0, 0.0]
target = [-3.0, -5.0, 0.0]

[[robot]]
team = "B"
id = 1
role = "goto"
pose = [3.0, -5.0, 0.0]
target = [3.0, -5.0, 0.0]
"#;

#[test]
fn each_team_drives_and_sees_by_its_own_profile() {
    let file = ScenarioFile::parse("profiles", TWO_ROBOTS).unwrap();
    let scn = file.resolve(file.seed);
    let (falcons, world) = (scn.params_of(Team::A).clone(), scn.params.clone());
    assert_eq!(falcons.robot.v_max_mps, 1.8, "the file's figure");
    assert!(
        world.robot.v_max_mps > 2.0,
        "the world's own robots are faster"
    );
    let mut side = WorldSide::new(&scn);
    // Flat out forward (robot +y is field +y at heading 0) for 3 s, turning as fast as asked.
    let cmd = RobotCommand {
        vy_mps: 10.0,
        omega_radps: 0.0,
        ..RobotCommand::HALT
    };
    let mut frames = [0u32; 2];
    let mut top = [0.0f64; 2];
    for _ in 0..3000 {
        side.set_command(0, cmd);
        side.set_command(1, cmd);
        side.step();
        while let Some(d) = side.pop_due(side.now_us()) {
            if matches!(d.frame, SensorFrame::Vision(_)) {
                frames[d.robot] += 1;
            }
        }
        for (i, t) in top.iter_mut().enumerate() {
            *t = t.max(side.world.robots[i].vel.v_mps.norm());
        }
    }
    assert!(
        (top[0] - falcons.robot.v_max_mps).abs() < 0.02,
        "team A tops out at its profile's speed: {:.3}",
        top[0]
    );
    assert!(
        (top[1] - world.robot.v_max_mps).abs() < 0.02,
        "team B at the world's: {:.3}",
        top[1]
    );
    // 3 s of frames at each robot's own camera rate (the first frame's phase is random).
    for (i, rate) in [falcons.vision.rate_hz, world.vision.rate_hz]
        .into_iter()
        .enumerate()
    {
        let expected = 3.0 * rate;
        assert!(
            (f64::from(frames[i]) - expected).abs() <= 2.0,
            "robot {i}: {} vision frames, {expected} expected at {rate} Hz",
            frames[i]
        );
    }
}

#[test]
fn a_scenario_naming_an_unknown_profile_is_refused_with_the_names_there_are() {
    let text = TWO_ROBOTS.replace("falcons-2022", "falcons-1999");
    let e = ScenarioFile::parse("profiles", &text)
        .unwrap_err()
        .to_string();
    assert!(e.contains("profiles.A"), "{e}");
    assert!(e.contains("cambada-2015"), "{e}");
    let text = TWO_ROBOTS.replace("A = ", "C = ");
    assert!(ScenarioFile::parse("profiles", &text).is_err());
}
