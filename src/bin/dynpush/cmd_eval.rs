//! `dynpush eval`: the lab's batch evaluation of a push scenario, or (`--match`) of whole
//! refereed 5v5 games between two team setups.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::bus::Faults;
use dynpush::config::TeamSetup;
use dynpush::lab::{summarize, write_svg, LabReport, RunKind, RunSpec, Shard, Timing};
use dynpush::play::Planner;
use dynpush::profile::Profile;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::RunOptions;

use crate::shell::args::FaultArgs;
use crate::shell::lab_run::{build_version, run_shard};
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
    /// Give a robot's hardware the imperfections a calibration file describes (its camera
    /// turned and off centre, its wheels mis-reading, its kicker off): `A2=cal.toml`, repeatable.
    #[arg(long, value_name = "ROBOT=FILE")]
    imperfect: Vec<String>,
    /// The imperfect robots' brains apply their calibration files (without: they do not know).
    #[arg(long, requires = "imperfect")]
    calibrated: bool,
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
    /// Both setups' robots are this real team's (`data/profiles/`: default, falcons-2022,
    /// robotsports-mra, cambada-2015): their speed, acceleration, kicker and vision.
    #[arg(long, value_name = "PROFILE", value_parser = Profile::parse,
          conflicts_with_all = ["profile_a", "profile_b"])]
    profile: Option<Profile>,
    /// The first setup's robot profile (a drill: team A's). It follows the setup when the
    /// sides swap.
    #[arg(long, value_name = "PROFILE", value_parser = Profile::parse)]
    profile_a: Option<Profile>,
    /// The second setup's robot profile (a drill: team B's).
    #[arg(long, value_name = "PROFILE", value_parser = Profile::parse)]
    profile_b: Option<Profile>,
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
    /// Run only this shard of the run, I/N (0 <= I < N): the I-th of N blocks of the trials or
    /// games, written as a part file into --out (`dynpush merge` puts the parts together).
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Write each trial or game into DIR/part-I-of-N.jsonl as it ends; the same command again
    /// continues where a stopped run left off.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
}

/// At most this many failed trials are written by `--record-failures`.
const RECORD_FAILURES_MAX: usize = 100;

/// Runs each failed trial again into its own MCAP file; the rerun must fail the same way (the
/// lab is deterministic), else that is an error.
fn record_failures(
    dir: &std::path::Path,
    file: &ScenarioFile,
    spec: &RunSpec,
    report: &dynpush::lab::EvalReport,
) -> anyhow::Result<Vec<serde_json::Value>> {
    let RunKind::Drill { planner, .. } = spec.kind else {
        return Ok(Vec::new());
    };
    let run = RunOptions {
        planner,
        faults: spec.faults(),
        teams: None,
        hardware: spec.hardware.clone(),
    };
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
        let (again, stats) = dynpush::lab::record_trial(file, r.index, r.seed, &run, out)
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

pub fn threads_or_cores(threads: Option<u64>) -> usize {
    threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    )
}

/// The run the flags describe, and its scenario.
fn spec_of(a: &EvalArgs) -> anyhow::Result<(RunSpec, ScenarioFile)> {
    let path = a
        .match_file
        .as_ref()
        .or(a.scenario.as_ref())
        .expect("clap requires --scenario or --match");
    let text = std::fs::read_to_string(path)
        .map_err(|e| UsageError(format!("scenario {}: {e}", path.display())))?;
    let source = path.display().to_string();
    let file = ScenarioFile::parse(&source, &text)?;
    let kind = if a.match_file.is_some() {
        if !file
            .robots
            .iter()
            .any(|r| r.role == dynpush::scenario::RoleSpec::Team)
        {
            return Err(
                UsageError(format!("{source}: a match needs robots in the `team` role")).into(),
            );
        }
        if !(a.half_s > 0.0 && a.half_s <= 3600.0) {
            return Err(
                UsageError(format!("--half-s must lie in (0, 3600], got {}", a.half_s)).into(),
            );
        }
        RunKind::Match {
            matches: a.matches,
            half_s: a.half_s,
            teams: [a.planner_a, a.planner_b],
        }
    } else {
        if !file
            .robots
            .iter()
            .any(|r| r.role == dynpush::scenario::RoleSpec::AttackerAssist)
        {
            return Err(UsageError(format!(
                "{source}: the lab needs a robot with role attacker_assist"
            ))
            .into());
        }
        RunKind::Drill {
            trials: a.trials,
            planner: a.planner,
        }
    };
    let faults: Faults = a.faults.faults(Faults::default());
    let spec = RunSpec {
        kind,
        source,
        scenario_text: text,
        seed: a.seed.unwrap_or(file.seed),
        loss: faults.loss,
        delay_us: faults.delay_us,
        jitter_us: faults.jitter_us,
        burst: faults.burst,
        version: build_version().to_string(),
        cell: None,
        hardware: crate::shell::args::imperfect_robots(
            &a.imperfect,
            a.calibrated,
            &file.resolve(file.seed),
        )?,
        profiles: [a.profile.or(a.profile_a), a.profile.or(a.profile_b)],
    };
    for p in spec.profiles.iter().flatten() {
        p.apply(&file.params)
            .map_err(|e| UsageError(format!("--profile {}: {}", p.name(), e.reason)))?;
    }
    Ok((spec, file))
}

/// Prints a whole run's report (text or JSON) and draws its plot: `dynpush eval` and `dynpush
/// merge` alike.
pub fn print_report(
    spec: &RunSpec,
    file: &ScenarioFile,
    report: &LabReport,
    json: bool,
    plot: Option<&std::path::Path>,
    extra: Option<(&str, serde_json::Value)>,
) -> anyhow::Result<()> {
    if let (Some(path), LabReport::Drill(r)) = (plot, report) {
        let records: Vec<_> = r.results.iter().filter_map(|t| t.record.as_ref()).collect();
        let title = format!(
            "{} — {} — {}/{} pushed in",
            file.name, r.planner, r.successes, r.trials
        );
        std::fs::write(path, write_svg(&file.field, &records, &title))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if json {
        let mut v = serde_json::to_value(report)?;
        if let Some((key, value)) = extra {
            v[key] = value;
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("{}", report.text(&spec.source));
    }
    Ok(())
}

pub fn run(a: EvalArgs) -> anyhow::Result<ExitCode> {
    let (spec, file) = spec_of(&a)?;
    let shard = a.shard.unwrap_or(Shard::WHOLE);
    if shard != Shard::WHOLE && a.out.is_none() {
        return Err(UsageError("a shard writes a part file: give --out DIR".into()).into());
    }
    if shard != Shard::WHOLE && (a.plot.is_some() || a.record_failures.is_some()) {
        return Err(UsageError(
            "--plot and --record-failures need the whole run: give them to `dynpush merge`".into(),
        )
        .into());
    }
    let threads = threads_or_cores(a.threads);
    let run = run_shard(
        &spec,
        &file,
        shard,
        a.out.as_deref(),
        threads,
        a.plot.is_some(),
        a.json,
    )?;
    if shard != Shard::WHOLE {
        let part = run
            .part
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        let line = serde_json::json!({
            "part": part, "shard": shard.to_string(), "records": run.records.len(),
            "resumed": run.resumed, "spec_hash": spec.hash(),
        });
        if a.json {
            println!("{line}");
        } else {
            println!(
                "shard {shard}: {} records in {part} ({} from before), run {}",
                run.records.len(),
                run.resumed,
                spec.hash()
            );
        }
        return Ok(ExitCode::SUCCESS);
    }
    let report = summarize(
        &spec,
        run.records,
        Timing {
            wall_s: run.wall_s,
            threads,
        },
    );
    let recorded = match (&a.record_failures, &report) {
        (Some(dir), LabReport::Drill(r)) => Some(record_failures(dir, &file, &spec, r)?),
        _ => None,
    };
    if let (Some(r), false) = (&recorded, a.json) {
        println!(
            "{} failed trials recorded (dynpush replay FILE.mcap):",
            r.len()
        );
        for f in r {
            println!("  {}", f["file"].as_str().unwrap_or("?"));
        }
    }
    let extra = recorded.map(|r| ("recorded_failures", serde_json::json!(r)));
    print_report(&spec, &file, &report, a.json, a.plot.as_deref(), extra)?;
    Ok(ExitCode::SUCCESS)
}
