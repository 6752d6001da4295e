//! The sim server's safety rule: a robot whose commands stop for 100 ms is braked to a halt, and
//! drives again as soon as they return (issue 4). Real MSL robots do the same in their motor
//! controllers: a lost link must never leave a robot driving at its last setpoint.

use dynpush_proto::robot_to_sim::RobotCommand;

use crate::clock::Micros;

pub const COMMAND_TIMEOUT_US: Micros = 100_000;

#[derive(Debug, Clone, Default)]
pub struct Watchdog {
    last: Option<(RobotCommand, Micros)>,
    pub halted: bool,
    /// How many times the robot was braked for silence.
    pub halts: u32,
}

impl Watchdog {
    pub fn command_arrived(&mut self, cmd: RobotCommand, at_us: Micros) {
        if self.last.is_none_or(|(_, t)| at_us >= t) {
            self.last = Some((cmd, at_us));
        }
    }

    /// The command to apply at `now`.
    pub fn command(&mut self, now: Micros) -> RobotCommand {
        match self.last {
            Some((cmd, t)) if now.saturating_sub(t) <= COMMAND_TIMEOUT_US => {
                self.halted = false;
                cmd
            }
            _ => {
                if !self.halted && self.last.is_some() {
                    self.halts += 1;
                }
                self.halted = true;
                RobotCommand::HALT
            }
        }
    }

    /// Microseconds since the last command; `None` before the first.
    pub fn silence_us(&self, now: Micros) -> Option<Micros> {
        self.last.map(|(_, t)| now.saturating_sub(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive() -> RobotCommand {
        RobotCommand {
            vx_mps: 1.0,
            ..RobotCommand::HALT
        }
    }

    #[test]
    fn silence_brakes_and_a_returning_command_resumes() {
        let mut w = Watchdog::default();
        assert_eq!(
            w.command(0),
            RobotCommand::HALT,
            "a robot not yet joined stands"
        );
        assert!(w.halted);
        assert_eq!(w.halts, 0, "never heard is not a halt for silence");
        w.command_arrived(drive(), 1_000);
        assert_eq!(w.command(50_000), drive());
        assert_eq!(w.command(101_000), drive(), "100 ms exactly is still alive");
        assert_eq!(w.command(101_001), RobotCommand::HALT);
        assert!(w.halted);
        assert_eq!(w.halts, 1);
        w.command_arrived(drive(), 200_000);
        assert_eq!(w.command(200_500), drive());
        assert!(!w.halted);
    }

    #[test]
    fn an_older_command_does_not_replace_a_newer_one() {
        let mut w = Watchdog::default();
        w.command_arrived(drive(), 10_000);
        w.command_arrived(RobotCommand::HALT, 5_000);
        assert_eq!(w.command(10_000), drive());
    }
}
