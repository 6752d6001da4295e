//! The referee: the MSL game state machine as a pure `apply(state, change) -> (state, commands)`
//! (DESIGN §1, like the SSL game controller), the official team table, and timed command scripts.
//! The TCP server around it is `dynpush refbox` in the binary.

mod autoref;
mod game;
mod script;
mod teams;

pub use autoref::{AutoRef, SET_PIECE_S};
pub use game::{apply, Change, GameState, Out, Part, Phase, Rejected, REPAIR_PENALTY_MS};
pub use script::{parse_script, ScriptError, ScriptLine};
pub use teams::{TeamEntry, TeamTable, TeamTableError, OFFICIAL_TEAMS};
