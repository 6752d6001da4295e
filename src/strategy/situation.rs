//! The team play's first stage: what the game is doing now, read from the referee and the
//! ball. Every robot reads it from its own picture (the formation, the roles and the planners
//! all start from it).

use super::formation::RESTART_DISTANCE_M;
use super::push::is_set_play;
use super::{Restart, SetPiece, TeamFrame, TeamPlayInput};

/// An opponent this close to the ball (centre to ball edge) is on it.
const ON_BALL_M: f64 = 0.45;
/// A ball slower than this can be an opponent's (it holds it, or dribbles it).
const ON_BALL_SPEED_MPS: f64 = 1.5;

/// What the team is doing, as the formation sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Situation {
    /// We have the ball, or it is free in their half.
    Attack,
    /// They have it, or it is free in ours.
    Defend,
    OurRestart(SetPiece),
    TheirRestart(SetPiece),
}

/// The game as this robot reads it this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GameRead {
    pub situation: Situation,
    /// The restart in force, until it is taken.
    pub restart: Option<Restart>,
    /// Our restart, one prepared as a push (a free kick, a throw-in, a corner).
    pub our_set_play: bool,
    /// An opponent holds (or is on) the ball.
    pub opponent_on_ball: bool,
    /// The referee stands the game (no START yet, or a STOP).
    pub stopped: bool,
    /// How far every robot keeps off the ball now: the distance at their restart (3 m, 1 m at
    /// a dropped ball while play stands), with a margin; 0 otherwise.
    pub keep_off_m: f64,
}

impl GameRead {
    /// Nothing to prepare while play stands (STOP, half time, the end): stand where we are.
    pub fn halt(&self) -> bool {
        self.stopped && self.restart.is_none_or(|r| r.started_us.is_some())
    }
}

pub fn read(c: &TeamPlayInput, frame: TeamFrame) -> GameRead {
    let ball_pos = c.ball_pos();
    let restart = c.restart.filter(|r| !r.taken(c.now, ball_pos));
    let opponent_on_ball = c.ball.is_some_and(|b| {
        b.vel.norm() < ON_BALL_SPEED_MPS
            && c.obstacles
                .iter()
                .any(|o| o.centre.distance(b.pos) < o.radius_m + ON_BALL_M)
    });
    let mate_holds = c.mates.iter().any(|m| m.holds_ball);
    let situation = match restart {
        Some(r) if r.ours => Situation::OurRestart(r.kind),
        Some(r) => Situation::TheirRestart(r.kind),
        None => {
            let in_their_half = ball_pos.is_some_and(|b| frame.to_team(b).y > 0.0);
            if c.held || mate_holds || (!opponent_on_ball && in_their_half) {
                Situation::Attack
            } else {
                Situation::Defend
            }
        }
    };
    let stopped = !c.play_on;
    let keep_off_m = match situation {
        Situation::TheirRestart(SetPiece::DropBall) | Situation::OurRestart(SetPiece::DropBall)
            if stopped =>
        {
            1.0 + 0.3
        }
        Situation::TheirRestart(_) => RESTART_DISTANCE_M + 0.3,
        _ => 0.0,
    };
    GameRead {
        situation,
        restart,
        our_set_play: restart.is_some_and(|r| r.ours && is_set_play(r.kind)),
        opponent_on_ball,
        stopped,
        keep_off_m,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;
    use crate::strategy::input::fixture::{cfg, input, robot};

    #[test]
    fn the_game_is_read_from_the_referee_and_the_ball() {
        let cfg = cfg();
        let frame = TeamFrame::of(cfg.team);
        let their_half = Some(Vec2::new(1.0, 3.0));
        let free = input(&cfg, Vec2::ZERO, their_half, false, &[], &[]);
        assert_eq!(read(&free, frame).situation, Situation::Attack);
        // An opponent on that ball: we defend.
        let on_ball = [robot(1.0, 3.5)];
        let pressed = input(&cfg, Vec2::ZERO, their_half, false, &on_ball, &[]);
        let r = read(&pressed, frame);
        assert!(r.opponent_on_ball);
        assert_eq!(r.situation, Situation::Defend);
        // Their free kick while play stands: keep 3 m (and a margin) off the ball, prepare.
        let mut theirs = free.clone();
        theirs.play_on = false;
        theirs.restart = Some(Restart::given(SetPiece::FreeKick, false));
        let r = read(&theirs, frame);
        assert_eq!(r.situation, Situation::TheirRestart(SetPiece::FreeKick));
        assert!((r.keep_off_m - 3.3).abs() < 1e-12);
        assert!(!r.halt());
        // Our throw-in is a set play; a goal kick is not.
        let mut ours = theirs.clone();
        ours.restart = Some(Restart::given(SetPiece::ThrowIn, true));
        assert!(read(&ours, frame).our_set_play);
        ours.restart = Some(Restart::given(SetPiece::GoalKick, true));
        assert!(!read(&ours, frame).our_set_play);
        // A STOP with nothing to prepare: halt.
        let mut stop = free.clone();
        stop.play_on = false;
        assert!(read(&stop, frame).halt());
    }
}
