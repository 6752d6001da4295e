//! Where the pusher waits and how it is oriented before the pass, for each planner.

use crate::config::BrainConfig;
use crate::geom::{Pose2, Vec2};
use crate::push::arrival::start_speed_for;
use crate::push::bounce_model::physics_model;
use crate::push::push_angle::{dynamic_push_normal, static_push_normal};
use crate::push::PushFace;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PushPlan {
    pub intercept: Vec2,
    /// Outward normal of the push face at the moment of impact.
    pub normal: Vec2,
    pub face: PushFace,
    /// Speed of the face along its normal at impact (`dynpush`); 0 for the report variants,
    /// which compute theirs from eq. 3.7 during the push.
    pub push_speed_mps: f64,
    /// Distance of the run-up along the normal (`dynpush`).
    pub run_up_m: f64,
    /// Where to wait for the pass.
    pub wait_pose: Pose2,
}

/// Fraction of a_max a run-up is planned with: a pass is planned ahead and gets the most
/// authority to correct; a ball rolling by on its own leaves less time.
pub const PASS_RUN_UP: f64 = 0.5;
pub const SOLO_RUN_UP: f64 = 0.75;

/// Slowest face speed `dynpush` plans a push with.
pub const MIN_PUSH_MPS: f64 = 1.3;

/// Geometry the plans need.
#[derive(Debug, Clone, Copy)]
pub struct PlanGeometry {
    pub face_distance_m: f64,
    pub ball_radius_m: f64,
    pub a_max_mps2: f64,
    pub v_max_mps: f64,
    pub restitution: f64,
    pub friction_mu: f64,
    pub decel_mps2: f64,
    /// `dynpush` plans the slowest push whose ball still crosses the goal line this fast (the
    /// plan takes the fastest its face can give when none does).
    pub goal_arrival_mps: f64,
}

/// A pushed ball in a game should reach the goal line at least this fast.
const GAME_GOAL_ARRIVAL_MPS: f64 = 5.0;

impl PlanGeometry {
    /// This robot's geometry, the ball slowing at `decel_mps2`, in a game or a drill.
    pub fn of(b: &BrainConfig, decel_mps2: f64, game: bool) -> Self {
        PlanGeometry {
            face_distance_m: b.robot.face_distance_m,
            ball_radius_m: b.ball_radius_m,
            a_max_mps2: b.robot.a_max_mps2,
            v_max_mps: b.robot.v_max_mps,
            restitution: b.restitution,
            friction_mu: b.friction_mu,
            decel_mps2,
            // A drill's goal is empty: 1 m/s at the line scores. In a game a keeper stands on
            // its line and meets a ball that slow (8 pushes of 8 met by the keeper or a
            // defender; README, *Five against five*, step 5).
            goal_arrival_mps: if game { GAME_GOAL_ARRIVAL_MPS } else { 1.0 },
        }
    }
}

/// `dynpush`: the ball arrives at `intercept` from `ball` at `arrival_mps`; choose the smallest
/// face speed (along its own normal) of at least `MIN_PUSH_MPS` that sends it at `target` fast
/// enough to arrive at the goal line at ≥ 1 m/s, solved with the real bounce law; wait a run-up
/// behind the impact pose.
///
/// Why not slower: a slow push has a run-up shorter than the noise in where the ball will cross
/// it, and its outcome follows the (noisy) incoming velocity; a brisk one follows the face
/// normal, which the robot controls to a fraction of a degree.
pub fn dynpush_plan(
    g: &PlanGeometry,
    ball: Vec2,
    intercept: Vec2,
    arrival_mps: f64,
    target: Vec2,
    heading_now: f64,
    run_up_accel_frac: f64,
) -> Option<PushPlan> {
    let d_in = (intercept - ball).normalized()?;
    let out_dir = (target - intercept).normalized()?;
    let v_in = d_in * arrival_mps;
    let need = start_speed_for(g.goal_arrival_mps, g.decel_mps2, intercept.distance(target));
    let mut best: Option<(Vec2, f64, f64)> = None;
    let mut s = MIN_PUSH_MPS;
    while s <= (g.v_max_mps - 0.3) + 1e-9 {
        let model = |n: Vec2| physics_model(v_in, n, n * s, g.restitution, g.friction_mu);
        if let Some(a) = dynamic_push_normal(v_in, out_dir, model, 1f64.to_radians()) {
            if a.error_rad < 0.2f64.to_radians() {
                let fast_enough = a.ball_out.norm() >= need;
                best = Some((a.normal, s, a.ball_out.norm()));
                if fast_enough {
                    break;
                }
            }
        }
        s += 0.1;
    }
    let (normal, push_speed, _) = best?;
    let face = PushFace::nearest(heading_now, normal);
    // Room to reach the push speed at a fraction of a_max, plus 10 cm: the rest of a_max and
    // the margin are authority to correct a pass that comes a little early, late or off line.
    let run_up = push_speed * push_speed / (2.0 * run_up_accel_frac * g.a_max_mps2) + 0.1;
    let impact_centre = intercept - normal * (g.face_distance_m + g.ball_radius_m);
    Some(PushPlan {
        intercept,
        normal,
        face,
        push_speed_mps: push_speed,
        run_up_m: run_up,
        wait_pose: Pose2 {
            pos: impact_centre - normal * run_up,
            heading_rad: face.heading_for_normal(normal),
        },
    })
}

/// The report variants: wait `standoff_m` from the intercept toward where the pusher came from,
/// turned to the static push angle (§3.1 "push pre orient", §3.2.1).
pub fn report_plan(
    ball: Vec2,
    intercept: Vec2,
    target: Vec2,
    pusher_from: Vec2,
    standoff_m: f64,
    heading_now: f64,
) -> Option<PushPlan> {
    let normal = static_push_normal(intercept - ball, target - intercept)?;
    let face = PushFace::nearest(heading_now, normal);
    let back = (pusher_from - intercept).normalized().unwrap_or(-normal);
    let d = standoff_m.min(pusher_from.distance(intercept)).max(0.6);
    Some(PushPlan {
        intercept,
        normal,
        face,
        push_speed_mps: 0.0,
        run_up_m: d,
        wait_pose: Pose2 {
            pos: intercept + back * d,
            heading_rad: face.heading_for_normal(normal),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geom() -> PlanGeometry {
        PlanGeometry {
            face_distance_m: 0.25,
            ball_radius_m: 0.11,
            a_max_mps2: 3.0,
            v_max_mps: 2.5,
            restitution: 0.71,
            friction_mu: 0.1,
            decel_mps2: 0.6,
            goal_arrival_mps: 1.0,
        }
    }

    #[test]
    fn dynpush_plan_sends_the_ball_at_the_target_under_the_real_law() {
        let ball = Vec2::new(-3.0, 1.0);
        let i = Vec2::new(1.0, 5.0);
        let target = Vec2::new(0.0, 9.0);
        let p = dynpush_plan(&geom(), ball, i, 2.5, target, 0.0, PASS_RUN_UP).unwrap();
        let v_in = (i - ball).normalized().unwrap() * 2.5;
        let out = physics_model(v_in, p.normal, p.normal * p.push_speed_mps, 0.71, 0.1);
        let err = (out.angle() - (target - i).angle()).abs();
        assert!(err < 0.2f64.to_radians(), "{err}");
        // Fast enough to reach the goal line.
        assert!(out.norm() >= start_speed_for(1.0, 0.6, i.distance(target)) - 1e-9);
        // The face looks at the incoming ball, and the robot waits behind its impact pose.
        assert!(v_in.dot(p.normal) < 0.0);
        let impact = i - p.normal * 0.36;
        assert!((p.wait_pose.pos - (impact - p.normal * p.run_up_m)).norm() < 1e-9);
        let face_normal = Vec2::from_angle(
            p.wait_pose.heading_rad
                + match p.face {
                    PushFace::Left => std::f64::consts::FRAC_PI_2,
                    PushFace::Right => -std::f64::consts::FRAC_PI_2,
                },
        );
        assert!((face_normal - p.normal).norm() < 1e-9);
    }

    #[test]
    fn report_plan_waits_at_the_static_angle() {
        let p = report_plan(
            Vec2::new(-3.0, 1.0),
            Vec2::new(1.0, 5.0),
            Vec2::new(0.0, 9.0),
            Vec2::new(3.0, 3.0),
            1.5,
            0.0,
        )
        .unwrap();
        let n = static_push_normal(Vec2::new(4.0, 4.0), Vec2::new(-1.0, 4.0)).unwrap();
        assert!((p.normal - n).norm() < 1e-12);
        assert!((p.wait_pose.pos.distance(Vec2::new(1.0, 5.0)) - 1.5).abs() < 1e-9);
    }

    #[test]
    fn no_push_turns_the_ball_through_less_than_forty_degrees() {
        // The passer leaves such spots out before it takes its best candidates
        // (`passer::MIN_DEFLECTION_RAD`): that is only safe while no plan exists there.
        let ball = Vec2::new(0.0, 0.0);
        for dist in [2.0, 4.0, 7.0, 11.0] {
            let i = Vec2::new(0.0, dist);
            for deg in 0..40 {
                for sign in [-1.0, 1.0] {
                    let turn = sign * (deg as f64).to_radians();
                    let out = Vec2::from_angle(std::f64::consts::FRAC_PI_2 + turn);
                    let plan = dynpush_plan(&geom(), ball, i, 2.5, i + out * 4.0, 0.0, PASS_RUN_UP);
                    assert!(plan.is_none(), "{dist} m, {deg}°: {plan:?}");
                }
            }
            // ... and well above it there are plans.
            let out = Vec2::from_angle(std::f64::consts::FRAC_PI_2 - 0.9);
            assert!(dynpush_plan(&geom(), ball, i, 2.5, i + out * 4.0, 0.0, PASS_RUN_UP).is_some());
        }
    }
}
