//! A lab run's report, from its records however they were run: all at once, in shards on many
//! machines and merged, or resumed after a kill. The same records give the same report, to the
//! byte, apart from the timing fields (`wall_time_s`, the rates, `threads`).

use serde::Serialize;

use super::eval::{trial_report, EvalReport};
use super::match_eval::{match_report, MatchEvalReport};
use super::part::Record;
use super::run_spec::{RunKind, RunSpec};

/// How long the records took, on how many threads: the report's only fields that depend on how
/// the run was run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub wall_s: f64,
    pub threads: usize,
}

#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum LabReport {
    Drill(EvalReport),
    Match(MatchEvalReport),
}

/// The report of `spec`'s run from `records` (trials for a drill run, games for a match run;
/// records of the other kind are not counted).
pub fn summarize(spec: &RunSpec, records: Vec<Record>, timing: Timing) -> LabReport {
    match spec.kind {
        RunKind::Drill { trials, planner } => {
            let results = records
                .into_iter()
                .filter_map(|r| match r {
                    Record::Trial(t) => Some(t),
                    Record::Game { .. } => None,
                })
                .collect();
            LabReport::Drill(trial_report(spec, (trials, planner), results, timing))
        }
        RunKind::Match {
            matches,
            half_s,
            teams,
        } => {
            let games = records
                .into_iter()
                .filter_map(|r| match r {
                    Record::Game { index, report } => Some((index, report)),
                    Record::Trial(_) => None,
                })
                .collect();
            LabReport::Match(match_report(spec, (matches, half_s, teams), games, timing))
        }
    }
}

impl LabReport {
    /// The report for a person; `source` is the scenario's path, for the replay hint.
    pub fn text(&self, source: &str) -> String {
        match self {
            LabReport::Drill(r) => drill_text(r, source),
            LabReport::Match(r) => match_text(r),
        }
    }
}

fn drill_text(r: &EvalReport, source: &str) -> String {
    let mut out = vec![format!(
        "{} with {}: {}/{} = {:.1} % (95 % Wilson {:.1}–{:.1} %)",
        r.scenario,
        r.planner,
        r.successes,
        r.trials,
        100.0 * r.success_rate,
        100.0 * r.wilson95[0],
        100.0 * r.wilson95[1]
    )];
    if r.declined > 0 {
        out.push(format!(
            "declined {} (no feasible depth pass); of the {} tried: {:.1} % (95 % Wilson {:.1}–{:.1} %)",
            r.declined,
            r.attempted,
            100.0 * r.success_of_attempted,
            100.0 * r.wilson95_attempted[0],
            100.0 * r.wilson95_attempted[1]
        ));
    }
    let fails: Vec<String> = r
        .failures
        .iter()
        .filter(|(_, n)| **n > 0)
        .map(|(k, n)| format!("{k} {n}"))
        .collect();
    if !fails.is_empty() {
        out.push(format!("failures: {}", fails.join(", ")));
        if let Some(f) = r.failed_trials.first() {
            out.push(format!(
                "replay the first ({}): dynpush sim --headless --scenario {source} --planner {} --seed {}",
                f.failure, r.planner, f.seed
            ));
        }
    }
    let w = &r.worldmodel;
    out.push(format!(
        "worldmodel vs truth (RMS, recall): obstacles own {:.3} m {:.1} %, merged {:.3} m {:.1} % \
         (where own knows them: {:.3} vs {:.3} m); ball own {:.3} m, merged {:.3} m",
        w.own_obstacles.rms_m,
        100.0 * w.own_obstacles.recall,
        w.merged_obstacles.rms_m,
        100.0 * w.merged_obstacles.recall,
        w.own_paired.rms_m,
        w.merged_paired.rms_m,
        w.own_ball.rms_m,
        w.merged_ball.rms_m
    ));
    out.push(format!(
        "{:.1} trials/s, {:.0}× real time on {} threads ({:.1} s wall)",
        r.trials_per_s, r.realtime_factor, r.threads, r.wall_time_s
    ));
    out.join("\n")
}

fn match_text(r: &MatchEvalReport) -> String {
    let mut out = vec![
        format!(
            "{} matches of 2 × {} s (sides swapped every other game), A {} vs B {}: goals {}–{} ({:.2}–{:.2} a match), wins {}/{}/{} (A/draw/B)",
            r.matches, r.half_s, r.a.setup, r.b.setup, r.a.goals, r.b.goals, r.a.goals_per_match,
            r.b.goals_per_match, r.wins_a, r.draws, r.wins_b
        ),
        format!(
            "goal difference A−B {:+.2} a match (95 % {:+.2} … {:+.2})",
            r.goal_difference, r.goal_difference_ci95[0], r.goal_difference_ci95[1]
        ),
    ];
    for (name, s) in [("A", &r.a), ("B", &r.b)] {
        out.push(format!(
            "{name} {}: shots {}, passes {}/{}, pushes {}/{} scored, possession {:.0} %, set pieces {}, role conflicts {:.2}/min ({:.1} % of play)",
            s.setup, s.shots, s.passes_completed, s.passes_tried, s.pushes_scored, s.pushes_tried,
            100.0 * s.possession_share, s.set_pieces, s.role_conflicts_per_min, 100.0 * s.conflict_share
        ));
        if !s.push_fates.is_empty() {
            let fates: Vec<String> = s
                .push_fates
                .iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect();
            out.push(format!("{name} pushes by fate: {}", fates.join(", ")));
        }
        for (who, x) in [
            ("keeper", &s.keeper_reaction),
            ("nearest defender", &s.defender_reaction),
        ] {
            if x.pushes == 0 {
                continue;
            }
            let secs = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2} s"));
            out.push(format!(
                "{name}'s pushes, the other {who}: target moved in {} of {} (p50 {}, p90 {}), in the path before the ball {}; ball there p50 {}",
                x.moved, x.pushes, secs(x.target_moved_p50_s), secs(x.target_moved_p90_s), x.in_time, secs(x.ball_there_p50_s)
            ));
        }
    }
    out.push(format!(
        "referee: {} stuck games, {} stuck drop balls, {} late restarts, {} forced starts, {} dribble fouls, {} rejected",
        r.stuck, r.stuck_drop_balls, r.restarts_late, r.restarts_forced, r.dribble_fouls, r.rejected
    ));
    out.push(format!(
        "{:.0} sim s in {:.1} s wall on {} threads: {:.1}× real time per core",
        r.sim_time_s, r.wall_time_s, r.threads, r.realtime_per_core
    ));
    out.join("\n")
}
