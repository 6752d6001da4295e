//! Runs a lab run's trials or games (all of them, or a shard's) on every core. Each one's seed
//! comes from the run's seed and its index alone, so which thread or machine runs it changes
//! nothing; finished records are handed back on the calling thread in the order they end.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

use super::game::{play_game, GameOptions};
use super::part::Record;
use super::run_spec::{RunKind, RunSpec};
use super::trial::{run_trial, trial_seed};
use crate::profile::Profile;
use crate::scenario::ScenarioFile;
use crate::sim::RunOptions;
use dynpush_proto::Team;

/// The first trials of a drill keep their paths, for the plot.
pub const PLOT_TRIALS: u64 = 20;

/// Game `i` with odd `i` swaps the two setups between team A and team B. Team A kicks off the
/// first half and attacks +y first; with one setup always A, dynpush against itself came out
/// 8–1 over 40 games (+0.175 a game, interval +0.06 … +0.29): a side's edge, which every
/// pairing then credited to its first setup. Summed over the team each setup played as, the
/// edge cancels.
pub fn swapped(game: u64) -> bool {
    game % 2 == 1
}

/// One trial or game of the run.
pub fn run_one(spec: &RunSpec, file: &ScenarioFile, i: u64, plot: bool) -> Record {
    match spec.kind {
        RunKind::Drill { planner, .. } => {
            let opts = RunOptions {
                planner,
                faults: spec.faults(),
                teams: None,
                hardware: spec.hardware.clone(),
            };
            let file = with_profiles(file, spec.profiles);
            Record::Trial(run_trial(
                &file,
                i,
                trial_seed(spec.seed, i),
                &opts,
                plot && i < PLOT_TRIALS,
            ))
        }
        RunKind::Match { half_s, teams, .. } => {
            let mut scn = file.resolve(trial_seed(spec.seed, i));
            for (k, p) in spec.profiles.iter().enumerate() {
                if let Some(p) = *p {
                    // The k-th setup plays as team B when exactly one of (k is the second,
                    // the game swaps) holds: its profile goes with it.
                    let team = if (k == 1) != swapped(i) {
                        Team::B
                    } else {
                        Team::A
                    };
                    scn.set_profile(team, p)
                        .expect("checked over the scenario's params when the run was set up");
                }
            }
            let mut game = GameOptions {
                half_s,
                teams,
                faults: spec.faults(),
            };
            if swapped(i) {
                game.teams.swap(0, 1);
            }
            Record::Game {
                index: i,
                report: play_game(&scn, &game),
            }
        }
    }
}

/// A drill's scenario with the run's profiles laid over its own (team A's, team B's).
fn with_profiles(
    file: &ScenarioFile,
    profiles: [Option<Profile>; 2],
) -> std::borrow::Cow<'_, ScenarioFile> {
    if profiles.iter().all(Option::is_none) {
        return std::borrow::Cow::Borrowed(file);
    }
    let mut f = file.clone();
    for (k, p) in profiles.into_iter().enumerate() {
        if p.is_some() {
            f.profiles[k] = p;
        }
    }
    std::borrow::Cow::Owned(f)
}

/// Runs `indices` on `threads` threads, calling `done` with each record as it ends.
pub fn run_indices(
    spec: &RunSpec,
    file: &ScenarioFile,
    indices: &[u64],
    threads: usize,
    plot: bool,
    mut done: impl FnMut(Record),
) {
    let next = AtomicUsize::new(0);
    let threads = threads.max(1).min(indices.len().max(1));
    let (tx, rx) = mpsc::channel::<Record>();
    std::thread::scope(|s| {
        for _ in 0..threads {
            let tx = tx.clone();
            let next = &next;
            s.spawn(move || loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&i) = indices.get(k) else { break };
                if tx.send(run_one(spec, file, i, plot)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for r in rx {
            done(r);
        }
    });
}
