//! The report of many headless games of one pairing (`dynpush eval --match`): goals for and
//! against, the goal difference with its 95 % interval, and the team figures summed, by setup
//! (odd games swap the setups between the teams). Deterministic per seed: game k's seed comes
//! from the run's seed and k alone, and games are summed in index order.

use serde::Serialize;

use super::game::GameReport;
use super::game_tally::TeamFigures;
use super::push_reaction::ReactionSummary;
use super::report::Timing;
use super::run_spec::RunSpec;
use super::runner::swapped;
use crate::config::TeamSetup;

/// The summed figures of one side over every game.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct SideSummary {
    pub setup: String,
    pub goals: u32,
    pub goals_per_match: f64,
    pub shots: u32,
    pub passes_tried: u32,
    pub passes_completed: u32,
    pub pushes_tried: u32,
    pub pushes_scored: u32,
    pub pushes_declined: u32,
    /// What became of the pushes tried, by fate (`push_fate.rs`).
    pub push_fates: std::collections::BTreeMap<String, u32>,
    pub possession_share: f64,
    pub set_pieces: u32,
    pub role_conflicts: u32,
    pub role_conflicts_per_min: f64,
    pub conflict_share: f64,
    /// The other side's keeper and nearest defender answering this side's pushes made.
    pub keeper_reaction: Box<ReactionSummary>,
    pub defender_reaction: Box<ReactionSummary>,
}

#[derive(Debug, Clone, Serialize)]
pub struct MatchEvalReport {
    pub scenario: String,
    pub matches: u64,
    pub half_s: f64,
    pub seed: u64,
    pub loss: f64,
    pub a: SideSummary,
    pub b: SideSummary,
    pub wins_a: u32,
    pub draws: u32,
    pub wins_b: u32,
    /// The first setup's goals minus the second's, mean over games, and its 95 % interval
    /// (normal approximation). `a`, `b`, `wins_a`, `wins_b` are by setup too (odd games swap
    /// the setups between the teams, `swapped`).
    pub goal_difference: f64,
    pub goal_difference_ci95: [f64; 2],
    /// Games that did not reach END_GAME.
    pub stuck: u32,
    pub stuck_drop_balls: u32,
    pub restarts_late: u32,
    pub restarts_forced: u32,
    pub dribble_fouls: u32,
    pub rejected: u32,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub threads: usize,
    /// Simulated seconds per wall second per thread.
    pub realtime_per_core: f64,
    pub games: Vec<GameReport>,
}

/// The team (0: A, 1: B) that setup `s` (0: the first, 1: the second) played as in game `game`.
fn team_of(game: usize, s: usize) -> usize {
    s ^ usize::from(swapped(game as u64))
}

/// The first setup's goals minus the second's in game `i`.
fn setup_difference(i: usize, g: &GameReport) -> i64 {
    i64::from(g.score[team_of(i, 0)]) - i64::from(g.score[team_of(i, 1)])
}

fn side(setup: String, games: &[GameReport], s: usize) -> SideSummary {
    let mut f = TeamFigures::default();
    let mut running = 0.0;
    let mut poss = 0.0;
    let mut goals = 0;
    for (i, g) in games.iter().enumerate() {
        let k = team_of(i, s);
        f.add(&g.figures[k]);
        poss += g.figures[k].possession_share;
        running += g.running_s;
        goals += g.score[k];
    }
    let n = games.len().max(1) as f64;
    SideSummary {
        setup,
        goals,
        goals_per_match: f64::from(goals) / n,
        shots: f.shots,
        passes_tried: f.passes_tried,
        passes_completed: f.passes_completed,
        pushes_tried: f.pushes_tried,
        pushes_scored: f.pushes_scored,
        pushes_declined: f.pushes_declined,
        push_fates: f.push_fates.clone(),
        possession_share: poss / n,
        set_pieces: f.set_pieces,
        role_conflicts: f.role_conflicts,
        role_conflicts_per_min: f64::from(f.role_conflicts) / (running / 60.0).max(1e-9),
        conflict_share: f.conflict_s / running.max(1e-9),
        keeper_reaction: Box::new(ReactionSummary::of(
            f.push_touches
                .iter()
                .filter_map(|t| t.keeper_reaction.as_ref()),
        )),
        defender_reaction: Box::new(ReactionSummary::of(
            f.push_touches
                .iter()
                .filter_map(|t| t.defender_reaction.as_ref()),
        )),
    }
}

/// The report of a match run from its games (index and report, any order).
pub(super) fn match_report(
    spec: &RunSpec,
    (matches, half_s, _): (u64, f64, [TeamSetup; 2]),
    mut games: Vec<(u64, GameReport)>,
    timing: Timing,
) -> MatchEvalReport {
    games.sort_by_key(|(i, _)| *i);
    let games: Vec<GameReport> = games.into_iter().map(|(_, g)| g).collect();
    let n = games.len().max(1) as f64;
    let diffs: Vec<f64> = games
        .iter()
        .enumerate()
        .map(|(i, g)| setup_difference(i, g) as f64)
        .collect();
    let mean = diffs.iter().sum::<f64>() / n;
    let var = if games.len() > 1 {
        diffs.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    let half = 1.96 * (var / n).sqrt();
    let wall = timing.wall_s;
    let sim: f64 = games.iter().map(|g| g.sim_time_s).sum();
    MatchEvalReport {
        scenario: spec.scenario_name(),
        matches,
        half_s,
        seed: spec.seed,
        loss: spec.loss,
        a: side(spec.setup_label(0), &games, 0),
        b: side(spec.setup_label(1), &games, 1),
        wins_a: diffs.iter().filter(|d| **d > 0.0).count() as u32,
        draws: diffs.iter().filter(|d| **d == 0.0).count() as u32,
        wins_b: diffs.iter().filter(|d| **d < 0.0).count() as u32,
        goal_difference: mean,
        goal_difference_ci95: [mean - half, mean + half],
        stuck: games.iter().filter(|g| !g.ended).count() as u32,
        stuck_drop_balls: games.iter().map(|g| g.referee.stuck_drop_balls).sum(),
        restarts_late: games.iter().map(|g| g.referee.restarts_late).sum(),
        restarts_forced: games.iter().map(|g| g.referee.restarts_forced).sum(),
        dribble_fouls: games.iter().map(|g| g.referee.dribble_fouls).sum(),
        rejected: games.iter().map(|g| g.rejected).sum(),
        sim_time_s: sim,
        wall_time_s: wall,
        threads: timing.threads,
        realtime_per_core: sim / (wall * timing.threads as f64).max(1e-9),
        games,
    }
}
