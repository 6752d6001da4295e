//! The robot-side filters fed by the world's own noisy vision and odometry, with latency.

use dynpush::field::Field;
use dynpush::fusion::{BallFilterParams, Fusion};
use dynpush::geom::{Pose2, Vec2};
use dynpush::params::WorldParams;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::Team;
use dynpush::sensors::{InFlight, SensorFrame, Sensors};
use dynpush::world::{RobotSpec, World};

struct Rms(f64, usize);

impl Rms {
    fn add(&mut self, e: f64) {
        self.0 += e * e;
        self.1 += 1;
    }
    fn get(&self) -> f64 {
        (self.0 / self.1.max(1) as f64).sqrt()
    }
}

/// Runs a world with one robot for `seconds`, feeding its frames to a `Fusion` at their delivery
/// times; `each` sees (now, world, fusion, raw ball frame if one arrived) after every step.
fn run(
    params: WorldParams,
    robot: Pose2,
    cmd: RobotCommand,
    ball: (Vec2, Vec2),
    seed: u64,
    seconds: f64,
    mut each: impl FnMut(u64, &World, &Fusion, &[(u64, Vec2)], &[Vec2]),
) {
    let spec = [RobotSpec {
        team: Team::A,
        id: 1,
        pose: robot,
    }];
    let mut w = World::new(
        params.clone(),
        Field::MSL2014,
        &spec,
        vec![],
        ball.0,
        ball.1,
        seed,
    );
    let mut sensors = Sensors::new(&params, 1, seed);
    let mut fusion = Fusion::new(
        params.vision.clone(),
        BallFilterParams {
            a_prior_mps2: params.ball.a_roll_mps2,
            ..BallFilterParams::default()
        },
        &Field::MSL2014,
        params.robot.body_radius_m(),
        params.ball.radius_m,
    );
    let mut in_flight = InFlight::default();
    let mut truth: Vec<Vec2> = vec![];
    for _ in 0..(seconds * 1000.0) as usize {
        truth.push(w.ball.pos);
        let now = w.now_us();
        let mut raw = vec![];
        while let Some((_, d)) = in_flight.pop_due(now) {
            match d.frame {
                SensorFrame::Odometry(f) => fusion.on_odometry(&f),
                SensorFrame::Vision(f) => {
                    if let Some(b) = f.ball {
                        raw.push((f.capture_us, Vec2::new(b.x_m, b.y_m)));
                    }
                    fusion.on_vision(&f);
                }
            }
        }
        w.set_command(0, cmd);
        w.step();
        sensors.sample(&w, &mut in_flight);
        each(now, &w, &fusion, &raw, &truth);
    }
}

#[test]
fn ball_filter_beats_raw_vision_and_learns_the_deceleration() {
    let mut p = WorldParams::default();
    // This run's carpet is 25 % slower than the robots' prior believes.
    p.ball.a_roll_factor = [1.25, 1.25];
    let a_true = 0.6 * 1.25;
    for seed in [1, 2, 3] {
        let mut raw_err = Rms(0.0, 0);
        let mut est_err = Rms(0.0, 0);
        let mut vel_err = Rms(0.0, 0);
        let mut last_a = 0.0;
        run(
            p.clone(),
            Pose2::new(0.0, 0.0, 0.0),
            RobotCommand::HALT,
            (Vec2::new(-3.0, -3.0), Vec2::new(1.5, 2.5)),
            seed,
            3.6,
            |now, w, f, raw, truth| {
                for (t_cap, z) in raw {
                    raw_err.add(z.distance(truth[(*t_cap / 1000) as usize]));
                }
                let t = now as f64 * 1e-6;
                if let (true, Some(b)) = (t > 0.5, f.ball(now + 1000)) {
                    est_err.add(b.pos.distance(w.ball.pos));
                    if t > 1.0 {
                        vel_err.add(b.vel.distance(w.ball.vel));
                    }
                    last_a = b.decel_mps2;
                }
            },
        );
        println!(
            "seed {seed}: raw {:.3} m, filtered {:.3} m, velocity {:.3} m/s, decel {:.3} (true {a_true})",
            raw_err.get(),
            est_err.get(),
            vel_err.get(),
            last_a
        );
        assert!(
            est_err.get() < 0.5 * raw_err.get(),
            "filter {} vs raw {}",
            est_err.get(),
            raw_err.get()
        );
        assert!(vel_err.get() < 0.15, "velocity error {}", vel_err.get());
        assert!(
            (last_a - a_true).abs() < 0.1,
            "deceleration {last_a} vs {a_true}"
        );
    }
}

#[test]
fn ball_filter_follows_a_bounce() {
    // The ball rolls into a standing robot's face and comes back. Measure how long until the
    // estimate's velocity points back too, over several seeds.
    let mut p = WorldParams::default();
    p.ball.a_roll_mps2 = 0.6;
    let mut delays = vec![];
    for seed in 1..=8 {
        let mut bounced = None;
        let mut turned = None;
        let mut pos_err_after = Rms(0.0, 0);
        run(
            p.clone(),
            Pose2::new(0.0, 0.0, 0.0),
            RobotCommand::HALT,
            (Vec2::new(0.0, 2.0), Vec2::new(0.0, -2.5)),
            seed,
            1.6,
            |now, w, f, _, _| {
                if w.ball.vel.y > 0.0 && bounced.is_none() {
                    bounced = Some(now);
                }
                if let (Some(t0), Some(b)) = (bounced, f.ball(now)) {
                    if turned.is_none() && b.vel.y > 0.5 * w.ball.vel.y {
                        turned = Some(now - t0);
                    }
                    if now > t0 + 300_000 {
                        pos_err_after.add(b.pos.distance(w.ball.pos));
                    }
                }
            },
        );
        let d = turned.expect("the estimate turned round") as f64 * 1e-3;
        println!(
            "seed {seed}: estimate turned {d:.0} ms after the bounce; then rms {:.3} m",
            pos_err_after.get()
        );
        assert!(pos_err_after.get() < 0.1);
        delays.push(d);
    }
    delays.sort_by(f64::total_cmp);
    let median = delays[delays.len() / 2];
    // At 0.4 m the along-ray noise is 5 cm against 2 cm of travel per frame: a few frames.
    assert!(median < 120.0, "median turn-round {median} ms");
    assert!(delays[delays.len() - 1] < 200.0, "slowest {delays:?}");
}

#[test]
fn self_pose_tracks_a_driving_robot_better_than_one_vision_frame() {
    let p = WorldParams::default();
    let mut err = Rms(0.0, 0);
    let mut head_err = Rms(0.0, 0);
    let cmd = RobotCommand {
        vx_mps: 1.5,
        vy_mps: 0.3,
        omega_radps: 0.8,
        ..RobotCommand::HALT
    };
    run(
        p.clone(),
        Pose2::new(0.0, -3.0, 0.0),
        cmd,
        (Vec2::new(5.0, 5.0), Vec2::ZERO),
        9,
        4.0,
        |now, w, f, _, _| {
            if now > 500_000 {
                let est = f.pose(now);
                err.add(est.pos.distance(w.robots[0].pose.pos));
                head_err.add(dynpush::geom::wrap_angle(
                    est.heading_rad - w.robots[0].pose.heading_rad,
                ));
            }
        },
    );
    let vision_sigma = p.vision.pose_sigma_m * std::f64::consts::SQRT_2;
    println!(
        "self pose rms {:.4} m (one frame {:.4}), heading {:.3}°",
        err.get(),
        vision_sigma,
        head_err.get().to_degrees()
    );
    assert!(
        err.get() < vision_sigma,
        "{} vs {}",
        err.get(),
        vision_sigma
    );
    assert!(head_err.get().to_degrees() < p.vision.pose_sigma_deg);
}
