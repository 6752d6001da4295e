//! The team play's fourth stage: one planner per role, each a function of the tick's context
//! and the planners' state. The keeper guards its line (and plays a ball at its feet), the ball
//! player runs its skill selector, the attacker assist joins a push or waits at our restart's
//! set play, and every robot without the ball otherwise takes its mu-field's spot.

mod assist;
mod ball_player;
mod keeper;
mod position;

pub use keeper::keeper_target;

use super::action::TeamAction;
use super::ball_play::BallPlay;
use super::formation::Anchors;
use super::positioning::PositionPlan;
use super::push::TeamPush;
use super::situation::GameRead;
use super::{TeamFrame, TeamPlayInput, TeamRole};
use crate::clock::Micros;
use crate::field::GoalSide;
use crate::geom::Vec2;

/// What every planner sees this tick, beyond the team play's input.
pub struct RoleContext<'a, 'b> {
    pub c: &'b TeamPlayInput<'a>,
    pub frame: TeamFrame,
    pub read: GameRead,
    /// The formation's anchors (`TeamRole::FIELD_ORDER`).
    pub spots: Anchors,
    pub attack_goal: GoalSide,
    pub own_goal: Vec2,
}

impl<'a, 'b> RoleContext<'a, 'b> {
    pub fn new(c: &'b TeamPlayInput<'a>, frame: TeamFrame, read: GameRead, spots: Anchors) -> Self {
        let field = &c.cfg.field;
        RoleContext {
            c,
            frame,
            read,
            spots,
            attack_goal: frame.attacked_goal(),
            own_goal: frame.to_field(Vec2::new(0.0, -field.half_length())),
        }
    }

    /// The ball is in play (the referee's START): the ball may be played.
    pub fn ball_free_play(&self) -> bool {
        !self.read.stopped
    }

    /// The heading that faces the ball from `pos` (the robot's own, without a ball).
    pub fn face_ball(&self, pos: Vec2) -> f64 {
        self.c
            .ball_pos()
            .and_then(|b| (b - pos).normalized())
            .map_or(self.c.pose.heading_rad, Vec2::angle)
    }
}

/// The planners' state, kept from tick to tick.
#[derive(Debug, Clone, Default)]
pub struct Planners {
    /// The ball player's skill selector and skills (the keeper uses it for a ball at its feet).
    pub ball_play: BallPlay,
    /// The push in the team play.
    pub push: TeamPush,
    /// The last mu-field position plan: for which role, when, and the plan.
    pub position: Option<(TeamRole, Micros, PositionPlan)>,
    /// Where this robot is going (for a person).
    pub target: Option<Vec2>,
}

/// The plan of `role` this tick.
pub fn plan(role: TeamRole, x: &RoleContext, s: &mut Planners) -> TeamAction {
    match role {
        TeamRole::Keeper => keeper::plan(x, s),
        TeamRole::AttackerMain => ball_player::plan(x, s),
        TeamRole::AttackerAssist => assist::plan(x, s),
        _ => TeamAction::play(position::position(x, role, s)),
    }
}
