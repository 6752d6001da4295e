//! Many trials across all cores. Each trial's seed comes from the run's seed and the trial's
//! index only, and results are summed in index order, so a seed gives the same report on one
//! thread or many.

use std::collections::BTreeMap;
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use serde::Serialize;

use super::outcome::{FailureClass, Outcome};
use super::trial::{run_trial, trial_seed, TrialResult};
use super::wilson::wilson95;
use super::worldmodel_error::{WorldmodelError, WorldmodelSummary};
use crate::scenario::ScenarioFile;
use crate::sim::RunOptions;

#[derive(Debug, Clone)]
pub struct EvalOptions {
    pub trials: u64,
    pub seed: u64,
    pub run: RunOptions,
    pub threads: usize,
    /// Keep paths of this many first trials (for `--plot`).
    pub record: u64,
    /// Draw a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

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

pub fn evaluate(file: &ScenarioFile, o: &EvalOptions) -> EvalReport {
    let started = Instant::now();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let results: Mutex<Vec<TrialResult>> = Mutex::new(Vec::with_capacity(o.trials as usize));
    let threads = o.threads.max(1).min(o.trials.max(1) as usize);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed) as u64;
                if i >= o.trials {
                    break;
                }
                let r = run_trial(file, i, trial_seed(o.seed, i), &o.run, i < o.record);
                results
                    .lock()
                    .expect("no worker panics holding the lock")
                    .push(r);
                done.fetch_add(1, Ordering::Relaxed);
            });
        }
        if o.progress && std::io::stderr().is_terminal() {
            let mut err = std::io::stderr();
            loop {
                let d = done.load(Ordering::Relaxed) as u64;
                let width = 40;
                let filled = (d * width / o.trials.max(1)) as usize;
                let _ = write!(
                    err,
                    "\r[{}{}] {d}/{} trials",
                    "#".repeat(filled),
                    "-".repeat(width as usize - filled),
                    o.trials
                );
                let _ = err.flush();
                if d >= o.trials {
                    let _ = writeln!(err);
                    break;
                }
                std::thread::sleep(Duration::from_millis(100));
            }
        }
    });
    let mut results = results.into_inner().expect("workers finished");
    results.sort_by_key(|r| r.index);
    let wall = started.elapsed().as_secs_f64();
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
    let attempted = o.trials - declined;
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
        scenario: file.name.clone(),
        planner: o.run.planner.name(),
        seed: o.seed,
        loss: o.run.faults.loss,
        delay_ms: o.run.faults.delay_us as f64 / 1000.0,
        trials: o.trials,
        successes,
        success_rate: if o.trials > 0 {
            successes as f64 / o.trials as f64
        } else {
            0.0
        },
        wilson95: wilson95(successes, o.trials),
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
        trials_per_s: o.trials as f64 / wall.max(1e-9),
        realtime_factor: sim_time_s / wall.max(1e-9),
        threads,
        failed_trials,
        worldmodel: worldmodel.summary(),
        results,
    }
}
