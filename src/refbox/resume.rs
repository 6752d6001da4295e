//! What the RefBox emulator keeps on disk to be restarted mid-game (`refbox --state FILE`,
//! `--resume`): the game (its phase, part, score, pending cards), the automatic referee's own
//! progress with its game clock, and what it has sent and refused so far, so the match's summary
//! spans both lives. Written whole after every command and every second; read back with a clear
//! error for a file that is not one, or of another version.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::autoref::AutoRefState;
use super::game::GameState;

/// The file's format; another is refused rather than half read.
pub const REFEREE_STATE_VERSION: u32 = 1;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefereeState {
    pub version: u32,
    pub game: GameState,
    /// The automatic referee's progress and its game clock (s) at the last look.
    pub auto: Option<(AutoRefState, f64)>,
    /// Every command sent, as the summary lists them.
    pub sent: Vec<String>,
    pub rejected: BTreeMap<String, u64>,
}

impl RefereeState {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a referee state is plain data")
    }

    pub fn from_json(text: &str) -> Result<Self, String> {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("not a referee state: {e}"))?;
        match v.get("version").and_then(serde_json::Value::as_u64) {
            Some(n) if n == u64::from(REFEREE_STATE_VERSION) => {}
            Some(n) => {
                return Err(format!(
                    "a referee state of version {n}; this emulator reads {REFEREE_STATE_VERSION}"
                ))
            }
            None => return Err("not a referee state: no version".into()),
        }
        serde_json::from_value(v).map_err(|e| format!("a broken referee state: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use dynpush_proto::refbox::Command;
    use dynpush_proto::Team;

    use super::*;
    use crate::field::Field;
    use crate::geom::Vec2;
    use crate::refbox::{apply, AutoRef, Change, Phase, SET_PIECE_S};

    fn robots() -> Vec<(Team, Vec2)> {
        vec![
            (Team::A, Vec2::new(0.0, -3.0)),
            (Team::B, Vec2::new(0.0, 3.0)),
        ]
    }

    fn commands(ch: &[Change]) -> Vec<Command> {
        ch.iter()
            .map(|c| match c {
                Change::Command { command, .. } => *command,
                other => panic!("{other:?}"),
            })
            .collect()
    }

    /// A game played 30 s, then the referee restarted from its kept state.
    fn played_then_resumed() -> (AutoRef, GameState, f64) {
        let field = Field::MSL2014;
        let mut auto = AutoRef::for_game(field, 60.0);
        let mut game = GameState::default();
        let mut t = 0.0;
        while t < 30.0 {
            for c in auto.observe(t, Vec2::new(0.5, 0.5 + t * 0.01), &robots()) {
                game = apply(&game, &c).expect("the referee's own change").0;
            }
            t += 0.01;
        }
        assert_eq!(game.phase, Phase::Running);
        let kept = RefereeState {
            version: REFEREE_STATE_VERSION,
            game,
            auto: Some((auto.state(), t)),
            sent: vec!["KICKOFF A".into(), "START".into()],
            rejected: BTreeMap::new(),
        };
        let back = RefereeState::from_json(&kept.to_json()).expect("reads back");
        assert_eq!(back, kept);
        let mut again = AutoRef::for_game(field, 60.0);
        let (state, clock) = back.auto.expect("kept");
        again.resume(&state);
        (again, back.game, clock)
    }

    #[test]
    fn a_resumed_game_stops_drops_the_ball_and_plays_on_to_its_own_half_time() {
        let (mut auto, mut game, t0) = played_then_resumed();
        let first = auto.observe(t0, Vec2::new(0.5, 0.8), &robots());
        assert_eq!(commands(&first), [Command::Stop, Command::DropBall]);
        for c in &first {
            game = apply(&game, c).expect("allowed").0;
        }
        let mut t = t0;
        let mut seen = Vec::new();
        while t < 62.0 {
            t += 0.01;
            for c in auto.observe(t, Vec2::new(0.5, 0.8 + (t - t0) * 0.05), &robots()) {
                game = apply(&game, &c).expect("allowed").0;
                seen.push((t, c));
            }
        }
        // START after the set piece, then half time when the half's 60 s from the kick-off at
        // 1 s are up (the clock went on from 30 s, not from zero).
        let start = seen
            .iter()
            .find(|(_, c)| commands(std::slice::from_ref(c)) == [Command::Start]);
        assert!(start.is_some_and(|(ts, _)| *ts >= t0 + SET_PIECE_S));
        let half = seen
            .iter()
            .find(|(_, c)| commands(std::slice::from_ref(c)) == [Command::HalfTime])
            .expect("half time");
        assert!((half.0 - 61.0).abs() < 0.05, "half time at {}", half.0);
        assert_eq!(game.phase, Phase::HalfTime);
    }

    #[test]
    fn a_file_that_is_not_a_state_or_of_another_version_is_refused() {
        assert!(RefereeState::from_json("garbage")
            .unwrap_err()
            .contains("not a referee"));
        assert!(RefereeState::from_json("{}")
            .unwrap_err()
            .contains("no version"));
        let e = RefereeState::from_json(r#"{"version": 99}"#).unwrap_err();
        assert!(e.contains("version 99"), "{e}");
        let e = RefereeState::from_json(r#"{"version": 1, "game": 3}"#).unwrap_err();
        assert!(e.contains("broken"), "{e}");
    }
}
