//! One robot's brain: `tick(now, inputs) -> command`. No I/O, no wall clock, no global RNG: the
//! lab and the robot daemon drive the very same code (DESIGN §1).

mod kick_skill;
mod role;

pub use kick_skill::{KickPhase, KickSkill};
pub use role::Role;

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::{RobotId, Team};
use serde::Serialize;

use crate::clock::Micros;
use crate::field::Field;
use crate::fusion::{BallEstimate, BallFilterParams, Fusion};
use crate::geom::{FieldVel, Pose2, Vec2};
use crate::motion::sub_target::Circle;
use crate::motion::{GotoController, MotionLimits};
use crate::params::{KickerParams, RobotParams, VisionParams};

/// What a brain knows about itself: its hardware's limits and calibrations.
#[derive(Debug, Clone)]
pub struct BrainConfig {
    pub team: Team,
    pub id: RobotId,
    pub field: Field,
    pub robot: RobotParams,
    pub kicker: KickerParams,
    pub ball_radius_m: f64,
    pub vision_model: VisionParams,
    pub ball_filter: BallFilterParams,
}

/// Frames that arrived since the previous tick.
#[derive(Debug, Clone, Copy, Default)]
pub struct BrainInputs<'a> {
    pub vision: &'a [VisionFrame],
    pub odometry: &'a [OdometryFrame],
}

/// What a person (or the `status` queryable) wants to see of a brain.
#[derive(Debug, Clone, Serialize)]
pub struct BrainStatus {
    pub role: &'static str,
    pub phase: &'static str,
    pub pose: [f64; 3],
    pub ball: Option<BallEstimate>,
    pub ball_held: bool,
    pub obstacles: usize,
}

#[derive(Debug, Clone)]
pub struct Brain {
    pub cfg: BrainConfig,
    role: Role,
    pub fusion: Fusion,
    goto: GotoController,
    kick: KickSkill,
}

impl Brain {
    pub fn new(cfg: BrainConfig, role: Role) -> Self {
        Brain {
            fusion: Fusion::new(cfg.vision_model.clone(), cfg.ball_filter.clone()),
            goto: GotoController::new(MotionLimits::from_robot(&cfg.robot)),
            kick: KickSkill::default(),
            role,
            cfg,
        }
    }

    pub fn role(&self) -> &Role {
        &self.role
    }

    pub fn set_role(&mut self, role: Role) {
        self.role = role;
        self.kick = KickSkill::default();
        self.goto.reset();
    }

    pub fn tick(&mut self, now: Micros, inputs: &BrainInputs) -> RobotCommand {
        for f in inputs.odometry {
            self.fusion.on_odometry(f);
        }
        for f in inputs.vision {
            self.fusion.on_vision(f);
        }
        if !self.fusion.self_pose.is_initialized() {
            // Not localised yet: do nothing rather than drive blind.
            return RobotCommand::HALT;
        }
        let pose = self.fusion.pose(now);
        let vel = self.fusion.velocity();
        let field_cmd = match self.role.clone() {
            Role::Idle => {
                self.goto.reset();
                return RobotCommand::HALT;
            }
            Role::Goto { target } => {
                self.drive_to(now, pose, vel, target, self.cfg.robot.v_max_mps)
            }
            Role::Drive { vel } => vel,
            Role::Kick { target, speed_mps } => {
                let ball = self.ball(now);
                let out = self.kick.tick(
                    now,
                    &self.cfg,
                    pose,
                    ball,
                    self.fusion.ball_held,
                    target,
                    speed_mps,
                );
                let v = match out.goal {
                    Some((goal, v_max)) => self.drive_to(now, pose, vel, goal, v_max),
                    None => {
                        self.goto.reset();
                        FieldVel::default()
                    }
                };
                return to_command(v, pose, out.handler_on, out.kick_effort);
            }
        };
        to_command(field_cmd, pose, false, 0.0)
    }

    fn drive_to(
        &mut self,
        now: Micros,
        pose: Pose2,
        vel: FieldVel,
        target: Pose2,
        v_max: f64,
    ) -> FieldVel {
        let obstacles: Vec<Circle> = self
            .fusion
            .obstacles
            .at(now)
            .iter()
            .map(|t| Circle {
                centre: t.pos,
                radius_m: t.radius_m,
            })
            .collect();
        self.goto.command(now, pose, vel, target, &obstacles, v_max)
    }

    /// The ball as this robot believes it is; a held ball sits in our own mouth.
    pub fn ball(&self, now: Micros) -> Option<BallEstimate> {
        if self.fusion.ball_held {
            let pose = self.fusion.pose(now);
            let mouth = self.cfg.robot.face_distance_m + self.cfg.ball_radius_m
                - self.cfg.robot.mouth_depth_m;
            return Some(BallEstimate {
                pos: pose.robot_to_field(Vec2::new(mouth, 0.0)),
                vel: self.fusion.velocity().v_mps,
                decel_mps2: self
                    .fusion
                    .ball(now)
                    .map_or(self.cfg.ball_filter.a_prior_mps2, |b| b.decel_mps2),
                pos_sigma_m: 0.01,
                vel_sigma_mps: 0.01,
                t_us: now,
            });
        }
        self.fusion.ball(now)
    }

    pub fn status(&self, now: Micros) -> BrainStatus {
        BrainStatus {
            role: self.role.name(),
            phase: match self.role {
                Role::Kick { .. } => self.kick.phase.name(),
                _ => "-",
            },
            pose: self.fusion.pose(now).to_array(),
            ball: self.ball(now),
            ball_held: self.fusion.ball_held,
            obstacles: self.fusion.obstacles.at(now).len(),
        }
    }
}

fn to_command(v: FieldVel, pose: Pose2, handler_on: bool, kick_effort: f64) -> RobotCommand {
    let r = v.to_robot(pose.heading_rad);
    RobotCommand {
        vx_mps: r.v_mps.x,
        vy_mps: r.v_mps.y,
        omega_radps: r.omega_radps,
        kick_effort,
        handler_on,
    }
}
