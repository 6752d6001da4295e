//! `dynpush eval`: the lab's batch evaluation of a push scenario.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::bus::Faults;
use dynpush::lab::{evaluate, write_svg, EvalOptions};
use dynpush::play::Planner;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::RunOptions;

use crate::shell::args::FaultArgs;
use crate::UsageError;

#[derive(Args)]
pub struct EvalArgs {
    /// Scenario file (TOML) with an attacker_assist (and usually an attacker_main).
    #[arg(long)]
    scenario: PathBuf,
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
}

pub fn run(a: EvalArgs) -> anyhow::Result<ExitCode> {
    let file = ScenarioFile::load(&a.scenario)?;
    if !file
        .robots
        .iter()
        .any(|r| r.role == dynpush::scenario::RoleSpec::AttackerAssist)
    {
        return Err(UsageError(format!(
            "{}: the lab needs a robot with role attacker_assist",
            a.scenario.display()
        ))
        .into());
    }
    let opts = EvalOptions {
        trials: a.trials,
        seed: a.seed.unwrap_or(file.seed),
        run: RunOptions {
            planner: a.planner,
            faults: a.faults.faults(Faults::default()),
        },
        threads: a.threads.map_or_else(
            || std::thread::available_parallelism().map_or(1, |n| n.get()),
            |t| t as usize,
        ),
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
    if a.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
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
                    a.scenario.display(),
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
