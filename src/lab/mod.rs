//! The lab (report chapter 4): many randomized trials of a push scenario, run in lockstep far
//! faster than real time, judged from the world's ground truth, summed up with Wilson intervals.

mod ball_tally;
mod eval;
mod game;
mod game_tally;
mod match_eval;
mod match_tally;
mod outcome;
mod plot;
mod push_fate;
mod trial;
mod trial_mcap;
mod wilson;
mod worldmodel_error;

pub use ball_tally::{BallTally, TeamBallFigures};
pub use eval::{evaluate, EvalOptions, EvalReport};
pub use game::{flow, play_game, play_game_watched, GameOptions, GameReport, Sent};
pub use game_tally::{GameTally, RobotFigures, TeamFigures};
pub use match_eval::{evaluate_matches, MatchEvalOptions, MatchEvalReport, SideSummary};
pub use match_tally::{push_roles, Decision, MatchTally, TallyReport};
pub use outcome::{FailureClass, Outcome, OutcomeTracker};
pub use plot::write_svg;
pub use push_fate::PushFate;
pub use trial::{
    run_trial, run_trial_observed, trial_seed, TrialObserver, TrialRecord, TrialResult,
};
pub use trial_mcap::record_trial;
pub use wilson::wilson95;
pub use worldmodel_error::{ErrorSum, ErrorSummary, WorldmodelError, WorldmodelSummary};
