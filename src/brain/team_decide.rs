//! The brain's part in the team play (a robot in the `team` role): the team's ball and the
//! teammates as the team play needs them, and one tick of the team play with the push play it
//! may start — its passer or its pusher — and its end (done, declined, aborted).

use dynpush_proto::team::RoleTag;

use super::{Brain, RefereeMode, PUSH_DECLINE_US};
use crate::clock::{elapsed_s, Micros};
use crate::fusion::BallEstimate;
use crate::geom::{Circle, Vec2};
use crate::play::{Handshake, Passer, PlayOutput, PushState, Pusher};
use crate::strategy::{MateInfo, TeamAction, TeamFrame, TeamPlayInput, TeamRole};

impl Brain {
    /// The ball as the team knows it: this robot's own estimate fused with the teammates'
    /// (every robot then assigns roles from nearly the same ball, and a ball hidden from us
    /// behind an opponent is still known).
    pub fn team_ball(&self, now: Micros) -> Option<BallEstimate> {
        // A held ball is where the holder's mouth is: our own picture is exact then.
        if self.fusion.ball_held {
            return self.ball(now);
        }
        let mut balls: Vec<BallEstimate> = self.ball(now).into_iter().collect();
        balls.extend(self.team.mates_ball(now));
        crate::team::fuse_balls(&balls, now)
    }

    /// The teammates as the team play needs them.
    pub(super) fn mate_infos(&self, now: Micros) -> Vec<MateInfo> {
        self.team
            .fresh_mates(now)
            .map(|(id, s, _)| {
                let dt = elapsed_s(now, s.t_us);
                MateInfo {
                    id,
                    pos: Vec2::new(s.pose[0] + s.vel[0] * dt, s.pose[1] + s.vel[1] * dt),
                    vel: Vec2::new(s.vel[0], s.vel[1]),
                    holds_ball: s.ball.is_some_and(|b| b.held),
                    role: TeamRole::from_tag(s.role),
                    push_state: PushState::from_u8(s.push.state),
                    push_attempt: s.push.attempt,
                }
            })
            .collect()
    }

    /// Whether this robot's side of the push is over: the passer done or aborted; the pusher
    /// done, aborted, or left waiting by a ball player that gave the push up.
    pub(super) fn push_over(&mut self, now: Micros) -> bool {
        match self.push_side {
            Some(TeamRole::AttackerMain) => {
                let Some(p) = &mut self.passer else {
                    return true;
                };
                // In a game the ball cannot wait: no pass on within the budget, decline and
                // let the skill selector choose again (a drill waits the handshake's budget).
                if matches!(p.hs.state, PushState::Ready | PushState::DriveToPosition)
                    && now.saturating_sub(self.push_started_us) > PUSH_DECLINE_US
                {
                    p.hs.abort(now, "declined");
                    self.push_declines += 1;
                    return true;
                }
                matches!(p.hs.state, PushState::Done | PushState::Abort)
            }
            Some(_) => {
                let Some(p) = &self.pusher else {
                    return true;
                };
                if matches!(p.hs.state, PushState::Done | PushState::Abort) {
                    return true;
                }
                let passer_on = self.team.fresh_mates(now).any(|(_, s, _)| {
                    s.role == RoleTag::AttackerMain
                        && PushState::from_u8(s.push.state)
                            .is_some_and(|st| (PushState::Ready..=PushState::Push).contains(&st))
                });
                !passer_on && p.hs.state != PushState::Push
            }
            None => false,
        }
    }

    /// One tick of the team play (a robot in the `team` role), the push play when one runs.
    pub(super) fn team_decide(&mut self, now: Micros, obstacles: &[Circle]) -> PlayOutput {
        let pose = self.fusion.pose(now);
        let vel = self.fusion.velocity();
        let was_pushing = self.push_side.is_some();
        if self.push_over(now) || self.referee != RefereeMode::Play {
            // A push does not survive the referee stopping play either.
            self.push_side = None;
        }
        if was_pushing && self.push_side.is_none() {
            if let Some(tp) = &mut self.team_play {
                tp.push_ended(now);
            }
        }
        let mates = self.mate_infos(now);
        let input = TeamPlayInput {
            now,
            cfg: &self.cfg,
            pose,
            vel,
            ball: self.team_ball(now),
            held: self.fusion.ball_held,
            obstacles,
            mates: &mates,
            play_on: self.referee == RefereeMode::Play,
            restart: self.restart,
            pushing: self.push_side,
        };
        let Some(tp) = &mut self.team_play else {
            return PlayOutput::stop(false);
        };
        match tp.tick(&input) {
            TeamAction::Act(out) => out,
            TeamAction::Halt => PlayOutput::stop(self.fusion.ball_held),
            TeamAction::Passer => {
                if self.push_side.is_none() {
                    self.push_attempts = self.push_attempts.wrapping_add(1);
                    let mut hs = Handshake::new(self.cfg.play.handshake);
                    hs.attempt = self.push_attempts;
                    let mut passer = Passer::new(hs);
                    passer.proposal = self
                        .team
                        .fresh_mates(now)
                        .find(|(_, s, _)| s.role == RoleTag::AttackerAssist)
                        .and_then(|(_, s, _)| {
                            (s.push.state == PushState::GoToStart as u8)
                                .then_some(s.push.intercept)
                                .flatten()
                        })
                        .map(|p| Vec2::new(p[0], p[1]));
                    self.passer = Some(passer);
                    self.push_side = Some(TeamRole::AttackerMain);
                    self.push_started_us = now;
                    let side = TeamFrame::of(self.cfg.team).attacked_goal();
                    self.push_aim = mates
                        .iter()
                        .find(|m| m.role == Some(TeamRole::AttackerAssist))
                        .and_then(|m| {
                            crate::strategy::shot_aim(
                                &self.cfg.field,
                                side,
                                m.pos,
                                obstacles,
                                self.cfg.ball_radius_m,
                            )
                        })
                        .map(|a| a.aim);
                }
                self.play(now, pose, vel, obstacles)
            }
            TeamAction::Pusher { attempt } => {
                if self.push_side.is_none() {
                    let mut hs = Handshake::new(self.cfg.play.handshake);
                    hs.attempt = attempt;
                    self.pusher = Some(Pusher::new(hs));
                    self.push_side = Some(TeamRole::AttackerAssist);
                    self.push_started_us = now;
                    self.push_aim = self
                        .team
                        .fresh_mates(now)
                        .find(|(_, s, _)| s.role == RoleTag::AttackerMain)
                        .map(|(_, s, _)| Vec2::new(s.push.push_target[0], s.push.push_target[1]));
                }
                self.play(now, pose, vel, obstacles)
            }
        }
    }
}
