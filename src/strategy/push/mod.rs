//! The dynamic push in the team play, in one home: when the ball player may choose it and how
//! good a chance it is (`gate`, `chance`), the assist's preparation of our restart as a set
//! play (`set_play`), joining a push the ball player started, the pause after a push, and the
//! push's life on the robot (`life`: starting the passer or the pusher, declining, its end).
//! The ball player, the assist and the set plays all go through `TeamPush`; the passer's and
//! the pusher's state machines themselves are `play::Passer` and `play::Pusher`.

mod chance;
mod gate;
mod life;
mod set_play;

pub use chance::PushChance;
pub use gate::{chance_of, push_gate};
pub use life::{PushEnd, PushLife};
pub use set_play::{is_set_play, SetPlay, SetPlayPrep, SetPlaySearch, SET_PLAY_PERIOD_US};

use super::action::PushDirective;
use super::{TeamFrame, TeamPlayInput, TeamRole};
use crate::clock::Micros;
use crate::geom::{Pose2, Vec2};
use crate::play::PushState;

/// How long after a push (done, declined, aborted) the ball player does not choose another.
const PUSH_COOLDOWN_US: Micros = 5_000_000;

#[derive(Debug, Clone, Default)]
pub struct TeamPush {
    chance: PushChance,
    set_play: SetPlayPrep,
    /// No push is chosen or prepared before this.
    no_push_until_us: Micros,
}

impl TeamPush {
    /// This robot's role changed: a search begun in the old role answers nothing in the new.
    pub fn new_role(&mut self) {
        self.chance = PushChance::default();
        self.set_play = SetPlayPrep::default();
    }

    /// This robot's side of a push ended: the pause before the next begins.
    pub fn ended(&mut self, now: Micros) {
        self.no_push_until_us = now + PUSH_COOLDOWN_US;
    }

    fn allowed(&self, c: &TeamPlayInput) -> bool {
        c.cfg.play.team.push_skill && c.now >= self.no_push_until_us
    }

    /// The push this robot already plays, on the side its role plays.
    pub fn continuing(c: &TeamPlayInput, role: TeamRole) -> Option<PushDirective> {
        match c.pushing.filter(|side| *side == role)? {
            TeamRole::AttackerMain => Some(PushDirective::Pass),
            _ => Some(PushDirective::Push { attempt: 0 }),
        }
    }

    /// The ball player's chance of a push from here this tick (0 when the push is off or its
    /// gate shut), with a share of its spot search run.
    pub fn ball_player_chance(
        &mut self,
        c: &TeamPlayInput,
        frame: TeamFrame,
        our_set_play: bool,
    ) -> f64 {
        let gate = self
            .allowed(c)
            .then(|| push_gate(c, frame, our_set_play))
            .flatten();
        self.chance
            .look(c.now, c.cfg, gate.as_ref().map(|(_, q)| q));
        let found = self.chance.found(c.now);
        gate.map_or(0.0, |(free, _)| chance_of(free, found))
    }

    /// The assist joins the push the ball player started (its share says it is in the
    /// handshake, before the pass).
    pub fn join(&self, c: &TeamPlayInput) -> Option<PushDirective> {
        if !c.cfg.play.team.push_skill || c.pushing.is_some() {
            return None;
        }
        c.mates
            .iter()
            .find(|m| {
                m.role == Some(TeamRole::AttackerMain)
                    && m.push_state
                        .is_some_and(|s| (PushState::Ready..=PushState::WaitForPass).contains(&s))
            })
            .map(|m| PushDirective::Push {
                attempt: m.push_attempt,
            })
    }

    /// Where the assist waits at our restart prepared as a set play (`None`: no set play).
    pub fn set_play_wait(
        &mut self,
        c: &TeamPlayInput,
        anchor: Vec2,
        frame: TeamFrame,
        our_set_play: bool,
    ) -> Option<Pose2> {
        let prepare = our_set_play && self.allowed(c);
        self.set_play
            .tick(c, anchor, frame.attacked_goal(), prepare)
    }

    /// The spot this robot (the assist at our restart) waits to push from, for its share.
    pub fn proposed_spot(&self) -> Option<Vec2> {
        self.set_play.spot().map(|sp| sp.spot)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Circle;
    use crate::play::push_spots;
    use crate::strategy::input::fixture::{cfg, input, mate, robot};

    fn chance(obstacles: &[Circle], assist: Vec2) -> f64 {
        chance_at(Vec2::new(-2.0, -2.0), obstacles, assist, false)
    }

    /// The ball player's chance from `ball`, found by the team's look spread over ticks, after
    /// checking it is what the passer's own search finds in one go.
    fn chance_at(ball: Vec2, obstacles: &[Circle], assist: Vec2, set_play: bool) -> f64 {
        let cfg = cfg();
        let mates = [mate(5, assist, TeamRole::AttackerAssist)];
        let c = input(
            &cfg,
            ball - Vec2::new(0.0, 0.3),
            Some(ball),
            true,
            obstacles,
            &mates,
        );
        let frame = TeamFrame::of(cfg.team);
        let gate = push_gate(&c, frame, set_play);
        let one_go = gate.as_ref().map_or(0.0, |(free, q)| {
            chance_of(*free, push_spots(q, 1).0.first().map(|p| p.value))
        });
        let mut push = TeamPush::default();
        let mut sliced = push.ball_player_chance(&c, frame, set_play);
        if gate.is_none() {
            // A shut gate starts no look at all.
            assert!(!push.chance.looked() && push.chance.job.is_none());
        } else {
            let mut ticks = 1;
            while !push.chance.looked() {
                sliced = push.ball_player_chance(&c, frame, set_play);
                ticks += 1;
                assert!(ticks < 10_000, "the look never ends");
            }
            assert!(ticks > 1, "a look in one tick");
        }
        assert_eq!(sliced, one_go);
        one_go
    }

    #[test]
    fn the_push_is_a_chance_only_where_the_passer_would_find_a_spot() {
        let keeper = [robot(0.0, 8.3)];
        let open = chance(&keeper, Vec2::new(2.5, 3.0));
        assert!(open > 0.5, "free ball player, assist ahead: {open}");
        // The assist marked: no push.
        assert_eq!(
            chance(&[keeper[0], robot(2.8, 3.3)], Vec2::new(2.5, 3.0)),
            0.0
        );
        // The assist behind the ball: no push.
        assert_eq!(chance(&keeper, Vec2::new(2.5, -4.0)), 0.0);
        // Opponents ringing the ball's front 0.8 m off: every lane into their half shut, so
        // no spot, so no push (the passer would only decline after its budget).
        let mut wall: Vec<Circle> = (0..=4)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_4;
                robot(-2.0 + 0.8 * a.cos(), -2.0 + 0.8 * a.sin())
            })
            .collect();
        wall.push(keeper[0]);
        assert_eq!(chance(&wall, Vec2::new(2.5, 3.0)), 0.0);
    }

    #[test]
    fn a_throw_in_on_the_line_is_a_push_chance_where_open_play_there_is_none() {
        let keeper = [robot(0.0, 8.7)];
        let on_line = Vec2::new(5.75, 3.0);
        let assist = Vec2::new(3.75, 4.2);
        assert_eq!(chance_at(on_line, &keeper, assist, false), 0.0);
        let set_play = chance_at(on_line, &keeper, assist, true);
        assert!(set_play > 0.3, "our throw-in, the assist free: {set_play}");
    }

    #[test]
    fn after_a_push_none_is_chosen_or_prepared_for_the_cooldown() {
        let cfg = cfg();
        let keeper = [robot(0.0, 8.3)];
        let mates = [mate(5, Vec2::new(2.5, 3.0), TeamRole::AttackerAssist)];
        let ball = Vec2::new(-2.0, -2.0);
        let mut c = input(&cfg, ball, Some(ball), true, &keeper, &mates);
        let frame = TeamFrame::of(cfg.team);
        let mut push = TeamPush::default();
        push.ended(0);
        c.now = PUSH_COOLDOWN_US - 1;
        assert_eq!(push.ball_player_chance(&c, frame, false), 0.0);
        assert!(!push.chance.looked() && push.chance.job.is_none());
        assert_eq!(
            push.set_play_wait(&c, Vec2::new(2.5, 3.0), frame, true),
            None
        );
        // Once it is over, the look starts again.
        c.now = PUSH_COOLDOWN_US;
        push.ball_player_chance(&c, frame, false);
        assert!(push.chance.job.is_some() || push.chance.looked());
    }

    #[test]
    fn the_assist_joins_a_ball_player_in_the_handshake_and_plays_on_its_own_side() {
        let cfg = cfg();
        let mut passer = mate(2, Vec2::new(-2.0, -2.0), TeamRole::AttackerMain);
        passer.push_state = Some(PushState::Ready);
        passer.push_attempt = 7;
        let mates = [passer];
        let mut c = input(&cfg, Vec2::new(2.5, 3.0), None, false, &[], &mates);
        let push = TeamPush::default();
        assert_eq!(push.join(&c), Some(PushDirective::Push { attempt: 7 }));
        // Already pushing: nothing new to join; the side it plays goes on.
        c.pushing = Some(TeamRole::AttackerAssist);
        assert_eq!(push.join(&c), None);
        assert_eq!(
            TeamPush::continuing(&c, TeamRole::AttackerAssist),
            Some(PushDirective::Push { attempt: 0 })
        );
        assert_eq!(TeamPush::continuing(&c, TeamRole::DefenderMain), None);
        // Past the pass there is nothing to join.
        let mut late = passer;
        late.push_state = Some(PushState::Pass);
        let mates = [late];
        let c = input(&cfg, Vec2::new(2.5, 3.0), None, false, &[], &mates);
        assert_eq!(push.join(&c), None);
    }
}
