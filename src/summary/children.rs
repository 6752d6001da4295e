//! The last lines of a match's processes: the sim server, a robot daemon, the RefBox emulator, a
//! base station, the live view and the recorder.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::brain::RefereeMode;
use crate::bus::BusReport;
use crate::lab::{Decision, TeamBallFigures};
use crate::record::McapStats;
use crate::refbox::Phase;
use crate::rt::LoopStats;
use crate::strategy::{Rejoin, RoleAgreement};

use super::PerTeam;

/// `dynpush sim` (real time), when it stops.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SimSummary {
    pub scenario: String,
    pub sim_time_s: f64,
    /// Goals the world saw (the referee's count is the score).
    pub goals: u32,
    /// The push play (a drill): attempts, successes, each attempt's outcome and timing.
    pub push_attempts: u32,
    pub push_successes: u32,
    pub outcomes: Vec<String>,
    pub decisions: Vec<Decision>,
    /// When the first robot moved (the referee's START), sim seconds.
    pub play_started_s: Option<f64>,
    pub world_loop: LoopStats,
    /// Ground-truth snapshots published on `dynpush/sim/world`.
    pub world_published: u64,
    /// Commands and placements refused (malformed, wrong team, unknown robot).
    pub rejected: u64,
    /// Per robot, how often its command watchdog halted it (silent for 100 ms).
    pub halts: Vec<u32>,
    pub ball_placements: u64,
    /// Kicks, passes and possession by team, from the world.
    pub ball: PerTeam<TeamBallFigures>,
}

/// One robot as the sim server's status shows it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SimRobotView {
    pub name: String,
    pub halted: bool,
    pub halts: u32,
    pub silence_ms: Option<f64>,
    pub commands: u64,
}

/// What a robot daemon's final status says of its brain.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, schemars::JsonSchema)]
pub struct RobotFinalBrain {
    pub push_declines: u32,
    pub aborts: u32,
    pub phase: String,
    /// Its hardware's silences (the sim gone, a driver stopped) and its safe state at the end.
    #[serde(default)]
    pub sensors: crate::brain::SensorWatchStats,
}

/// The part of a robot daemon's final status (`dynpush robot`, its last line) a match keeps.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, schemars::JsonSchema)]
pub struct RobotFinal {
    pub role: String,
    /// Share of the run in each role.
    pub roles: BTreeMap<String, f64>,
    pub brain: RobotFinalBrain,
    pub motion: LoopStats,
    pub bus: BusReport,
    pub referee_mode: Option<RefereeMode>,
    pub last_abort: Option<String>,
    #[serde(default)]
    pub team_key: Option<String>,
}

/// `dynpush refbox`, when it stops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RefboxSummary {
    /// Goals of A and B.
    pub score: [u32; 2],
    /// The game state machine's phase.
    pub phase: Phase,
    /// Refused connections, frames and commands, by kind.
    pub rejected: BTreeMap<String, u64>,
    /// Every command sent, as `KICKOFF A` (for one team) or `START` (for both).
    pub commands: Vec<String>,
}

/// `dynpush basestation`, when it stops: whether the team agreed on its ball player.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BaseStationSummary {
    pub basestation: String,
    pub roles: RoleAgreement,
    /// Robots heard again after a restart or a silence, and how soon the team agreed.
    #[serde(default)]
    pub rejoins: Vec<Rejoin>,
}

/// The live view's stream, all pages together.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StreamFigures {
    pub frames_per_s: f64,
    pub frames_sent: u64,
    pub bytes_per_frame: f64,
    pub bytes_per_s: f64,
    pub elapsed_s: f64,
}

/// `dynpush view` (or a replay's view), when it stops.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ViewSummary {
    pub url: String,
    pub stream: StreamFigures,
    /// Pages that connected, and the reports they sent of what they drew.
    pub clients: u64,
    pub page_reports: u64,
    pub last_page_report: serde_json::Value,
    /// Bus messages the view took, and those it could not read.
    pub messages: u64,
    pub rejected: u64,
}

/// `dynpush record`, when it has written its file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RecordingSummary {
    pub file: String,
    #[serde(flatten)]
    pub mcap: McapStats,
    /// Payloads not written, by reason.
    pub rejected: BTreeMap<String, u64>,
    /// Messages that never reached the recorder, by key (gaps in the senders' sequence numbers).
    pub missed: BTreeMap<String, u64>,
    /// Messages the recorder's own queue could not take.
    pub dropped: u64,
}

/// `dynpush router` (zenoh with access control), when it stops: what its access-control list
/// refused, as the router's own transport statistics count it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RouterSummary {
    /// Messages the router dropped on their way in, by zenoh's message kind (`put`, `declare`
    /// for subscriptions, queryables and liveliness tokens, `reply`, `query`).
    pub denied: BTreeMap<String, u64>,
    /// Messages of every kind the router took in.
    pub received: u64,
}
