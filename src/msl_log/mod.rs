//! The official MSL RefBox's game logs, read tolerantly: the event log `YYYYMMDD_HHMMSS.msl`
//! (`events`) and each team's worldstate log `….A.msl` / `….B.msl` (`worldstates`), as the
//! RefBox writes them for every game (docs/src/guide/refbox-logs.md). Real logs are untidy;
//! every oddity met is counted by kind (`Oddities`) and nothing in them makes the reader panic.
//! Pure: text in, values out; the files are opened by the binary.

mod events;
mod from_game;
mod game_stats;
mod motion;
mod oddities;
mod play_time;
mod view_feed;
mod worldstates;
mod writer;

pub use events::{Event, EventLog, LogError};
pub use from_game::{event_log_of, ws_log_of};
pub use game_stats::{GameStats, TeamStats};
pub use motion::{Histogram, MotionCounter, Spread, TeamMotion};
pub use oddities::Oddities;
pub use play_time::{GameFlow, Restart};
pub use view_feed::{view_feed, ViewMessage};
pub use worldstates::{WsFrame, WsLog, WsRobotPose};
pub use writer::{worldstate_frame, EventLogWriter};
