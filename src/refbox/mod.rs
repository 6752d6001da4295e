//! The referee: the MSL game state machine as a pure `apply(state, change) -> (state, commands)`
//! (docs/src/architecture/overview.md, like the SSL game controller), the official team table, timed command scripts, who
//! is connected and how each is addressed, and a team's base station. The TCP servers and
//! clients around them are `dynpush refbox` and `dynpush basestation` in the binary.

mod autoref;
mod base_station;
mod connections;
mod game;
mod resume;
mod script;
mod teams;
mod world_view;

pub use autoref::{
    AutoRef, AutoRefState, AutoRefStats, Look, Whistle, DRIBBLE_MAX_M, RESTART_TAKE_S,
    SET_PIECE_MAX_S, SET_PIECE_S, STUCK_S,
};
pub use base_station::{repair_pick, sets_mode, worldstate, BaseStation};
pub use connections::{Connection, Connections, Refusal, MAX_CONNECTIONS};
pub use game::{apply, Change, GameState, Out, Part, Phase, Rejected, REPAIR_PENALTY_MS};
pub use resume::{RefereeState, REFEREE_STATE_VERSION};
pub use script::{parse_script, ScriptError, ScriptLine};
pub use teams::{TeamEntry, TeamTable, TeamTableError, OFFICIAL_TEAMS};
pub use world_view::REFEREE_LOOK_EVERY_STEPS;
