//! Set pieces (MSL rules): which restart the referee gave, to whom, and whether it has been
//! taken. A restart is a pass: the taker plays the ball to a teammate, then open play resumes.

use dynpush_proto::refbox::Command;
use serde::Serialize;

use crate::clock::Micros;
use crate::geom::Vec2;

/// The restart is over once the ball moved this far from where it was placed (MSL: the ball is
/// in play when it has moved) ...
pub const RESTART_MOVED_M: f64 = 0.3;
/// ... or this long after START: the referee's limit for taking a restart (the autoref then
/// gives a dropped ball), after which the team plays on as in open play.
pub const RESTART_TAKE_US: Micros = 7_000_000;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SetPiece {
    Kickoff,
    FreeKick,
    GoalKick,
    ThrowIn,
    Corner,
    Penalty,
    DropBall,
}

impl SetPiece {
    pub fn from_command(c: Command) -> Option<SetPiece> {
        Some(match c {
            Command::Kickoff => SetPiece::Kickoff,
            Command::Freekick => SetPiece::FreeKick,
            Command::Goalkick => SetPiece::GoalKick,
            Command::Throwin => SetPiece::ThrowIn,
            Command::Corner => SetPiece::Corner,
            Command::Penalty => SetPiece::Penalty,
            Command::DropBall => SetPiece::DropBall,
            _ => return None,
        })
    }
}

/// The restart in force: given, then started, then taken.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Restart {
    pub kind: SetPiece,
    /// Ours to take (a dropped ball is nobody's).
    pub ours: bool,
    /// When START came; `None` while the robots still get into place.
    pub started_us: Option<Micros>,
    /// Where the ball was when START came.
    pub ball_at: Option<Vec2>,
}

impl Restart {
    pub fn given(kind: SetPiece, ours: bool) -> Self {
        Restart {
            kind,
            ours: ours && kind != SetPiece::DropBall,
            started_us: None,
            ball_at: None,
        }
    }

    pub fn start(&mut self, now: Micros, ball: Option<Vec2>) {
        self.started_us = Some(now);
        self.ball_at = ball;
    }

    /// Taken: the ball has moved since START, or the time to take it is up.
    pub fn taken(&self, now: Micros, ball: Option<Vec2>) -> bool {
        let Some(t0) = self.started_us else {
            return false;
        };
        if now.saturating_sub(t0) >= RESTART_TAKE_US {
            return true;
        }
        match (self.ball_at, ball) {
            (Some(a), Some(b)) => a.distance(b) > RESTART_MOVED_M,
            _ => false,
        }
    }
}
