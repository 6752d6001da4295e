use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use dynpush::play::Planner;
use dynpush::scenario::Scenario;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::{Lockstep, Report, RunOptions};

use crate::UsageError;

#[derive(Args)]
pub struct SimArgs {
    /// Run world and brains in lockstep in this process, as fast as possible.
    #[arg(long)]
    headless: bool,
    /// Scenario file (TOML), e.g. deploy/scenarios/kick-pass.toml.
    #[arg(long)]
    scenario: PathBuf,
    /// Overrides the scenario's `seed`.
    #[arg(long)]
    seed: Option<u64>,
    /// Print the report as JSON instead of text.
    #[arg(long)]
    json: bool,
    /// Also print, every N ms of simulated time, each robot's true pose, the ball and the brains'
    /// phases (to stderr).
    #[arg(long, value_name = "N")]
    trace_ms: Option<u64>,
    /// Push planner: report2013, report2014 or dynpush.
    #[arg(long, default_value = "dynpush", value_parser = parse_planner)]
    planner: Planner,
}

pub fn parse_planner(s: &str) -> Result<Planner, String> {
    Planner::parse(s).ok_or_else(|| {
        format!(
            "unknown planner `{s}` (expected one of: {})",
            Planner::NAMES.join(", ")
        )
    })
}

pub fn run(a: SimArgs) -> anyhow::Result<ExitCode> {
    if !a.headless {
        return Err(UsageError(
            "the real-time sim server is not part of this build yet; run with --headless".into(),
        )
        .into());
    }
    let file = ScenarioFile::load(&a.scenario)?;
    let scn = file.resolve(a.seed.unwrap_or(file.seed));
    let opts = RunOptions {
        planner: a.planner,
        ..RunOptions::default()
    };
    let report = match a.trace_ms {
        None => Lockstep::run_with(&scn, &opts),
        Some(every) => traced(&scn, &opts, every.max(1)),
    };
    if a.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(ExitCode::SUCCESS)
}

fn traced(scn: &Scenario, opts: &RunOptions, every_ms: u64) -> Report {
    let started = std::time::Instant::now();
    let mut ls = Lockstep::with_options(scn, opts);
    let steps = (scn.duration_s * 1000.0).round() as u64;
    for k in 0..steps {
        for e in ls.step() {
            eprintln!(
                "{:8.3} event {}",
                e.t,
                serde_json::to_string(e).unwrap_or_default()
            );
        }
        if k % every_ms == 0 {
            let now = ls.now_us();
            let b = &ls.world.ball;
            let mut line = format!(
                "{:8.3} ball ({:6.2},{:6.2}) v ({:5.2},{:5.2})",
                now as f64 * 1e-6,
                b.pos.x,
                b.pos.y,
                b.vel.x,
                b.vel.y
            );
            for (r, brain) in ls.world.robots.iter().zip(&ls.brains) {
                let st = brain.status(now);
                line += &format!(
                    " | {} ({:6.2},{:6.2},{:6.1}°) v ({:5.2},{:5.2}) {}",
                    r.name(),
                    r.pose.pos.x,
                    r.pose.pos.y,
                    r.pose.heading_rad.to_degrees(),
                    r.vel.v_mps.x,
                    r.vel.v_mps.y,
                    st.phase
                );
            }
            eprintln!("{line}");
        }
    }
    ls.report(scn, started.elapsed().as_secs_f64())
}
