//! `dynpush eval`: the lab's batch evaluation of a push scenario, or (`--match`) of whole
//! refereed 5v5 games between two team setups.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::bus::Faults;
use dynpush::config::TeamSetup;
use dynpush::lab::{evaluate, write_svg, EvalOptions};
use dynpush::lab::{evaluate_matches, GameOptions, MatchEvalOptions};
use dynpush::play::Planner;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::RunOptions;

use crate::shell::args::FaultArgs;
use crate::UsageError;

#[derive(Args)]
pub struct EvalArgs {
    /// Scenario file (TOML) with an attacker_assist (and usually an attacker_main).
    #[arg(
        long,
        required_unless_present = "match_file",
        conflicts_with = "match_file"
    )]
    scenario: Option<PathBuf>,
    /// A match scenario (robots in the `team` role): play whole refereed games instead.
    #[arg(long = "match", value_name = "FILE")]
    match_file: Option<PathBuf>,
    /// Games to play with --match.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    matches: u64,
    /// Length of each half, sim seconds (--match).
    #[arg(long, default_value_t = 300.0)]
    half_s: f64,
    /// What the first setup plays (--match): dynpush, report2014, report2013, report2014-fixed,
    /// nopush. It is team A in even games and team B in odd ones (sides swap every other game).
    #[arg(long, default_value = "dynpush")]
    planner_a: TeamSetup,
    /// What the second setup plays (--match; team B in even games, team A in odd ones).
    #[arg(long, default_value = "dynpush")]
    planner_b: TeamSetup,
    /// Number of randomized trials.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    trials: u64,
    /// Push planner: report2013, report2014 or dynpush.
    #[arg(long, default_value = "dynpush", value_enum)]
    planner: Planner,
    /// Seed of the run (default: the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    #[command(flatten)]
    faults: FaultArgs,
    /// Worker threads (default: every core). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    threads: Option<u64>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Draw paths, impacts and the first trial's mu-field to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write each failed trial (at most 100) as an MCAP recording into this directory, for
    /// `dynpush replay` or Foxglove: `{scenario}-{index}-{failure}.mcap`.
    #[arg(long, value_name = "DIR")]
    record_failures: Option<PathBuf>,
}

/// At most this many failed trials are written by `--record-failures`.
const RECORD_FAILURES_MAX: usize = 100;

/// Runs each failed trial again into its own MCAP file; the rerun must fail the same way (the
/// lab is deterministic), else that is an error.
fn record_failures(
    dir: &std::path::Path,
    file: &ScenarioFile,
    opts: &EvalOptions,
    report: &dynpush::lab::EvalReport,
) -> anyhow::Result<Vec<serde_json::Value>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut written = Vec::new();
    let failed = report
        .results
        .iter()
        .filter(|r| matches!(r.outcome, dynpush::lab::Outcome::Failure(_)));
    for r in failed.take(RECORD_FAILURES_MAX) {
        let name = r.outcome.name();
        let path = dir.join(format!("{}-{:05}-{name}.mcap", file.name, r.index));
        let out = std::io::BufWriter::new(
            std::fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?,
        );
        let (again, stats) = dynpush::lab::record_trial(file, r.index, r.seed, &opts.run, out)
            .with_context(|| format!("writing {}", path.display()))?;
        anyhow::ensure!(
            again.outcome == r.outcome,
            "trial {} ran differently when recorded ({:?} vs {:?}): the lab is not deterministic",
            r.index,
            again.outcome,
            r.outcome
        );
        written.push(serde_json::json!({
            "index": r.index, "seed": r.seed, "failure": name,
            "file": path.display().to_string(), "messages": stats.messages, "bytes": stats.bytes,
        }));
    }
    Ok(written)
}

fn threads(a: &EvalArgs) -> usize {
    a.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    )
}

fn run_matches(a: &EvalArgs, path: &std::path::Path) -> anyhow::Result<ExitCode> {
    let file = ScenarioFile::load(path)?;
    if !file
        .robots
        .iter()
        .any(|r| r.role == dynpush::scenario::RoleSpec::Team)
    {
        return Err(UsageError(format!(
            "{}: a match needs robots in the `team` role",
            path.display()
        ))
        .into());
    }
    if !(a.half_s > 0.0 && a.half_s <= 3600.0) {
        return Err(UsageError(format!("--half-s must lie in (0, 3600], got {}", a.half_s)).into());
    }
    let opts = MatchEvalOptions {
        matches: a.matches,
        seed: a.seed.unwrap_or(file.seed),
        game: GameOptions {
            half_s: a.half_s,
            teams: [a.planner_a, a.planner_b],
            faults: a.faults.faults(Faults::default()),
        },
        threads: threads(a),
    };
    let r = evaluate_matches(&file, &opts);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{} matches of 2 × {} s (sides swapped every other game), A {} vs B {}: goals {}–{} ({:.2}–{:.2} a match), wins {}/{}/{} (A/draw/B)",
        r.matches, r.half_s, r.a.setup, r.b.setup, r.a.goals, r.b.goals, r.a.goals_per_match,
        r.b.goals_per_match, r.wins_a, r.draws, r.wins_b
    );
    println!(
        "goal difference A−B {:+.2} a match (95 % {:+.2} … {:+.2})",
        r.goal_difference, r.goal_difference_ci95[0], r.goal_difference_ci95[1]
    );
    for (name, s) in [("A", &r.a), ("B", &r.b)] {
        println!(
            "{name} {}: shots {}, passes {}/{}, pushes {}/{} scored, possession {:.0} %, set pieces {}, role conflicts {:.2}/min ({:.1} % of play)",
            s.setup, s.shots, s.passes_completed, s.passes_tried, s.pushes_scored, s.pushes_tried,
            100.0 * s.possession_share, s.set_pieces, s.role_conflicts_per_min, 100.0 * s.conflict_share
        );
        if !s.push_fates.is_empty() {
            let fates: Vec<String> = s
                .push_fates
                .iter()
                .map(|(k, n)| format!("{k} {n}"))
                .collect();
            println!("{name} pushes by fate: {}", fates.join(", "));
        }
    }
    println!(
        "referee: {} stuck games, {} stuck drop balls, {} late restarts, {} forced starts, {} dribble fouls, {} rejected",
        r.stuck, r.stuck_drop_balls, r.restarts_late, r.restarts_forced, r.dribble_fouls, r.rejected
    );
    println!(
        "{:.0} sim s in {:.1} s wall on {} threads: {:.1}× real time per core",
        r.sim_time_s, r.wall_time_s, r.threads, r.realtime_per_core
    );
    Ok(ExitCode::SUCCESS)
}

pub fn run(a: EvalArgs) -> anyhow::Result<ExitCode> {
    if let Some(m) = &a.match_file {
        return run_matches(&a, &m.clone());
    }
    let scenario = a
        .scenario
        .clone()
        .expect("clap requires --scenario without --match");
    let file = ScenarioFile::load(&scenario)?;
    if !file
        .robots
        .iter()
        .any(|r| r.role == dynpush::scenario::RoleSpec::AttackerAssist)
    {
        return Err(UsageError(format!(
            "{}: the lab needs a robot with role attacker_assist",
            scenario.display()
        ))
        .into());
    }
    let opts = EvalOptions {
        trials: a.trials,
        seed: a.seed.unwrap_or(file.seed),
        run: RunOptions {
            planner: a.planner,
            faults: a.faults.faults(Faults::default()),
            teams: None,
        },
        threads: threads(&a),
        record: if a.plot.is_some() { 20 } else { 0 },
        progress: true,
    };
    let report = evaluate(&file, &opts);
    if let Some(path) = &a.plot {
        let records: Vec<_> = report
            .results
            .iter()
            .filter_map(|r| r.record.as_ref())
            .collect();
        let title = format!(
            "{} — {} — {}/{} pushed in",
            file.name, report.planner, report.successes, report.trials
        );
        std::fs::write(path, write_svg(&file.field, &records, &title))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    let recorded = match &a.record_failures {
        Some(dir) => Some(record_failures(dir, &file, &opts, &report)?),
        None => None,
    };
    if a.json {
        let mut v = serde_json::to_value(&report)?;
        if let Some(r) = &recorded {
            v["recorded_failures"] = serde_json::json!(r);
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        if let Some(r) = &recorded {
            println!(
                "{} failed trials recorded (dynpush replay FILE.mcap):",
                r.len()
            );
            for f in r {
                println!("  {}", f["file"].as_str().unwrap_or("?"));
            }
        }
        println!(
            "{} with {}: {}/{} = {:.1} % (95 % Wilson {:.1}–{:.1} %)",
            report.scenario,
            report.planner,
            report.successes,
            report.trials,
            100.0 * report.success_rate,
            100.0 * report.wilson95[0],
            100.0 * report.wilson95[1]
        );
        if report.declined > 0 {
            println!(
                "declined {} (no feasible depth pass); of the {} tried: {:.1} % (95 % Wilson {:.1}–{:.1} %)",
                report.declined,
                report.attempted,
                100.0 * report.success_of_attempted,
                100.0 * report.wilson95_attempted[0],
                100.0 * report.wilson95_attempted[1]
            );
        }
        let fails: Vec<String> = report
            .failures
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        if !fails.is_empty() {
            println!("failures: {}", fails.join(", "));
            if let Some(f) = report.failed_trials.first() {
                println!(
                    "replay the first ({}): dynpush sim --headless --scenario {} --planner {} --seed {}",
                    f.failure,
                    scenario.display(),
                    report.planner,
                    f.seed
                );
            }
        }
        let w = &report.worldmodel;
        println!(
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
        );
        println!(
            "{:.1} trials/s, {:.0}× real time on {} threads ({:.1} s wall)",
            report.trials_per_s, report.realtime_factor, report.threads, report.wall_time_s
        );
    }
    Ok(ExitCode::SUCCESS)
}
