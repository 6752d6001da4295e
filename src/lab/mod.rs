//! The lab (report chapter 4): many randomized trials of a push scenario, run in lockstep far
//! faster than real time, judged from the world's ground truth, summed up with Wilson intervals.

mod eval;
mod match_tally;
mod outcome;
mod plot;
mod trial;
mod wilson;
mod worldmodel_error;

pub use eval::{evaluate, EvalOptions, EvalReport};
pub use match_tally::{push_roles, Decision, MatchTally, TallyReport};
pub use outcome::{FailureClass, Outcome, OutcomeTracker};
pub use plot::write_svg;
pub use trial::{run_trial, trial_seed, TrialRecord, TrialResult};
pub use wilson::wilson95;
pub use worldmodel_error::{ErrorSum, ErrorSummary, WorldmodelError, WorldmodelSummary};
