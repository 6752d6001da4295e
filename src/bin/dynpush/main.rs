//! The `dynpush` command: the I/O edge. Errors are `anyhow` here; exit code 2 means the user's
//! input (flags, files) was wrong, 1 that something else failed.

mod cmd_basestation;
mod cmd_bench;
mod cmd_check;
mod cmd_eval;
mod cmd_match;
mod cmd_record;
mod cmd_refbox;
mod cmd_replay;
mod cmd_sim;
mod cmd_view;
mod daemon;
mod server;
mod shell;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "dynpush",
    version,
    about = "RoboCup MSL team play around the dynamic push"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The sim server: the world in real time on zenoh (`--headless`: world and brains in
    /// lockstep in this process, printing a report).
    Sim(cmd_sim::SimArgs),
    /// One robot's daemon: the brain at 1 kHz, vision fusion, the team bus.
    Robot(daemon::RobotArgs),
    /// A whole match on this machine: the sim server and one robot daemon per scenario robot,
    /// as child processes on 127.0.0.1.
    Match(cmd_match::MatchArgs),
    /// The referee-box emulator: the MSL RefBox protocol on TCP 28097 (`refbox send CMD` by hand).
    Refbox(cmd_refbox::RefboxArgs),
    /// A team's base station: RefBox commands to the robots, the team's worldstate to the RefBox.
    Basestation(cmd_basestation::BasestationArgs),
    /// Check scenario files (or every `.toml` in a directory) and report the first error of each.
    Check(cmd_check::CheckArgs),
    /// Record every bus message of a running match into an MCAP file (Foxglove opens it).
    Record(cmd_record::RecordArgs),
    /// Play a recording into the view, or rerun a robot's brain on its recorded inputs.
    Replay(cmd_replay::ReplayArgs),
    /// The live view of a running match: a web page (field, robots, beliefs, plans, mu-fields).
    View(cmd_view::ViewArgs),
    /// Evaluate a push scenario over many randomized trials (the lab).
    Eval(cmd_eval::EvalArgs),
    /// Measure world steps/s and the real-time factor of a 2-robot scenario on this machine.
    Bench(cmd_bench::BenchArgs),
}

/// An error in what the user gave us (exit 2), as opposed to a failure while running (exit 1).
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env().unwrap_or_else(|_| "warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Sim(a) => cmd_sim::run(a),
        Command::Robot(a) => daemon::run(a),
        Command::Match(a) => cmd_match::run(a),
        Command::Refbox(a) => cmd_refbox::run(a),
        Command::Basestation(a) => cmd_basestation::run(a),
        Command::Check(a) => cmd_check::run(a),
        Command::Record(a) => cmd_record::run(a),
        Command::View(a) => cmd_view::run(a),
        Command::Replay(a) => cmd_replay::run(a),
        Command::Eval(a) => cmd_eval::run(a),
        Command::Bench(a) => cmd_bench::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<UsageError>().is_some()
                || e.downcast_ref::<dynpush::scenario::ScenarioError>()
                    .is_some()
            {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
