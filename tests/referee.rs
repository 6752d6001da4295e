//! Robots obeying the referee, in lockstep with the world (the same brains the daemons run):
//! parking beside the field, keeping clear at the other team's set piece, a substituted robot
//! leaving the field while its partner plays on.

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
    let half_width = ls.world.field.half_width();
    for (i, r) in ls.world.robots.iter().enumerate() {
        let target = ls.brains[i]
            .referee_mode()
            .target(&ls.world.field, r.team, r.id, r.pose, None)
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
    let ball: Vec2 = ls.world.ball.pos;
    for (i, r) in ls.world.robots.iter().enumerate() {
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
    let half_width = ls.world.field.half_width();
    let a2 = &ls.world.robots[1];
    assert!(a2.pose.pos.x < -half_width, "A2 at {:?}", a2.pose.pos);
    assert_eq!(ls.brains[1].referee_mode(), RefereeMode::LeaveField);
    assert_eq!(ls.brains[0].referee_mode(), RefereeMode::Play);
}
