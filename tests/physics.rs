//! The world's physics, driven directly (no brains): bounce laws, friction, energy, tunnelling,
//! bodies kept apart, goals and outs, kicker and handler.

use dynpush::field::{Field, GoalSide};
use dynpush::geom::{Pose2, Vec2};
use dynpush::params::WorldParams;
use dynpush::physics::footprint::Face;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::Team;
use dynpush::world::{Event, EventKind, Obstacle, RobotSpec, World};
use proptest::prelude::*;
use std::f64::consts::PI;

const E: f64 = 0.71;

fn world_with(params: WorldParams, robots: &[Pose2], ball: Vec2, vel: Vec2) -> World {
    let specs: Vec<RobotSpec> = robots
        .iter()
        .enumerate()
        .map(|(i, p)| RobotSpec {
            team: Team::A,
            id: i as u8 + 1,
            pose: *p,
        })
        .collect();
    World::new(params, Field::MSL2014, &specs, vec![], ball, vel, 1)
}

fn frictionless() -> WorldParams {
    let mut p = WorldParams::default();
    p.contact.friction_mu = 0.0;
    p.ball.a_roll_mps2 = 0.0;
    p
}

fn run_until_contact(w: &mut World, max_steps: usize) -> Option<Event> {
    for _ in 0..max_steps {
        if let Some(e) = w.step().into_iter().find(|e| e.kind == EventKind::Contact) {
            return Some(e);
        }
    }
    None
}

fn v(a: [f64; 2]) -> Vec2 {
    Vec2::new(a[0], a[1])
}

#[test]
fn still_face_mirrors_the_ball_with_normal_speed_times_e() {
    // Robot at the origin facing +x: its left push face looks along +y.
    let vin = Vec2::new(0.8, -2.5);
    let mut w = world_with(
        frictionless(),
        &[Pose2::new(0.0, 0.0, 0.0)],
        Vec2::new(-0.3, 1.5),
        vin,
    );
    let e = run_until_contact(&mut w, 2000).expect("the ball reaches the face");
    assert_eq!(e.face, Some(Face::Left));
    let out = v(e.ball_vel_out.unwrap());
    assert!((out.x - vin.x).abs() < 1e-9, "tangential kept: {out:?}");
    assert!(
        (out.y - E * 2.5).abs() < 1e-9,
        "normal mirrored × e: {out:?}"
    );
}

#[test]
fn moving_face_gives_one_plus_e_u_minus_e_v() {
    // The robot drives its left face (+y) into an oncoming ball at 1.2 m/s.
    let mut w = world_with(
        frictionless(),
        &[Pose2::new(0.0, 0.0, 0.0)],
        Vec2::new(0.05, 2.0),
        Vec2::new(0.0, -2.0),
    );
    w.robots[0].vel.v_mps = Vec2::new(0.0, 1.2);
    // Robot frame equals field frame at heading 0.
    let drive = RobotCommand {
        vy_mps: 1.2,
        ..RobotCommand::HALT
    };
    w.set_command(0, drive);
    let mut hit = None;
    for _ in 0..2000 {
        w.set_command(0, drive);
        if let Some(e) = w.step().into_iter().find(|e| e.kind == EventKind::Contact) {
            hit = Some(e);
            break;
        }
    }
    let e = hit.expect("contact");
    assert_eq!(e.face, Some(Face::Left));
    let (vin, out, u, n) = (
        v(e.ball_vel_in.unwrap()),
        v(e.ball_vel_out.unwrap()),
        v(e.face_vel.unwrap()),
        v(e.normal.unwrap()),
    );
    assert!(u.y > 1.1, "the face was moving: {u:?}");
    let expect = (1.0 + E) * u.dot(n) - E * vin.dot(n);
    assert!(
        (out.dot(n) - expect).abs() < 1e-9,
        "{} vs {}",
        out.dot(n),
        expect
    );
}

#[test]
fn spinning_robot_face_velocity_includes_omega_cross_r() {
    let mut w = world_with(
        frictionless(),
        &[Pose2::new(0.0, 0.0, 0.0)],
        Vec2::new(0.1, 1.0),
        Vec2::new(0.0, -2.0),
    );
    let spin = RobotCommand {
        omega_radps: 4.0,
        ..RobotCommand::HALT
    };
    w.robots[0].vel.omega_radps = 4.0;
    let mut hit = None;
    for _ in 0..2000 {
        w.set_command(0, spin);
        if let Some(e) = w.step().into_iter().find(|e| e.kind == EventKind::Contact) {
            hit = Some(e);
            break;
        }
    }
    let e = hit.expect("contact");
    let u = v(e.face_vel.unwrap());
    let r = w.robots[0].pose.pos;
    let contact = v(e.ball_pos) - v(e.normal.unwrap()) * 0.11;
    let expect = (contact - r).perp() * w.robots[0].vel.omega_radps;
    assert!((u - expect).norm() < 0.05, "{u:?} vs {expect:?}");
    assert!(u.norm() > 0.5);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Against a still housing the ball never gains energy, and friction takes at most
    /// μ·(1+e)·|v_n| of the sliding speed.
    #[test]
    fn energy_never_grows_against_a_still_face(
        heading in -PI..PI, angle in -PI..PI, offset in -0.3f64..0.3, speed in 0.3f64..8.0
    ) {
        let mut p = WorldParams::default();
        p.ball.a_roll_mps2 = 0.0;
        let dir = Vec2::from_angle(angle);
        let start = -dir * 1.5 + dir.perp() * offset;
        let mut w = world_with(p, &[Pose2::new(0.0, 0.0, heading)], start, dir * speed);
        if let Some(e) = run_until_contact(&mut w, 3000) {
            let (vin, out, n) = (v(e.ball_vel_in.unwrap()), v(e.ball_vel_out.unwrap()), v(e.normal.unwrap()));
            prop_assert!(out.norm() <= vin.norm() + 1e-9, "{} > {}", out.norm(), vin.norm());
            let t = n.perp();
            let loss = vin.dot(t).abs() - out.dot(t).abs();
            prop_assert!(loss <= 0.1 * (1.0 + E) * vin.dot(n).abs() + 1e-9);
            prop_assert!(loss >= -1e-9, "friction never speeds the sliding up");
        }
    }

    /// An 8 m/s ball aimed at a robot (still or spinning, any heading) never passes through it:
    /// at no step is the ball centre closer to the housing than its radius (minus a hair).
    #[test]
    fn fast_ball_never_tunnels(heading in -PI..PI, angle in -PI..PI,
                               offset in -0.2f64..0.2, spin in -6.0f64..6.0) {
        let mut p = WorldParams::default();
        p.ball.a_roll_mps2 = 0.0;
        let dir = Vec2::from_angle(angle);
        let start = -dir * 1.0 + dir.perp() * offset;
        let mut w = world_with(p, &[Pose2::new(0.0, 0.0, heading)], start, dir * 8.0);
        w.robots[0].vel.omega_radps = spin;
        let cmd = RobotCommand { omega_radps: spin, ..RobotCommand::HALT };
        let mut touched = false;
        for _ in 0..400 {
            w.set_command(0, cmd);
            touched |= w.step().iter().any(|e| e.kind == EventKind::Contact);
            let q = w.robots[0].pose.field_to_robot(w.ball.pos);
            let d = w.footprint().nearest(q).signed_distance;
            prop_assert!(d > 0.11 - 1e-3, "ball inside the housing: {d}");
        }
        prop_assert!(touched);
    }
}

#[test]
fn fast_ball_head_on_comes_back() {
    for k in 0..16 {
        let heading = k as f64 * std::f64::consts::TAU / 16.0;
        let mut p = WorldParams::default();
        p.ball.a_roll_mps2 = 0.0;
        let mut w = world_with(
            p,
            &[Pose2::new(0.0, 0.0, heading)],
            Vec2::new(0.0, -1.0),
            Vec2::new(0.0, 8.0),
        );
        for _ in 0..500 {
            w.step();
        }
        assert!(
            w.ball.pos.y < -0.3,
            "heading {heading}: ball at {:?}",
            w.ball.pos
        );
        assert!(w.ball.vel.y < 0.0);
    }
}

#[test]
fn robots_never_overlap_robots_obstacles_or_goals() {
    let p = WorldParams::default();
    let rb = p.robot.body_radius_m();
    let specs = [
        RobotSpec {
            team: Team::A,
            id: 1,
            pose: Pose2::new(-2.0, 3.0, 0.0),
        },
        RobotSpec {
            team: Team::B,
            id: 1,
            pose: Pose2::new(2.0, 3.0, 0.0),
        },
        RobotSpec {
            team: Team::A,
            id: 2,
            pose: Pose2::new(0.5, 6.0, 0.0),
        },
    ];
    let obstacles = vec![Obstacle {
        pos: Vec2::new(0.0, 3.0),
        vel: Vec2::ZERO,
        radius_m: 0.25,
    }];
    let mut w = World::new(
        p.clone(),
        Field::MSL2014,
        &specs,
        obstacles,
        Vec2::new(4.0, 0.0),
        Vec2::ZERO,
        3,
    );
    // Two drive head-on into the obstacle between them; the third into the goal.
    let cmds = [
        RobotCommand {
            vx_mps: 2.5,
            ..RobotCommand::HALT
        },
        RobotCommand {
            vx_mps: -2.5,
            ..RobotCommand::HALT
        },
        RobotCommand {
            vy_mps: 2.5,
            ..RobotCommand::HALT
        },
    ];
    let (gmin, gmax) = Field::MSL2014.goal_box(GoalSide::PlusY);
    for _ in 0..4000 {
        for (i, c) in cmds.iter().enumerate() {
            w.set_command(i, *c);
        }
        w.step();
        for i in 0..3 {
            let pi = w.robots[i].pose.pos;
            for j in (i + 1)..3 {
                assert!(pi.distance(w.robots[j].pose.pos) >= 2.0 * rb - 1e-9);
            }
            assert!(pi.distance(Vec2::new(0.0, 3.0)) >= rb + 0.25 - 1e-9);
            let q = Vec2::new(pi.x.clamp(gmin.x, gmax.x), pi.y.clamp(gmin.y, gmax.y));
            assert!(
                q.distance(pi) >= rb - 1e-9,
                "robot {i} in the goal at {pi:?}"
            );
        }
    }
    // They pressed on and stopped against what was in the way.
    assert!(w.robots[2].pose.pos.y > 8.6, "{:?}", w.robots[2].pose.pos);
    assert!(w.robots[0].pose.pos.distance(Vec2::new(0.0, 3.0)) < rb + 0.25 + 0.01);
}

#[test]
fn goal_and_out_follow_the_whole_ball_rule() {
    let mut p = WorldParams::default();
    p.ball.a_roll_mps2 = 0.0;
    let mut w = World::new(
        p.clone(),
        Field::MSL2014,
        &[],
        vec![],
        Vec2::new(0.3, 8.0),
        Vec2::new(0.0, 2.0),
        1,
    );
    let mut events = vec![];
    for _ in 0..2000 {
        events.extend(w.step());
    }
    let goals: Vec<_> = events
        .iter()
        .filter(|e| e.kind == EventKind::Goal)
        .collect();
    assert_eq!(goals.len(), 1);
    assert_eq!(goals[0].goal, Some(GoalSide::PlusY));
    assert_eq!(goals[0].team, Some(Team::A));
    // Scored once the whole ball was over the line, and not before.
    assert!((goals[0].ball_pos[1] - (9.0 + 0.11)).abs() < 0.005);
    // The net stopped it.
    assert!(w.ball.pos.y < 9.0 + 0.6);

    let mut w = World::new(
        p.clone(),
        Field::MSL2014,
        &[],
        vec![],
        Vec2::new(3.0, 8.0),
        Vec2::new(0.0, 2.0),
        1,
    );
    let events: Vec<Event> = (0..2000).flat_map(|_| w.step()).collect();
    assert_eq!(
        events.iter().filter(|e| e.kind == EventKind::Out).count(),
        1
    );
    assert!(events.iter().all(|e| e.kind != EventKind::Goal));

    // Beside the goal, onto the post: it bounces, no goal.
    let post_x = 1.0 + 0.06;
    let mut w = World::new(
        p,
        Field::MSL2014,
        &[],
        vec![],
        Vec2::new(post_x, 7.0),
        Vec2::new(0.0, 3.0),
        1,
    );
    let events: Vec<Event> = (0..1500).flat_map(|_| w.step()).collect();
    assert!(events.iter().any(|e| e.object == Some("post")));
    assert!(events.iter().all(|e| e.kind != EventKind::Goal));
}

#[test]
fn handler_catches_a_slow_ball_and_the_kicker_fires_once_per_charge() {
    let mut p = WorldParams::default();
    p.kicker.direction_sigma_deg = 0.0;
    p.kicker.speed_sigma_rel = 0.0;
    let mut w = world_with(
        p.clone(),
        &[Pose2::new(0.0, 0.0, 0.0)],
        Vec2::new(1.0, 0.0),
        Vec2::new(-1.2, 0.0),
    );
    let hold = RobotCommand {
        handler_on: true,
        ..RobotCommand::HALT
    };
    for _ in 0..2000 {
        w.set_command(0, hold);
        w.step();
    }
    assert_eq!(w.ball.held_by, Some(0), "ball at {:?}", w.ball.pos);
    let kick = RobotCommand {
        kick_effort: 50.0,
        handler_on: true,
        ..RobotCommand::HALT
    };
    let mut kicks = vec![];
    for _ in 0..100 {
        w.set_command(0, kick);
        kicks.extend(w.step().into_iter().filter(|e| e.kind == EventKind::Kick));
    }
    assert_eq!(kicks.len(), 1, "one kick per charge");
    let out = v(kicks[0].ball_vel_out.unwrap());
    assert!(
        (out.x - p.kicker.speed_for_effort(50.0)).abs() < 1e-6,
        "{out:?}"
    );
    assert!(out.y.abs() < 1e-9);
}

#[test]
fn kicker_noise_has_the_configured_spread() {
    let p = WorldParams::default();
    let mut angles = vec![];
    let mut speeds = vec![];
    for seed in 0..300 {
        let spec = [RobotSpec {
            team: Team::A,
            id: 1,
            pose: Pose2::new(0.0, 0.0, 0.0),
        }];
        let mut w = World::new(
            p.clone(),
            Field::MSL2014,
            &spec,
            vec![],
            Vec2::new(0.4, 0.0),
            Vec2::new(-0.5, 0.0),
            seed,
        );
        for _ in 0..1500 {
            w.set_command(
                0,
                RobotCommand {
                    handler_on: true,
                    kick_effort: 50.0,
                    ..RobotCommand::HALT
                },
            );
            if let Some(k) = w.step().into_iter().find(|e| e.kind == EventKind::Kick) {
                let out = v(k.ball_vel_out.unwrap());
                angles.push(out.angle());
                speeds.push(out.norm());
                break;
            }
        }
    }
    assert!(angles.len() > 250, "most trials kicked: {}", angles.len());
    let sd = |xs: &[f64]| {
        let m = xs.iter().sum::<f64>() / xs.len() as f64;
        (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / xs.len() as f64).sqrt()
    };
    let sd_deg = sd(&angles).to_degrees();
    assert!((1.1..1.9).contains(&sd_deg), "direction σ {sd_deg}°");
    let rel = sd(&speeds) / 4.0;
    assert!((0.02..0.04).contains(&rel), "speed σ {rel}");
}

#[test]
fn nan_commands_halt_the_robot() {
    let mut w = world_with(
        WorldParams::default(),
        &[Pose2::new(0.0, 0.0, 0.0)],
        Vec2::new(3.0, 0.0),
        Vec2::ZERO,
    );
    w.robots[0].vel.v_mps = Vec2::new(1.0, 0.0);
    for _ in 0..1000 {
        w.set_command(
            0,
            RobotCommand {
                vx_mps: f64::NAN,
                ..RobotCommand::HALT
            },
        );
        w.step();
    }
    assert!(w.robots[0].vel.v_mps.norm() < 1e-9);
    assert!(w.robots[0].pose.pos.is_finite());
}

#[test]
fn a_ball_pinched_between_two_closing_robots_moves_with_them_and_gains_no_speed() {
    // Two robots drive their left faces at each other, the ball still between them: free, it
    // would take (1 + e) of their closing speed at every bounce, a millisecond apart.
    let params = WorldParams::default();
    let r_ball = params.ball.radius_m;
    let probe = world_with(
        params.clone(),
        &[Pose2::new(0.0, 0.0, 0.0)],
        Vec2::ZERO,
        Vec2::ZERO,
    );
    let face = probe.footprint().face_distance_m();
    let gap = 2.0 * face + 2.0 * r_ball + 0.3;
    let mut w = world_with(
        params,
        &[Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.0, gap, PI)],
        Vec2::new(0.0, gap / 2.0),
        Vec2::ZERO,
    );
    let closing = RobotCommand {
        vy_mps: 1.5,
        ..RobotCommand::HALT
    };
    let mut fastest: f64 = 0.0;
    let mut contacts = 0;
    for _ in 0..1500 {
        w.set_command(0, closing);
        w.set_command(1, closing);
        contacts += w
            .step()
            .iter()
            .filter(|e| e.kind == EventKind::Contact)
            .count();
        fastest = fastest.max(w.ball.vel.norm());
    }
    assert!(contacts >= 2, "the ball was touched by both: {contacts}");
    assert!(
        fastest < (1.0 + E) * 1.5 + 0.3,
        "the ball left faster than one bounce off one face gives: {fastest} m/s"
    );
}
