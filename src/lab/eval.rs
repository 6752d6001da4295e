//! A drill run's report: its trials summed in index order. Each trial's seed comes from the
//! run's seed and the trial's index only, so a seed gives the same report on one thread or
//! many, on one machine or many.

use std::collections::BTreeMap;

use serde::Serialize;

use super::outcome::{FailureClass, Outcome};
use super::report::Timing;
use super::run_spec::RunSpec;
use super::trial::TrialResult;
use super::wilson::wilson95;
use super::worldmodel_error::{WorldmodelError, WorldmodelSummary};
use crate::config::Planner;

#[derive(Debug, Clone, Serialize)]
pub struct EvalReport {
    pub scenario: String,
    pub planner: &'static str,
    pub seed: u64,
    pub loss: f64,
    pub delay_ms: f64,
    pub trials: u64,
    pub successes: u64,
    pub success_rate: f64,
    pub wilson95: [f64; 2],
    /// Trials whose passer declined the push (no feasible depth pass): neither successes nor
    /// failures (issue 14).
    pub declined: u64,
    /// Trials where the push was tried (`trials - declined`) ...
    pub attempted: u64,
    /// ... and the share of those that scored, with its interval.
    pub success_of_attempted: f64,
    pub wilson95_attempted: [f64; 2],
    pub failures: BTreeMap<&'static str, u64>,
    /// Simulated seconds over all trials.
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub trials_per_s: f64,
    pub realtime_factor: f64,
    pub threads: usize,
    /// The first failed (or declined) trials: `dynpush sim --headless --scenario FILE --seed SEED` replays one.
    pub failed_trials: Vec<FailedTrial>,
    /// Each robot's own obstacles and ball against the team's merged ones, vs ground truth.
    pub worldmodel: WorldmodelSummary,
    #[serde(skip)]
    pub results: Vec<TrialResult>,
}

/// How many failed trials a report lists.
const LIST_FAILED: usize = 20;

#[derive(Debug, Clone, Serialize)]
pub struct FailedTrial {
    pub index: u64,
    pub seed: u64,
    pub failure: &'static str,
}

/// The report of a drill run from its trials' results (any order: they are summed in index
/// order, so the same trials give the same report however they were run).
pub(super) fn trial_report(
    spec: &RunSpec,
    (trials, planner): (u64, Planner),
    mut results: Vec<TrialResult>,
    timing: Timing,
) -> EvalReport {
    results.sort_by_key(|r| r.index);
    let wall = timing.wall_s;
    let mut failures = FailureClass::zero_counts();
    let mut successes = 0;
    let mut declined = 0;
    let mut sim_time_s = 0.0;
    let mut worldmodel = WorldmodelError::default();
    for r in &results {
        sim_time_s += r.sim_time_s;
        worldmodel.add(&r.worldmodel);
        match r.outcome {
            Outcome::Success => successes += 1,
            Outcome::Failure(c) => *failures.entry(c.name()).or_default() += 1,
            Outcome::Declined => declined += 1,
        }
    }
    let attempted = trials - declined;
    let failed_trials = results
        .iter()
        .filter(|r| r.outcome != Outcome::Success)
        .map(|r| FailedTrial {
            index: r.index,
            seed: r.seed,
            failure: r.outcome.name(),
        })
        .take(LIST_FAILED)
        .collect();
    EvalReport {
        scenario: spec.scenario_name(),
        planner: planner.name(),
        seed: spec.seed,
        loss: spec.loss,
        delay_ms: spec.delay_us as f64 / 1000.0,
        trials,
        successes,
        success_rate: if trials > 0 {
            successes as f64 / trials as f64
        } else {
            0.0
        },
        wilson95: wilson95(successes, trials),
        declined,
        attempted,
        success_of_attempted: if attempted > 0 {
            successes as f64 / attempted as f64
        } else {
            0.0
        },
        wilson95_attempted: wilson95(successes, attempted),
        failures,
        sim_time_s,
        wall_time_s: wall,
        trials_per_s: trials as f64 / wall.max(1e-9),
        realtime_factor: sim_time_s / wall.max(1e-9),
        threads: timing.threads,
        failed_trials,
        worldmodel: worldmodel.summary(),
        results,
    }
}
