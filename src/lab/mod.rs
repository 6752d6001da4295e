//! The lab (report chapter 4): many randomized trials of a push scenario, run in lockstep far
//! faster than real time, judged from the world's ground truth, summed up with Wilson intervals.

mod ball_tally;
mod eval;
mod game;
mod game_motion;
mod game_tally;
mod match_eval;
mod match_tally;
mod merge;
mod outcome;
mod part;
mod plot;
mod push_fate;
mod push_reaction;
mod report;
mod run_spec;
mod runner;
mod shard;
mod sweep;
mod trial;
mod trial_mcap;
mod wilson;
mod worldmodel_error;

pub use ball_tally::{BallTally, TeamBallFigures};
pub use eval::{EvalReport, FailedTrial};
pub use game::{flow, play_game, play_game_watched, GameOptions, GameReport, Sent};
pub use game_tally::{GameTally, RobotFigures, TeamFigures};
pub use match_eval::{MatchEvalReport, SideSummary};
pub use match_tally::{push_roles, Decision, MatchTally, TallyReport};
pub use merge::{gather, Gathered, MergeError, WholeRun};
pub use outcome::{FailureClass, Outcome, OutcomeTracker};
pub use part::{Part, PartError, PartHeader, PartWriter, Record, PART_FORMAT};
pub use plot::write_svg;
pub use push_fate::PushFate;
pub use push_reaction::{Reaction, ReactionSummary};
pub use report::{summarize, LabReport, Timing};
pub use run_spec::{CellSpec, RunKind, RunSpec};
pub use runner::{run_indices, run_one, swapped, PLOT_TRIALS};
pub use shard::{ranges, Shard};
pub use sweep::{
    axis_label, heat_map, sweep_report, Axis, CellSummary, PushFigures, Sweep, SweepReport,
};
pub use trial::{
    run_trial, run_trial_observed, trial_seed, TrialObserver, TrialRecord, TrialResult,
};
pub use trial_mcap::record_trial;
pub use wilson::wilson95;
pub use worldmodel_error::{ErrorSum, ErrorSummary, WorldmodelError, WorldmodelSummary};
