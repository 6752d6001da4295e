//! The RefBox's logs written as the official RefBox writes them, so that a simulated game goes
//! through the same tools as a real one (`dynpush refbox --msl-log DIR`): the event log's lines
//! and the worldstate logs' frames. Pure: the lines come out as text, the shell writes them.

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;

use super::events::code_of;

/// The legacy protocol's placeholder code, for the commands it has no code for.
const DUMMY_CODE: char = '*';

/// The event log's clocks: the part's game clock from its start command, and its running clock
/// from START to what stops play.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventLogWriter {
    part_started_ms: Option<u64>,
    running_ms: u64,
    play_since_ms: Option<u64>,
}

impl EventLogWriter {
    /// The line for `command` to `team` sent at `epoch_ms` in `phase` (the RefBox's phase
    /// after it, e.g. `1st Half - STOP`), its newline included.
    pub fn line(
        &mut self,
        epoch_ms: u64,
        command: Command,
        team: Option<Team>,
        phase: &str,
    ) -> String {
        use Command::*;
        if matches!(
            command,
            FirstHalf | SecondHalf | FirstHalfOvertime | SecondHalfOvertime
        ) {
            self.part_started_ms = Some(epoch_ms);
            self.running_ms = 0;
            self.play_since_ms = None;
        }
        match command {
            Start => {
                self.play_since_ms.get_or_insert(epoch_ms);
            }
            Stop | HalfTime | EndGame | GameOver | Reset | Park => {
                if let Some(t) = self.play_since_ms.take() {
                    self.running_ms += epoch_ms.saturating_sub(t);
                }
            }
            _ => {}
        }
        let clock_ms = self
            .part_started_ms
            .map_or(0, |t| epoch_ms.saturating_sub(t));
        let running_ms =
            self.running_ms + self.play_since_ms.map_or(0, |t| epoch_ms.saturating_sub(t));
        let code = code_of(command, team).unwrap_or(DUMMY_CODE);
        format!(
            "{epoch_ms},{}({}),{phase},{code},{}\n",
            mm_ss(clock_ms),
            mm_ss(running_ms),
            description(command, team)
        )
    }
}

fn mm_ss(ms: u64) -> String {
    let s = ms / 1000;
    format!("{:02}:{:02}", s / 60, s % 60)
}

/// What the official log says beside the code: `CYAN Kickoff`, `START`, `2nd half`, …
fn description(command: Command, team: Option<Team>) -> String {
    use Command::*;
    let what = match command {
        Start => return "START".into(),
        Stop => return "STOP".into(),
        FirstHalf => return "1st half".into(),
        SecondHalf => return "2nd half".into(),
        FirstHalfOvertime => return "Overtime 1st half".into(),
        SecondHalfOvertime => return "Overtime 2nd half".into(),
        HalfTime => return "Halftime".into(),
        EndGame => return "End Game".into(),
        GameOver => return "Game Over".into(),
        Reset => return "Reset Game".into(),
        Park => return "Park".into(),
        DropBall => return "Dropped Ball".into(),
        Welcome => return "Welcome".into(),
        Kickoff => "Kickoff",
        Freekick => "Freekick",
        Goalkick => "Goalkick",
        Throwin => "Throw In",
        Corner => "Corner",
        Penalty => "Penalty Kick",
        Goal => "Goal+",
        Subgoal => "Goal-",
        YellowCard => "Yellow Card",
        RedCard => "Red Card",
        DoubleYellow => "Double Yellow",
        Repair => "Repair Out",
        RepairEnd => "Repair In",
        Substitution | IsAlive => return command.wire(),
    };
    match team {
        Some(Team::A) => format!("CYAN {what}"),
        Some(Team::B) => format!("MAGENTA {what}"),
        None => what.to_string(),
    }
}

/// One frame of a worldstate log (without the separator): the message `worldstate` as the team
/// sent it, stamped with the RefBox's clock.
pub fn worldstate_frame(
    team_name: &str,
    epoch_ms: u64,
    gametime_ms: u64,
    worldstate: &serde_json::Value,
) -> String {
    serde_json::json!({
        "teamName": team_name,
        "timestamp": epoch_ms,
        "gametimeMs": gametime_ms,
        "worldstate": worldstate,
    })
    .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msl_log::{EventLog, GameFlow};

    #[test]
    fn what_is_written_reads_back_as_the_commands_and_the_clocks() {
        let mut w = EventLogWriter::default();
        let t0 = 1_767_268_800_000;
        let sent = [
            (0, Command::Kickoff, Some(Team::A), "Pre-Game"),
            (500, Command::FirstHalf, None, "1st Half - STOP"),
            (1_000, Command::Start, None, "1st Half"),
            (71_000, Command::Stop, None, "1st Half - STOP"),
            (72_000, Command::Goal, Some(Team::B), "1st Half - STOP"),
            (73_000, Command::IsAlive, Some(Team::A), "1st Half - STOP"),
        ];
        let text: String = sent
            .iter()
            .map(|(dt, c, team, phase)| w.line(t0 + dt, *c, *team, phase))
            .collect();
        assert!(
            text.contains(",01:10(01:10),1st Half - STOP,S,STOP\n"),
            "{text}"
        );
        let log = EventLog::parse(text.as_bytes()).unwrap();
        let back: Vec<_> = log.events.iter().map(|e| (e.command, e.team)).collect();
        assert_eq!(
            back[..5],
            sent[..5]
                .iter()
                .map(|s| (Some(s.1), s.2))
                .collect::<Vec<_>>()[..]
        );
        assert_eq!(
            log.events[5].code, '*',
            "IS_ALIVE has no code: the placeholder"
        );
        assert_eq!(log.events[4].description, "MAGENTA Goal+");
        let flow = GameFlow::of(&log);
        assert_eq!(flow.goals, [0, 1]);
        assert!((flow.in_play_s - 70.0).abs() < 1e-9);
    }

    #[test]
    fn every_command_to_its_teams_has_a_code_that_decodes_to_it() {
        for c in Command::ALL {
            let teams: &[Option<Team>] = if c.is_team_specific() {
                &[Some(Team::A), Some(Team::B)]
            } else {
                &[None]
            };
            for t in teams {
                let Some(code) = code_of(c, *t) else {
                    assert!(
                        matches!(c, Command::Substitution | Command::IsAlive),
                        "{c:?}"
                    );
                    continue;
                };
                assert_eq!(
                    super::super::events::decode(code),
                    (Some(c), *t),
                    "{c:?} {t:?}"
                );
            }
        }
    }
}
