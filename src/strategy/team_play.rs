//! One robot's part in the team, as a pipeline of stages run every tick on this robot's own
//! picture: the situation (`situation.rs`) → the formation's anchors (`formation.rs`) → the
//! team's roles (`assignment.rs`) → the planner of this robot's role (`planners/`) → its
//! action (`action.rs`: motion, and apart from it what the push play is told).
//!
//! The pipeline runs at the team play's decision rate, `TEAM_PLAY_PERIOD_US` (the brain holds
//! its output between, and the goto action follows it at 1 kHz), and inside it the stages at
//! the rates their inputs change at: the ball player and the keeper every decision (the ball
//! moves), the role assignment every 20 ms, the mu-field positions every 100 ms or when the
//! role changes.

use dynpush_proto::RobotId;
use serde::Serialize;

use super::action::TeamAction;
use super::assignment::Assignment;
use super::ball_play::BallPlay;
use super::formation::anchors;
use super::planners::{self, Planners, RoleContext};
use super::positioning::PositionPlan;
use super::push::TeamPush;
use super::situation;
use super::{TeamFrame, TeamPlayInput, TeamRole};
use crate::clock::Micros;
use crate::geom::Vec2;

/// The team play decides every 10 ms (100 Hz). Its inputs move slower than that: vision frames
/// come at 68 Hz, teammates' shares at 10 Hz, and the robot itself covers 2.5 cm in 10 ms at
/// full speed, which the goto action, re-planned every 1 ms tick, corrects in between. Deciding
/// every tick was half of the lab's time (callgrind) for no change of what was decided. A push
/// in play is decided every tick: the run-up is a feedback law on the ball's time to go.
pub const TEAM_PLAY_PERIOD_US: Micros = 10_000;

/// The team play's background searches (the push's chance, the set play) do this many 1 ms
/// ticks' shares of their work each decision, so a search takes as long in game time as when
/// the team play ran every tick.
pub const SLICES_PER_DECISION: usize = (TEAM_PLAY_PERIOD_US / 1_000) as usize;

/// What a person (and the lab) sees of the team play.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TeamPlayStatus {
    pub role: &'static str,
    pub skill: &'static str,
    pub target: Option<[f64; 2]>,
}

#[derive(Debug, Clone, Default)]
pub struct TeamPlay {
    assignment: Assignment,
    /// The role this robot plays, as it assigned the team last.
    pub role: Option<TeamRole>,
    planners: Planners,
}

impl TeamPlay {
    pub fn status(&self) -> TeamPlayStatus {
        TeamPlayStatus {
            role: self.role.map_or("-", TeamRole::name),
            skill: if self.role == Some(TeamRole::AttackerMain) {
                self.planners.ball_play.skill_name()
            } else {
                "-"
            },
            target: self.planners.target.map(Vec2::to_array),
        }
    }

    /// The ball player's skills (the lab reads what its kicks were).
    pub fn ball_play(&self) -> &BallPlay {
        &self.planners.ball_play
    }

    /// The push in the team play.
    pub fn push(&self) -> &TeamPush {
        &self.planners.push
    }

    /// The coarse mu-field grid of the last position plan (for a heat map).
    pub fn position_plan(&self) -> Option<(TeamRole, &PositionPlan)> {
        self.planners.position.as_ref().map(|(r, _, p)| (*r, p))
    }

    /// The spot this robot (the assist at our restart) waits to push from, for its share.
    pub fn proposed_push_spot(&self) -> Option<Vec2> {
        self.planners.push.proposed_spot()
    }

    /// The team's roles as this robot assigned them.
    pub fn assignment(&self) -> &[(RobotId, TeamRole)] {
        self.assignment.current()
    }

    /// This robot's side of a push ended.
    pub fn push_ended(&mut self, now: Micros) {
        self.planners.push.ended(now);
        self.planners.ball_play.reset();
    }

    pub fn tick(&mut self, c: &TeamPlayInput) -> TeamAction {
        let frame = TeamFrame::of(c.cfg.team);
        let read = situation::read(c, frame);
        let spots = anchors(
            frame,
            &c.cfg.field,
            read.situation,
            c.ball_pos().unwrap_or(Vec2::ZERO),
        );
        let role = self.assignment.tick(c, &spots, self.role);
        if role != self.role {
            self.change_role(role);
        }
        let Some(role) = self.role else {
            return TeamAction::halt();
        };
        if let Some(d) = TeamPush::continuing(c, role) {
            return TeamAction::push(d);
        }
        if read.halt() {
            return TeamAction::halt();
        }
        planners::plan(
            role,
            &RoleContext::new(c, frame, read, spots),
            &mut self.planners,
        )
    }

    fn change_role(&mut self, role: Option<TeamRole>) {
        if self.role == Some(TeamRole::AttackerMain) {
            self.planners.ball_play.reset();
        }
        self.role = role;
        self.planners.position = None;
        self.planners.push.new_role();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::action::{PushDirective, TeamMotion};
    use crate::strategy::input::fixture::{cfg, input, mate};

    #[test]
    fn the_pipeline_halts_goes_on_with_a_push_and_gives_the_keeper_its_line() {
        let mut cfg = cfg();
        let mates = [mate(5, Vec2::new(2.5, 3.0), TeamRole::AttackerAssist)];
        let ball = Some(Vec2::new(-2.0, -1.7));
        let mut c = input(&cfg, Vec2::new(-2.0, -2.0), ball, true, &[], &mates);
        // A push this robot plays as the passer keeps it the ball player, and the push goes on.
        c.pushing = Some(TeamRole::AttackerMain);
        let mut tp = TeamPlay::default();
        assert_eq!(tp.tick(&c).push, Some(PushDirective::Pass));
        assert_eq!(tp.role, Some(TeamRole::AttackerMain));
        // STOP with nothing to prepare: stand.
        c.pushing = None;
        c.play_on = false;
        assert_eq!(tp.tick(&c).motion, TeamMotion::Halt);
        // This robot the team's keeper: it keeps its line in front of our goal.
        cfg.play.team.keeper_id = Some(cfg.id);
        let mut c = input(&cfg, Vec2::new(0.0, -8.0), ball, false, &[], &mates);
        c.now = 1;
        let mut tp = TeamPlay::default();
        let a = tp.tick(&c);
        assert_eq!(tp.role, Some(TeamRole::Keeper));
        let TeamMotion::Play(out) = a.motion else {
            panic!("{a:?}")
        };
        let crate::play::Motion::Goto { target, .. } = out.motion else {
            panic!("{out:?}")
        };
        assert!(target.pos.y < -8.0, "on the goal line: {target:?}");
        assert_eq!(tp.status().role, "keeper");
    }
}
