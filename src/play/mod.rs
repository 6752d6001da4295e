//! The dynamic push play (report chapter 3): the passer (`attacker_main`) and the pusher
//! (`attacker_assist`), their handshake over the team channel, and the three planner variants.

mod ball_search;
mod handshake;
mod kick_skill;
mod obstacle_drift;
mod pass_race;
mod passer;
mod push_plan;
mod push_spots;
mod pusher;
mod skill_selector;

pub use crate::config::{HandshakeParams, Planner, PlayParams};
pub use ball_search::BallSearch;
pub use handshake::{Handshake, PartnerView, PushState};
pub use kick_skill::{fetch_ball, KickPhase, KickSkill};
pub use obstacle_drift::ObstacleDrift;
pub use pass_race::PassRace;
pub use passer::{PassPlan, Passer};
pub use push_plan::{dynpush_plan, report_plan, PlanGeometry, PushPlan, PASS_RUN_UP};
pub use push_spots::{
    push_spots, report_spots, SlicedSpots, SpotQuery, SpotSearch, GAME_CHECKS_PER_TICK,
    GAME_ROWS_PER_TICK, MAX_PUSH_M, MIN_DEFLECTION_RAD, SEARCH_ROWS_PER_TICK,
};
pub use pusher::Pusher;
pub use skill_selector::{select, Skill, SkillSelector};

use dynpush_proto::team::TeamShare;

use crate::clock::Micros;
use crate::field::GoalSide;
use crate::fusion::BallEstimate;
use crate::geom::{Circle, FieldVel, Pose2, Vec2};

/// Two intercepts closer than this are the same plan: the pusher echoes the passer's, and the
/// passer kicks only when the echo matches.
pub(crate) const SAME_INTERCEPT_M: f64 = 0.05;

/// What the play asks of the motion layer this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    Stop,
    /// Drive there (around obstacles) at most this fast.
    Goto {
        target: Pose2,
        v_max_mps: f64,
    },
    /// A velocity the play computed itself (the push run-up).
    Velocity(FieldVel),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayOutput {
    pub motion: Motion,
    pub handler_on: bool,
    pub kick_effort: f64,
}

impl PlayOutput {
    pub fn stop(handler_on: bool) -> Self {
        PlayOutput {
            motion: Motion::Stop,
            handler_on,
            kick_effort: 0.0,
        }
    }

    pub fn goto(target: Pose2, v_max_mps: f64, handler_on: bool) -> Self {
        PlayOutput {
            motion: Motion::Goto { target, v_max_mps },
            handler_on,
            kick_effort: 0.0,
        }
    }
}

/// Everything a role sees in one tick.
#[derive(Debug, Clone)]
pub struct PlayContext<'a> {
    pub now: Micros,
    pub brain: &'a crate::config::BrainConfig,
    pub pose: Pose2,
    pub vel: FieldVel,
    pub ball: Option<BallEstimate>,
    pub ball_held: bool,
    /// Opponents and other obstacles (teammates removed): centre and radius.
    pub obstacles: &'a [Circle],
    /// The partner's latest share and when it arrived.
    pub partner: Option<(&'a TeamShare, Micros)>,
    pub push_target: Vec2,
    /// In a game: each depth-pass candidate pushes toward the open part of the goal as seen
    /// from its intercept (a keeper and defenders stand in the goal's middle), not
    /// `push_target`; the pusher follows the passer's shared choice.
    pub aim_open_goal: bool,
}

impl PlayContext<'_> {
    /// The goal the pushes go to: the one on `push_target`'s side of the middle line.
    pub fn attacked_side(&self) -> GoalSide {
        GoalSide::toward(self.push_target)
    }
}
