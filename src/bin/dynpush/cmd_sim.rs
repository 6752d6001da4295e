use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use dynpush::clock::micros_to_s;
use dynpush::play::Planner;
use dynpush::scenario::Scenario;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::{Lockstep, Report, RunOptions};

use crate::server::{serve, ServerOptions};
use crate::shell::args;
use crate::shell::ZenohArgs;
use crate::UsageError;

/// The sim server: the world in real time on the bus.
fn real_time(
    a: SimArgs,
    scn: Scenario,
    hardware: Vec<dynpush::sim::RobotHardware>,
) -> anyhow::Result<ExitCode> {
    if !(1.0..=1000.0).contains(&a.world_hz) {
        return Err(UsageError(format!(
            "--world-hz {}: must be within 1..=1000",
            a.world_hz
        ))
        .into());
    }
    let duration_s = if a.forever {
        None
    } else {
        Some(a.duration.unwrap_or(scn.duration_s))
    };
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    let summary = rt.block_on(serve(ServerOptions {
        scenario: scn,
        duration_s,
        end_when_decided_s: a.end_when_decided,
        world_hz: a.world_hz,
        rt_priority: a.rt_priority,
        zenoh: a.zenoh,
        hardware,
    }))?;
    if a.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        println!(
            "dynpush sim: done: {} goals, {} of {} pushes scored",
            summary.goals, summary.push_successes, summary.push_attempts
        );
    }
    Ok(ExitCode::SUCCESS)
}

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
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=60_000))]
    trace_ms: Option<u64>,
    /// Push planner: report2013, report2014 or dynpush.
    #[arg(long, default_value = "dynpush", value_enum)]
    planner: Planner,
    /// Real time: stop after this many simulated seconds (default: the scenario's duration_s).
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    /// Real time: run until SIGINT/SIGTERM instead of for a duration.
    #[arg(long, conflicts_with = "duration")]
    forever: bool,
    /// Real time: stop this many seconds after the push play's outcome is decided.
    #[arg(long, value_name = "S", value_parser = args::seconds)]
    end_when_decided: Option<f64>,
    /// Real time: ground-truth rate on dynpush/sim/world, Hz. The RefBox emulator's automatic
    /// referee looks at each snapshot: the default is the rate the lab's referee looks at.
    #[arg(long, default_value_t = 100.0, value_parser = args::rate_hz)]
    world_hz: f64,
    /// Real time: run the world thread under SCHED_FIFO at this priority (1..=99).
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    rt_priority: Option<i32>,
    /// Give a robot's hardware the imperfections a calibration file describes (its camera
    /// turned and off centre, its wheels mis-reading, its kicker off): `A2=cal.toml`,
    /// repeatable. In real time the robot's daemon applies its calibration
    /// (`robot --calibration FILE`); headless, `--calibrated` makes the brains apply theirs.
    #[arg(long, value_name = "ROBOT=FILE")]
    imperfect: Vec<String>,
    /// Headless: the imperfect robots' brains apply their calibration files.
    #[arg(long, requires = "imperfect", requires = "headless")]
    calibrated: bool,
    #[command(flatten)]
    zenoh: ZenohArgs,
}

pub fn run(a: SimArgs) -> anyhow::Result<ExitCode> {
    let file = ScenarioFile::load(&a.scenario)?;
    let scn = file.resolve(a.seed.unwrap_or(file.seed));
    let hardware = crate::shell::args::imperfect_robots(&a.imperfect, a.calibrated, &scn)?;
    if !a.headless {
        return real_time(a, scn, hardware);
    }
    let opts = RunOptions {
        planner: a.planner,
        hardware,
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
            let b = &ls.side.world.ball;
            let mut line = format!(
                "{:8.3} ball ({:6.2},{:6.2}) v ({:5.2},{:5.2})",
                micros_to_s(now),
                b.pos.x,
                b.pos.y,
                b.vel.x,
                b.vel.y
            );
            for (r, brain) in ls.side.world.robots.iter().zip(&ls.brains) {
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
