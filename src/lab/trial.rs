//! One trial: a scenario drawn from a seed, run in lockstep until the outcome is decided.

use serde::Serialize;

use super::outcome::{Outcome, OutcomeTracker};
use super::push_roles;
use super::worldmodel_error::WorldmodelError;
use crate::clock::micros_to_s;
use crate::geom::Vec2;
use crate::mu::MuGrid;
use crate::scenario::ScenarioFile;
use crate::sim::{Lockstep, RunOptions};
use crate::world::{EventKind, DT_US};

/// Paths and impacts of a trial, for plots.
#[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct TrialRecord {
    pub ball: Vec<Vec2>,
    pub robots: Vec<(String, Vec<Vec2>)>,
    pub obstacles: Vec<(Vec2, f64)>,
    pub impacts: Vec<Vec2>,
    /// The passer's mu-field at its first search.
    pub mu: Option<MuGrid>,
    pub intercept: Option<Vec2>,
}

/// One trial's result: what a lab run sums, and what a shard's part file keeps of each trial.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct TrialResult {
    pub index: u64,
    pub seed: u64,
    pub outcome: Outcome,
    pub sim_time_s: f64,
    /// Paths and impacts, for the plot of the first trials.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub record: Option<TrialRecord>,
    /// The robots' pictures against the truth, sampled every `SAMPLE_EVERY` steps.
    pub worldmodel: WorldmodelError,
    /// Wall-clock seconds it took (measured, never decided on).
    #[serde(default)]
    pub wall_s: f64,
}

/// The seed of trial `index` of a run seeded `seed`: independent of how trials are spread over
/// threads, so a run is identical on any number of cores (splitmix64 of both).
pub fn trial_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed
        ^ index
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x6A09_E667_F3BC_C909);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Samples of paths are kept every this many steps.
const RECORD_EVERY: u64 = 20;
/// The worldmodel is judged every this many steps (10 ms: several vision frames apart).
const SAMPLE_EVERY: u64 = 10;

/// Watches a trial step by step (`trial_mcap` writes one to a recording).
pub trait TrialObserver {
    fn start(&mut self, _scn: &crate::scenario::Scenario, _ls: &mut Lockstep) {}
    fn step(&mut self, _ls: &mut Lockstep, _k: u64) {}
}

struct Unobserved;
impl TrialObserver for Unobserved {}

pub fn run_trial(
    file: &ScenarioFile,
    index: u64,
    seed: u64,
    opts: &RunOptions,
    record: bool,
) -> TrialResult {
    run_trial_observed(file, index, seed, opts, record, &mut Unobserved)
}

/// `run_trial`, shown to `obs` after every step: the same steps, so the same outcome.
pub fn run_trial_observed(
    file: &ScenarioFile,
    index: u64,
    seed: u64,
    opts: &RunOptions,
    record: bool,
    obs: &mut dyn TrialObserver,
) -> TrialResult {
    let started = std::time::Instant::now();
    let scn = file.resolve(seed);
    let mut ls = Lockstep::with_options(&scn, opts);
    obs.start(&scn, &mut ls);
    let (pusher, passer, goal) = push_roles(&scn);
    let pusher = pusher.unwrap_or_default();
    let mut tracker = OutcomeTracker::new(pusher.clone(), passer, goal);
    let mut rec = record.then(|| TrialRecord {
        robots: scn
            .robots
            .iter()
            .map(|r| (format!("{}{}", r.team, r.id), Vec::new()))
            .collect(),
        obstacles: ls
            .side
            .world
            .obstacles
            .iter()
            .map(|o| (o.pos, o.radius_m))
            .collect(),
        ..TrialRecord::default()
    });
    let steps = (scn.duration_s * 1e6 / DT_US as f64).round() as u64;
    let mut worldmodel = WorldmodelError::default();
    for k in 0..steps {
        let events = ls.step();
        if let Some(r) = &mut rec {
            for e in events {
                if e.kind == EventKind::Contact && e.robot.as_deref() == Some(pusher.as_str()) {
                    r.impacts.push(Vec2::new(e.ball_pos[0], e.ball_pos[1]));
                }
            }
        }
        tracker.observe(events);
        if ls
            .brains
            .iter()
            .any(|b| b.passer().is_some_and(|p| p.declined))
        {
            tracker.passer_declined();
        }
        obs.step(&mut ls, k);
        if k % SAMPLE_EVERY == 0 {
            worldmodel.sample(&ls.side.world, &ls.brains);
        }
        if let Some(r) = &mut rec {
            if k % RECORD_EVERY == 0 {
                r.ball.push(ls.side.world.ball.pos);
                for (i, body) in ls.side.world.robots.iter().enumerate() {
                    r.robots[i].1.push(body.pose.pos);
                }
            }
            if r.mu.is_none() {
                if let Some((grid, _)) = ls
                    .brains
                    .iter()
                    .find_map(|b| b.passer())
                    .and_then(|p| p.last_search.as_ref())
                {
                    r.mu = Some(grid.clone());
                }
            }
            if r.intercept.is_none() {
                r.intercept = ls
                    .brains
                    .iter()
                    .find_map(|b| b.passer())
                    .and_then(|p| p.plan.as_ref())
                    .map(|p| p.intercept);
            }
        }
        if tracker.decided().is_some() {
            break;
        }
    }
    let outcome =
        tracker.finish(ls.side.world.ball.vel.norm() > 0.05 && ls.side.world.ball.in_play);
    TrialResult {
        index,
        seed,
        outcome,
        sim_time_s: micros_to_s(ls.now_us()),
        record: rec,
        worldmodel,
        wall_s: started.elapsed().as_secs_f64(),
    }
}
