//! The team play's last stage: what this robot does this tick, as motion for the brain's goto
//! action, and apart from it what it tells the push play.

use super::TeamRole;
use crate::play::PlayOutput;

/// How this robot moves this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TeamMotion {
    /// The play's own output: a pose to drive to, the handler, a kick.
    Play(PlayOutput),
    /// Stand still (the referee stopped play, no restart to prepare).
    Halt,
    /// The push play drives: its side (the passer's or the pusher's state machine) decides the
    /// motion.
    ByPush,
}

/// What the team play asks of the push play (the push protocol, `strategy::push`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PushDirective {
    /// Begin (or go on with) the push as the passer.
    Pass,
    /// Join the push the ball player started, as the pusher, at its attempt.
    Push { attempt: u16 },
}

impl PushDirective {
    /// The side of the push the directive plays.
    pub fn side(self) -> TeamRole {
        match self {
            PushDirective::Pass => TeamRole::AttackerMain,
            PushDirective::Push { .. } => TeamRole::AttackerAssist,
        }
    }
}

/// One tick's decision: the motion, and a push directive when the push play takes the tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeamAction {
    pub motion: TeamMotion,
    pub push: Option<PushDirective>,
}

impl TeamAction {
    pub fn play(out: PlayOutput) -> Self {
        TeamAction {
            motion: TeamMotion::Play(out),
            push: None,
        }
    }

    pub fn halt() -> Self {
        TeamAction {
            motion: TeamMotion::Halt,
            push: None,
        }
    }

    /// The push play takes the tick on this side.
    pub fn push(d: PushDirective) -> Self {
        TeamAction {
            motion: TeamMotion::ByPush,
            push: Some(d),
        }
    }
}
