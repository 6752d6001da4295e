//! The team play at its decision rate (`strategy::TEAM_PLAY_PERIOD_US`) inside the 1 kHz tick:
//! a decision is taken when one is due, and between decisions its output is held for the goto
//! action to follow. The schedule is a function of the ticks' `now` alone, so the lab and the
//! daemon (which call the same `Brain::tick`) decide at the same ticks, and a rerun of a
//! recording decides where the recorded run did.

use crate::clock::Micros;
use crate::play::PlayOutput;
use crate::strategy::TEAM_PLAY_PERIOD_US;

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct TeamCadence {
    /// The next decision is due at this tick.
    next_us: Micros,
    /// The last decision's output.
    held: Option<PlayOutput>,
}

impl TeamCadence {
    /// Something the decision must answer at once came in (the referee spoke, a teammate left):
    /// decide at the next tick.
    pub fn wake(&mut self) {
        self.held = None;
    }

    /// The last decision's output while no new one is due. Its kick is not asked for again:
    /// `KickHold` repeats a kick for its window, and a held kick would restart that window every
    /// tick.
    pub fn held(&self, now: Micros) -> Option<PlayOutput> {
        self.held
            .filter(|_| now < self.next_us)
            .map(|out| PlayOutput {
                kick_effort: 0.0,
                ..out
            })
    }

    /// A decision was taken at `now`.
    pub fn decided(&mut self, now: Micros, out: PlayOutput) {
        self.next_us = now + TEAM_PLAY_PERIOD_US;
        self.held = Some(out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;

    #[test]
    fn a_decision_is_held_for_its_period_without_its_kick_and_a_wake_ends_it() {
        let mut c = TeamCadence::default();
        assert_eq!(c.held(0), None, "nothing decided yet");
        let out = PlayOutput {
            kick_effort: 30.0,
            ..PlayOutput::goto(Pose2::default(), 1.0, true)
        };
        c.decided(5_000, out);
        let held = c.held(5_001).expect("held");
        assert_eq!(held.motion, out.motion);
        assert!(held.handler_on);
        assert_eq!(held.kick_effort, 0.0);
        assert!(c.held(5_000 + TEAM_PLAY_PERIOD_US - 1).is_some());
        assert_eq!(c.held(5_000 + TEAM_PLAY_PERIOD_US), None, "due again");
        c.wake();
        assert_eq!(c.held(5_002), None, "woken: decide now");
    }
}
