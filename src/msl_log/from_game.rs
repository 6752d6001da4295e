//! A simulated game as the official RefBox's logs of it: its referee commands as the event log
//! the RefBox would have written, the worldstates its base stations sent as their worldstate
//! logs. Written with the same writer the RefBox emulator uses and read back with the same
//! reader as a real game's, so `dynpush stats` of a recording or a lab report is the statistics
//! of a real game's logs, made the same way.

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;
use serde_json::Value;

use super::{worldstate_frame, EventLog, EventLogWriter, LogError, WsLog};
use crate::refbox::{apply, Change, GameState};

/// The event log of `commands` (ms on one clock, the command, its team), each line's phase the
/// one the referee's own game state has after the command. A command the game state refuses is
/// still logged, in the phase it found.
pub fn event_log_of(commands: &[(u64, Command, Option<Team>)]) -> Result<EventLog, LogError> {
    let mut state = GameState::default();
    let mut writer = EventLogWriter::default();
    let mut text = String::from("dynpush: the referee's commands of a simulated game\n");
    for &(t_ms, command, team) in commands {
        let change = match team {
            Some(t) => Change::team(command, t),
            None => Change::cmd(command),
        };
        if let Ok((next, _)) = apply(&state, &change) {
            state = next;
        }
        text.push_str(&writer.line(t_ms, command, team, &state.log_phase()));
    }
    EventLog::parse(text.as_bytes())
}

/// The worldstate log of `frames` (ms, the MSLWMD message a base station sent).
pub fn ws_log_of(team_name: &str, frames: &[(u64, &Value)]) -> Result<WsLog, LogError> {
    let body: Vec<String> = frames
        .iter()
        .map(|(t, ws)| worldstate_frame(team_name, *t, 0, ws))
        .collect();
    WsLog::parse(format!("[{}]", body.join(",\n")).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msl_log::GameFlow;

    const T0: u64 = 1_700_000_000_000;

    #[test]
    fn a_simulated_game_s_commands_give_its_flow() {
        use Command::*;
        let cmds = [
            (T0, FirstHalf, None),
            (T0, Kickoff, Some(Team::A)),
            (T0 + 2_000, Start, None),
            (T0 + 32_000, Stop, None),
            (T0 + 32_000, Goal, Some(Team::B)),
            (T0 + 34_000, Kickoff, Some(Team::A)),
            (T0 + 36_000, Start, None),
            (T0 + 66_000, HalfTime, None),
            (T0 + 70_000, EndGame, None),
        ];
        let log = event_log_of(&cmds).unwrap();
        assert_eq!(log.events.len(), cmds.len());
        assert_eq!(log.events[2].phase, "1st Half");
        let flow = GameFlow::of(&log);
        assert!((flow.in_play_s - 60.0).abs() < 1e-9, "{flow:?}");
        assert_eq!(flow.goals, [0, 1]);
        assert_eq!(flow.restarts["kickoff"], [2, 0]);
    }

    #[test]
    fn a_base_station_s_worldstates_read_as_its_log() {
        let ws = serde_json::json!({"type": "worldstate", "robots": [
            {"id": 1, "pose": [1.0, 2.0, 0.0], "velocity": [0.5, 0.0, 0.0]}],
            "balls": [], "obstacles": []});
        let log = ws_log_of("dynpush A", &[(T0, &ws), (T0 + 100, &ws)]).unwrap();
        assert_eq!(log.team_name, "dynpush A");
        assert_eq!(log.frames.len(), 2);
        assert_eq!(log.frames[1].t_ms, T0 + 100);
        assert_eq!(log.frames[0].robots[0].vel, Some([0.5, 0.0]));
    }
}
