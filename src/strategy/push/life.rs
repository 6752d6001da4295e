//! The push's life on one robot of a team: taking up a directive of the team play (starting the
//! passer's or the pusher's state machine), the passer declining a push it cannot get under way,
//! and the end of this robot's side (done, aborted, or a pusher left waiting by a ball player
//! that gave the push up). The state machines are `play::Passer` and `play::Pusher`; the brain
//! holds them and runs them on the directive's tick.

use super::super::action::PushDirective;
use super::super::{MateInfo, TeamFrame, TeamRole};
use crate::clock::Micros;
use crate::config::BrainConfig;
use crate::geom::{Circle, Vec2};
use crate::play::{Handshake, Passer, PushState, Pusher};

/// A passer in a game that has not agreed a pass this long after choosing the push declines.
pub const PUSH_DECLINE_US: Micros = 3_000_000;

/// How this robot's side of a push ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PushEnd {
    /// Done or aborted (or its partner gave it up).
    Over,
    /// The passer gave it up before agreeing a pass (the report's check after the mu-field,
    /// §3.5.1, found no clear depth pass in time).
    Declined,
}

#[derive(Debug, Clone, Default)]
pub struct PushLife {
    /// This robot's side of the push in progress.
    pub side: Option<TeamRole>,
    /// Pushes this robot started as the passer (the next one's attempt number).
    attempts: u16,
    /// When this robot's side of the running push began.
    started_us: Micros,
    /// Where the running push sends the ball: the open side of the goal as the passer saw it
    /// from the pusher's spot (a keeper stands in the middle), shared to the pusher in the push
    /// share.
    pub aim: Option<Vec2>,
}

impl PushLife {
    /// Whether this robot's side of the push is over (and how), with the passer's or the
    /// pusher's state machine as it stands; `None`: it goes on (or none runs).
    pub fn end(
        &self,
        now: Micros,
        passer: Option<&mut Passer>,
        pusher: Option<&Pusher>,
        mates: &[MateInfo],
    ) -> Option<PushEnd> {
        match self.side {
            Some(TeamRole::AttackerMain) => {
                let Some(p) = passer else {
                    return Some(PushEnd::Over);
                };
                // In a game the ball cannot wait: no pass on within the budget, decline and
                // let the skill selector choose again (a drill waits the handshake's budget).
                if matches!(p.hs.state, PushState::Ready | PushState::DriveToPosition)
                    && now.saturating_sub(self.started_us) > PUSH_DECLINE_US
                {
                    p.hs.abort(now, "declined");
                    return Some(PushEnd::Declined);
                }
                matches!(p.hs.state, PushState::Done | PushState::Abort).then_some(PushEnd::Over)
            }
            Some(_) => {
                let Some(p) = pusher else {
                    return Some(PushEnd::Over);
                };
                if matches!(p.hs.state, PushState::Done | PushState::Abort) {
                    return Some(PushEnd::Over);
                }
                let passer_on = mates.iter().any(|m| {
                    m.role == Some(TeamRole::AttackerMain)
                        && m.push_state
                            .is_some_and(|st| (PushState::Ready..=PushState::Push).contains(&st))
                });
                (!passer_on && p.hs.state != PushState::Push).then_some(PushEnd::Over)
            }
            None => None,
        }
    }

    /// Takes up the team play's directive: when this robot plays no side yet, the side's state
    /// machine starts (the passer with the attempt after its last and the assist's proposed
    /// spot, aiming at the open part of the goal as seen from the assist; the pusher at the
    /// passer's attempt, aiming where the passer's plan says).
    #[allow(clippy::too_many_arguments)]
    pub fn take_up(
        &mut self,
        d: PushDirective,
        now: Micros,
        cfg: &BrainConfig,
        mates: &[MateInfo],
        obstacles: &[Circle],
        passer: &mut Option<Passer>,
        pusher: &mut Option<Pusher>,
    ) {
        if self.side.is_some() {
            return;
        }
        self.side = Some(d.side());
        self.started_us = now;
        match d {
            PushDirective::Pass => {
                self.attempts = self.attempts.wrapping_add(1);
                let mut hs = Handshake::new(cfg.play.handshake);
                hs.attempt = self.attempts;
                let mut p = Passer::new(hs);
                let assist = mates
                    .iter()
                    .find(|m| m.role == Some(TeamRole::AttackerAssist));
                p.proposal = assist
                    .filter(|m| m.push_state == Some(PushState::GoToStart))
                    .and_then(|m| m.push_intercept);
                *passer = Some(p);
                let side = TeamFrame::of(cfg.team).attacked_goal();
                self.aim = assist
                    .and_then(|m| {
                        crate::lanes::shot_aim(
                            &cfg.field,
                            side,
                            m.pos,
                            obstacles,
                            cfg.ball_radius_m,
                        )
                    })
                    .map(|a| a.aim);
            }
            PushDirective::Push { attempt } => {
                let mut hs = Handshake::new(cfg.play.handshake);
                hs.attempt = attempt;
                *pusher = Some(Pusher::new(hs));
                self.aim = mates
                    .iter()
                    .find(|m| m.role == Some(TeamRole::AttackerMain))
                    .map(|m| m.push_target);
            }
        }
    }
}
