//! The brain's part in the team play (a robot in the `team` role): the team's ball and the
//! teammates as the team play needs them, one decision of the team play at its rate, and the push play it
//! directs (`strategy::push::PushLife`: its passer or its pusher, and its end).

use super::{Brain, RefereeMode};
use crate::clock::{elapsed_s, Micros};
use crate::fusion::BallEstimate;
use crate::geom::{Circle, Vec2};
use crate::play::{PlayOutput, PushState};
use crate::strategy::push::PushEnd;
use crate::strategy::{MateInfo, TeamMotion, TeamPlayInput, TeamRole};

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
                    push_target: Vec2::new(s.push.push_target[0], s.push.push_target[1]),
                    push_intercept: s.push.intercept.map(|p| Vec2::new(p[0], p[1])),
                }
            })
            .collect()
    }

    /// The team play's output this tick: a fresh decision when one is due, or every tick while
    /// a push is in play (its run-up is a feedback law on the ball's time to go), else the last
    /// decision held (`TeamCadence`).
    pub(super) fn team_output(&mut self, now: Micros, obstacles: &[Circle]) -> PlayOutput {
        if self.push_life.side.is_none() {
            if let Some(out) = self.cadence.held(now) {
                return out;
            }
        }
        let out = self.team_decide(now, obstacles);
        self.cadence.decided(now, out);
        out
    }

    /// One decision of the team play (a robot in the `team` role), the push play when one runs.
    pub(super) fn team_decide(&mut self, now: Micros, obstacles: &[Circle]) -> PlayOutput {
        let pose = self.fusion.pose(now);
        let vel = self.fusion.velocity();
        let mates = self.mate_infos(now);
        let was_pushing = self.push_life.side.is_some();
        let end = self
            .push_life
            .end(now, self.passer.as_mut(), self.pusher.as_ref(), &mates);
        if end == Some(PushEnd::Declined) {
            self.push_declines += 1;
        }
        if end.is_some() || self.referee != RefereeMode::Play {
            // A push does not survive the referee stopping play either.
            self.push_life.side = None;
        }
        if was_pushing && self.push_life.side.is_none() {
            if let Some(tp) = &mut self.team_play {
                tp.push_ended(now);
            }
        }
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
            pushing: self.push_life.side,
        };
        let Some(tp) = &mut self.team_play else {
            return PlayOutput::stop(false);
        };
        let action = tp.tick(&input);
        if let Some(d) = action.push {
            self.push_life.take_up(
                d,
                now,
                &self.cfg,
                &mates,
                obstacles,
                &mut self.passer,
                &mut self.pusher,
            );
        }
        match action.motion {
            TeamMotion::Play(out) => out,
            TeamMotion::Halt => PlayOutput::stop(self.fusion.ball_held),
            TeamMotion::ByPush => self.play(now, pose, vel, obstacles),
        }
    }
}
