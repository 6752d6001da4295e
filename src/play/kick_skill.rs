//! Fetch the ball, turn with it toward a target, kick at a given speed.

use crate::clock::Micros;
use crate::fusion::BallEstimate;
use crate::geom::{wrap_angle, Pose2, Vec2};

use crate::config::BrainConfig;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, strum::IntoStaticStr)]
#[strum(serialize_all = "snake_case")]
pub enum KickPhase {
    #[default]
    Fetch,
    Aim,
    Kicked,
}

impl KickPhase {
    pub fn name(self) -> &'static str {
        self.into()
    }
}

#[derive(Debug, Clone, Default)]
pub struct KickSkill {
    pub phase: KickPhase,
    /// Since when the heading has been within the aim tolerance.
    aligned_since_us: Option<Micros>,
    kicked_at_us: Option<Micros>,
}

pub struct KickOutput {
    /// Where to drive and at most how fast; `None`: stand still.
    pub goal: Option<(Pose2, f64)>,
    pub handler_on: bool,
    pub kick_effort: f64,
}

/// The kick fires when the heading is this close to the target direction ...
const AIM_TOLERANCE_RAD: f64 = 0.01;
/// ... and has stayed so this long (the rotation has settled): by the clock, not by ticks, since
/// the team play's ball player decides at its own rate.
const AIM_SETTLE_US: Micros = 20_000;
/// Approach speed near the ball, below the handler's capture speed.
const APPROACH_MPS: f64 = 0.8;
/// A kick not seen to leave the mouth is asked for again after this long (a lost command).
const KICK_RETRY_US: Micros = 600_000;

impl KickSkill {
    #[allow(clippy::too_many_arguments)]
    pub fn tick(
        &mut self,
        now: Micros,
        cfg: &BrainConfig,
        pose: Pose2,
        ball: Option<BallEstimate>,
        ball_held: bool,
        target: Vec2,
        speed_mps: f64,
    ) -> KickOutput {
        if self.phase == KickPhase::Kicked {
            let retry = ball_held && self.kicked_at_us.is_some_and(|t| now > t + KICK_RETRY_US);
            if !retry {
                return KickOutput {
                    goal: None,
                    handler_on: false,
                    kick_effort: 0.0,
                };
            }
            self.phase = KickPhase::Aim;
        }
        if ball_held {
            self.phase = KickPhase::Aim;
            let want = (target - pose.pos).angle();
            let err = wrap_angle(want - pose.heading_rad);
            self.aligned_since_us = if err.abs() < AIM_TOLERANCE_RAD {
                self.aligned_since_us.or(Some(now))
            } else {
                None
            };
            if self
                .aligned_since_us
                .is_some_and(|t| now >= t + AIM_SETTLE_US)
            {
                self.phase = KickPhase::Kicked;
                self.kicked_at_us = Some(now);
                return KickOutput {
                    goal: None,
                    handler_on: true,
                    kick_effort: cfg.kicker.effort_for_speed(speed_mps).max(1e-3),
                };
            }
            return KickOutput {
                goal: Some((
                    Pose2 {
                        pos: pose.pos,
                        heading_rad: want,
                    },
                    cfg.robot.v_max_mps,
                )),
                handler_on: true,
                kick_effort: 0.0,
            };
        }
        self.phase = KickPhase::Fetch;
        self.aligned_since_us = None;
        let Some(b) = ball else {
            return KickOutput {
                goal: None,
                handler_on: true,
                kick_effort: 0.0,
            };
        };
        let (goal, v_max) = fetch_ball(cfg, pose, b.pos);
        KickOutput {
            goal: Some((goal, v_max)),
            handler_on: true,
            kick_effort: 0.0,
        }
    }
}

/// Where to drive to get a ball at `ball` into the mouth: face it, then drive onto it mouth
/// first, slowly near it. Too close to turn without swiping it: back off while turning.
pub fn fetch_ball(cfg: &BrainConfig, pose: Pose2, ball: Vec2) -> (Pose2, f64) {
    let to_ball = ball - pose.pos;
    let dist = to_ball.norm();
    let dir = to_ball.normalized().unwrap_or(pose.forward());
    let heading = dir.angle();
    let mouth = cfg.robot.face_distance_m + cfg.ball_radius_m - cfg.robot.mouth_depth_m;
    let facing = wrap_angle(heading - pose.heading_rad).abs() < 0.25;
    let stand_off = mouth + 0.35;
    let goal_pos = if facing || dist > stand_off + 0.3 {
        ball - dir * mouth
    } else {
        ball - dir * stand_off
    };
    let v_max = if dist < 1.0 {
        APPROACH_MPS
    } else {
        cfg.robot.v_max_mps
    };
    (
        Pose2 {
            pos: goal_pos,
            heading_rad: heading,
        },
        v_max,
    )
}
