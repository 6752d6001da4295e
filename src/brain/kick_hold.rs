//! A kick is one tick's command, but the command reaches the wheels through a latest-value
//! stream (the daemon's publisher, the sim applying the newest command per step), which may skip
//! that tick. So the brain repeats the effort for a short while; the kicker fires once per charge
//! (0.5 s recharge), so a held kick still kicks once. Held in the brain, not the daemon, so the
//! lab and the match issue the same commands.

use dynpush_proto::robot_to_sim::RobotCommand;

use crate::clock::Micros;

/// How long a kick command is repeated: far below the kicker's 0.5 s recharge, far above the
/// few ms a latest-value hand-off can lose.
pub const KICK_HOLD_US: Micros = 20_000;

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KickHold {
    /// The effort being held and until when.
    held: Option<(f64, Micros)>,
}

impl KickHold {
    /// `cmd` with a kick of the last `KICK_HOLD_US` repeated when it asks for none.
    pub fn apply(&mut self, now: Micros, mut cmd: RobotCommand) -> RobotCommand {
        if cmd.kick_effort > 0.0 {
            self.held = Some((cmd.kick_effort, now + KICK_HOLD_US));
        } else if let Some((effort, until)) = self.held {
            if now < until {
                cmd.kick_effort = effort;
            } else {
                self.held = None;
            }
        }
        cmd
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_one_tick_kick_is_held_for_its_window_and_then_released() {
        let mut h = KickHold::default();
        let kick = RobotCommand {
            kick_effort: 40.0,
            ..RobotCommand::HALT
        };
        assert_eq!(h.apply(1_000, kick).kick_effort, 40.0);
        assert_eq!(h.apply(2_000, RobotCommand::HALT).kick_effort, 40.0);
        assert_eq!(
            h.apply(1_000 + KICK_HOLD_US - 1, RobotCommand::HALT)
                .kick_effort,
            40.0
        );
        assert_eq!(
            h.apply(1_000 + KICK_HOLD_US, RobotCommand::HALT)
                .kick_effort,
            0.0
        );
        assert_eq!(h.apply(50_000, RobotCommand::HALT).kick_effort, 0.0);
    }
}
