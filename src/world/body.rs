//! A robot's body and an obstacle as the world moves them.

use std::collections::VecDeque;

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::{RobotId, Team};

use crate::clock::Micros;
use crate::field::Field;
use crate::geom::{wrap_angle, FieldVel, Pose2, RobotVel, Vec2};
use crate::params::RobotParams;

#[derive(Debug, Clone)]
pub struct RobotSpec {
    pub team: Team,
    pub id: RobotId,
    pub pose: Pose2,
}

#[derive(Debug, Clone)]
pub struct RobotBody {
    pub team: Team,
    pub id: RobotId,
    pub pose: Pose2,
    pub vel: FieldVel,
    /// The command the wheels are acting on now.
    pub active: RobotCommand,
    pending: VecDeque<(Micros, RobotCommand)>,
    pub kick_ready_at_us: Micros,
    pub handler_blocked_until_us: Micros,
}

impl RobotBody {
    pub fn new(spec: &RobotSpec) -> Self {
        RobotBody {
            team: spec.team,
            id: spec.id,
            pose: spec.pose,
            vel: FieldVel::default(),
            active: RobotCommand::HALT,
            pending: VecDeque::new(),
            kick_ready_at_us: 0,
            handler_blocked_until_us: 0,
        }
    }

    /// "A2": team letter and shirt number, as reports name robots.
    pub fn name(&self) -> String {
        format!("{}{}", self.team, self.id)
    }

    pub(super) fn queue(&mut self, apply_at_us: Micros, cmd: RobotCommand) {
        self.pending.push_back((apply_at_us, cmd));
    }

    /// The wheels follow the delayed command within the acceleration limits. A command arrives
    /// in the robot frame and is held in it, so a spinning robot's translation turns with it.
    pub(super) fn actuate(&mut self, now_us: Micros, p: &RobotParams, dt_s: f64) {
        while let Some(&(at, cmd)) = self.pending.front() {
            if at > now_us {
                break;
            }
            self.active = sanitize(cmd);
            self.pending.pop_front();
        }
        let want = RobotVel {
            v_mps: Vec2::new(self.active.vx_mps, self.active.vy_mps),
            omega_radps: self.active.omega_radps,
        }
        .to_field(self.pose.heading_rad);
        let v_target = want.v_mps.clamp_norm(p.v_max_mps);
        let dv = (v_target - self.vel.v_mps).clamp_norm(p.a_max_mps2 * dt_s);
        self.vel.v_mps += dv;
        let w_target = want
            .omega_radps
            .clamp(-p.omega_max_radps, p.omega_max_radps);
        let dw = (w_target - self.vel.omega_radps)
            .clamp(-p.alpha_max_radps2 * dt_s, p.alpha_max_radps2 * dt_s);
        self.vel.omega_radps += dw;
    }

    pub(super) fn integrate(&mut self, h_s: f64) {
        self.pose.pos += self.vel.v_mps * h_s;
        self.pose.heading_rad = wrap_angle(self.pose.heading_rad + self.vel.omega_radps * h_s);
    }

    /// Velocity of the housing at a field point: translation plus ω × r.
    pub fn point_velocity(&self, p: Vec2) -> Vec2 {
        self.vel.v_mps + (p - self.pose.pos).perp() * self.vel.omega_radps
    }
}

/// A command from outside the world (the network) may carry NaNs: they become a halt.
fn sanitize(cmd: RobotCommand) -> RobotCommand {
    let finite = cmd.vx_mps.is_finite()
        && cmd.vy_mps.is_finite()
        && cmd.omega_radps.is_finite()
        && cmd.kick_effort.is_finite();
    if finite {
        cmd
    } else {
        RobotCommand::HALT
    }
}

/// An opponent robot standing in the way, or moving on a straight line and turning back at the
/// field lines.
#[derive(Debug, Clone)]
pub struct Obstacle {
    pub pos: Vec2,
    pub vel: Vec2,
    pub radius_m: f64,
}

impl Obstacle {
    pub(super) fn advance(&mut self, field: &Field, dt_s: f64) {
        self.pos += self.vel * dt_s;
        let (hx, hy) = (field.half_width(), field.half_length());
        if self.pos.x.abs() > hx {
            self.pos.x = self.pos.x.clamp(-hx, hx);
            self.vel.x = -self.vel.x;
        }
        if self.pos.y.abs() > hy {
            self.pos.y = self.pos.y.clamp(-hy, hy);
            self.vel.y = -self.vel.y;
        }
    }
}
