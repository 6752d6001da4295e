//! The summaries the processes of a match print as their last line, and the match's own
//! (`dynpush match --json`), as typed structs: the children write them, `dynpush match` reads
//! them back into the same types, and `dynpush schema` prints their JSON schemas.

mod children;
mod match_summary;
mod resources;

pub use children::{
    BaseStationSummary, RecordingSummary, RefboxSummary, RobotFinal, RobotFinalBrain,
    RouterSummary, SimRobotView, SimSummary, StreamFigures, ViewSummary,
};
pub use match_summary::{
    ChildExit, ChildRestart, MachineInfo, MatchFormat, MatchSummary, PerTeam, RefereeSummary,
    RobotSummary, SimLoopSummary,
};
pub use resources::{cpu_by_kind, group_total, ChildResources, ResourceSample, ThreadCpu};

/// The JSON schema of `T`, pretty-printed.
pub fn schema_of<T: schemars::JsonSchema>() -> String {
    serde_json::to_string_pretty(&schemars::schema_for!(T)).unwrap_or_default()
}

/// The last line of `lines` that reads as a `T` (a child's summary is its last JSON line).
pub fn last_of<T: serde::de::DeserializeOwned>(lines: &[String]) -> Option<T> {
    lines
        .iter()
        .rev()
        .find_map(|l| serde_json::from_str(l).ok())
}
