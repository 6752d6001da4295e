//! What the team play sees in one tick: this robot, its merged picture of the ball and the
//! opponents, its teammates as it hears them, and the referee.

use dynpush_proto::RobotId;

use super::{Restart, TeamRole};
use crate::clock::Micros;
use crate::config::BrainConfig;
use crate::fusion::BallEstimate;
use crate::geom::{Circle, FieldVel, Pose2, Vec2};
use crate::play::PushState;

/// A teammate as this robot hears it (its latest share, predicted to now).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MateInfo {
    pub id: RobotId,
    pub pos: Vec2,
    pub vel: Vec2,
    pub holds_ball: bool,
    pub role: Option<TeamRole>,
    pub push_state: Option<PushState>,
    pub push_attempt: u16,
    /// Where its push sends the ball (a passer's plan; the pusher follows it).
    pub push_target: Vec2,
    /// The intercept of its push share (an assist preparing our restart proposes its spot as
    /// one, in `GoToStart`).
    pub push_intercept: Option<Vec2>,
}

/// Everything the team play sees in one tick.
#[derive(Debug, Clone)]
pub struct TeamPlayInput<'a> {
    pub now: Micros,
    pub cfg: &'a BrainConfig,
    pub pose: Pose2,
    pub vel: FieldVel,
    /// The ball as the team knows it (own sighting, else the teammates').
    pub ball: Option<BallEstimate>,
    pub held: bool,
    /// The merged obstacles: the opponents.
    pub obstacles: &'a [Circle],
    pub mates: &'a [MateInfo],
    /// The referee lets play go on (START); false while it stands the game (a stoppage,
    /// a restart being prepared).
    pub play_on: bool,
    pub restart: Option<Restart>,
    /// This robot's side of a push in progress, when it plays one.
    pub pushing: Option<TeamRole>,
}

impl TeamPlayInput<'_> {
    pub fn ball_pos(&self) -> Option<Vec2> {
        self.ball.map(|b| b.pos)
    }

    /// The first teammate that plays `role` (by id, as the merge lists them).
    pub fn mate_in(&self, role: TeamRole) -> Option<&MateInfo> {
        self.mates.iter().find(|m| m.role == Some(role))
    }
}

/// A robot's picture for the stages' tests: team A, robot 4, on the 2014 field.
#[cfg(test)]
pub(crate) mod fixture {
    use dynpush_proto::Team;

    use super::*;
    use crate::field::Field;
    use crate::params::WorldParams;
    use crate::play::PlayParams;

    pub fn cfg() -> BrainConfig {
        BrainConfig::on_hardware(
            Team::A,
            4,
            Field::MSL2014,
            &WorldParams::default(),
            PlayParams::default(),
        )
    }

    pub fn ball_at(p: Vec2) -> BallEstimate {
        BallEstimate {
            pos: p,
            vel: Vec2::ZERO,
            decel_mps2: 0.6,
            pos_sigma_m: 0.02,
            vel_sigma_mps: 0.02,
            t_us: 0,
        }
    }

    pub fn robot(x: f64, y: f64) -> Circle {
        Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.26,
        }
    }

    pub fn mate(id: RobotId, pos: Vec2, role: TeamRole) -> MateInfo {
        MateInfo {
            id,
            pos,
            vel: Vec2::ZERO,
            holds_ball: false,
            role: Some(role),
            push_state: None,
            push_attempt: 0,
            push_target: Vec2::new(0.0, 9.0),
            push_intercept: None,
        }
    }

    /// This robot at `pose`, the ball at `ball` (held when `held`), play on.
    pub fn input<'a>(
        cfg: &'a BrainConfig,
        pose: Vec2,
        ball: Option<Vec2>,
        held: bool,
        obstacles: &'a [Circle],
        mates: &'a [MateInfo],
    ) -> TeamPlayInput<'a> {
        TeamPlayInput {
            now: 0,
            cfg,
            pose: Pose2 {
                pos: pose,
                heading_rad: std::f64::consts::FRAC_PI_2,
            },
            vel: FieldVel::default(),
            ball: ball.map(ball_at),
            held,
            obstacles,
            mates,
            play_on: true,
            restart: None,
            pushing: None,
        }
    }
}
