//! The goto action: from the current estimate to a target pose, re-planned every tick.
//!
//! The plan starts from the velocity this controller commanded last, not from the measured one:
//! odometry is a few ms old and the wheels act a few ms late, so planning from the measurement
//! closes a delayed loop that reaches only a fraction of a_max. The measured velocity takes over
//! when the two disagree (the robot was blocked) or the controller was idle. The start position
//! is the estimate carried across the actuation delay with the commands still in flight.

use super::bang_bang_1d::BangBang1D;
use super::sub_target::{sub_target, Circle};
use super::trajectory_2d::Trajectory2D;
use crate::clock::{elapsed_s, Micros};
use crate::geom::{wrap_angle, FieldVel, Pose2, Vec2};
use crate::params::RobotParams;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    pub v_max_mps: f64,
    pub a_max_mps2: f64,
    pub omega_max_radps: f64,
    pub alpha_max_radps2: f64,
    pub body_radius_m: f64,
    pub actuation_delay_s: f64,
}

impl MotionLimits {
    pub fn from_robot(p: &RobotParams) -> Self {
        MotionLimits {
            v_max_mps: p.v_max_mps,
            a_max_mps2: p.a_max_mps2,
            omega_max_radps: p.omega_max_radps,
            alpha_max_radps2: p.alpha_max_radps2,
            body_radius_m: p.body_radius_m(),
            actuation_delay_s: p.actuation_delay_ms * 1e-3,
        }
    }
}

/// Close enough: stop instead of dithering on noise.
const POS_DEADBAND_M: f64 = 0.01;
const HEADING_DEADBAND_RAD: f64 = 0.005;
/// Commanded and measured velocity further apart than this: trust the measurement.
const RESYNC_MPS: f64 = 0.4;
const RESYNC_RADPS: f64 = 1.0;
/// A controller not called for this long starts afresh from the measurement.
const STALE_US: Micros = 50_000;
/// One tick, and the most a late tick may advance the plan.
const TICK_S: f64 = 1e-3;
const MAX_TICK_S: f64 = 0.02;

#[derive(Debug, Clone)]
pub struct GotoController {
    pub limits: MotionLimits,
    last: Option<(Micros, FieldVel)>,
    /// The last goal and the way point it was steered through (for a person watching).
    goal: Option<(Pose2, Vec2, f64)>,
    /// The last plan's split of the limits between the axes, where the next plan's search
    /// starts (`Trajectory2D::plan_near`).
    split_u: Option<f64>,
}

impl GotoController {
    pub fn new(limits: MotionLimits) -> Self {
        GotoController {
            limits,
            last: None,
            goal: None,
            split_u: None,
        }
    }

    /// Forget the previous command (after a halt or a role change).
    pub fn reset(&mut self) {
        self.last = None;
        self.goal = None;
        self.split_u = None;
    }

    /// The last goal, the sub-target it steered through and its speed limit; `None` after a
    /// halt or while another skill drives.
    pub fn goal(&self) -> Option<(Pose2, Vec2, f64)> {
        self.goal
    }

    /// A velocity commanded by someone else (the push run-up), to continue from.
    pub fn note(&mut self, now: Micros, cmd: FieldVel) {
        self.last = Some((now, cmd));
        self.goal = None;
    }

    /// Field-frame velocity setpoint that drives `pose` (measured moving at `vel`) to `target`,
    /// around `obstacles`. `v_max_mps` may be below the robot's limit (approaching the ball).
    #[allow(clippy::too_many_arguments)]
    pub fn command(
        &mut self,
        now: Micros,
        pose: Pose2,
        vel: FieldVel,
        target: Pose2,
        obstacles: &[Circle],
        v_max_mps: f64,
    ) -> FieldVel {
        let l = self.limits;
        let (dt, start) = match self.last {
            Some((t, cmd)) if now >= t && now - t <= STALE_US => {
                let dt = (elapsed_s(now, t)).clamp(TICK_S, MAX_TICK_S);
                let v = if (cmd.v_mps - vel.v_mps).norm() > RESYNC_MPS {
                    vel.v_mps
                } else {
                    cmd.v_mps
                };
                let w = if (cmd.omega_radps - vel.omega_radps).abs() > RESYNC_RADPS {
                    vel.omega_radps
                } else {
                    cmd.omega_radps
                };
                (
                    dt,
                    FieldVel {
                        v_mps: v,
                        omega_radps: w,
                    },
                )
            }
            _ => (TICK_S, vel),
        };
        // Where the robot will be when this command reaches the wheels.
        let p0 = pose.pos + start.v_mps * l.actuation_delay_s;
        let h0 = pose.heading_rad + start.omega_radps * l.actuation_delay_s;
        let aim = sub_target(p0, target.pos, obstacles, l.body_radius_m);
        let v_max = v_max_mps.min(l.v_max_mps);
        self.goal = Some((target, aim, v_max));
        let v = if p0.distance(target.pos) < POS_DEADBAND_M && start.v_mps.norm() < 0.05 {
            Vec2::ZERO
        } else {
            let plan =
                Trajectory2D::plan_near(p0, start.v_mps, aim, v_max, l.a_max_mps2, self.split_u);
            self.split_u = plan.split_u;
            plan.sample(dt).1
        };
        let dh = wrap_angle(target.heading_rad - h0);
        let omega = if dh.abs() < HEADING_DEADBAND_RAD && start.omega_radps.abs() < 0.1 {
            0.0
        } else {
            let (_, omega, _) = BangBang1D::plan(
                0.0,
                start.omega_radps,
                dh,
                l.omega_max_radps,
                l.alpha_max_radps2,
            )
            .sample(dt);
            omega
        };
        let cmd = FieldVel {
            v_mps: v,
            omega_radps: omega,
        };
        self.last = Some((now, cmd));
        cmd
    }
}
