//! The `dynpush` command: the I/O edge. Errors are `anyhow` here; exit code 2 means the user's
//! input (flags, files) was wrong, 1 that something else failed.

mod cmd_basestation;
mod cmd_bench;
mod cmd_check;
mod cmd_eval;
mod cmd_match;
mod cmd_merge;
mod cmd_record;
mod cmd_refbox;
mod cmd_replay;
mod cmd_router;
mod cmd_schema;
mod cmd_sim;
mod cmd_stats;
mod cmd_sweep;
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
    about = "RoboCup MSL team play around the dynamic push",
    after_help = "Examples:\n  dynpush match                               the push drill as processes, with its live view\n  dynpush match --format 5v5 --half-s 60      a refereed five-a-side game\n  dynpush eval --scenario deploy/scenarios/push-no-obstacles.toml --trials 500"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The sim server: the world in real time on zenoh (`--headless`: world and brains in
    /// lockstep in this process, printing a report).
    #[command(
        after_help = "Example:\n  dynpush sim --headless --scenario deploy/scenarios/push-no-obstacles.toml --json"
    )]
    Sim(cmd_sim::SimArgs),
    /// One robot's daemon: the brain at 1 kHz, vision fusion, the team bus.
    #[command(
        after_help = "Example:\n  dynpush robot --team A --id 2 --scenario deploy/scenarios/push-no-obstacles.toml --connect tcp/127.0.0.1:7447"
    )]
    Robot(daemon::RobotArgs),
    /// A whole match on this machine: the sim server and one robot daemon per scenario robot,
    /// as child processes on 127.0.0.1.
    #[command(
        after_help = "Example:\n  dynpush match --format 5v5 --half-s 60 --planner-b nopush --json"
    )]
    Match(cmd_match::MatchArgs),
    /// The referee-box emulator: the MSL RefBox protocol on TCP 28097 (`refbox send CMD` by hand).
    #[command(
        after_help = "Example:\n  dynpush refbox --auto --game --half-s 60 --connect tcp/127.0.0.1:7447"
    )]
    Refbox(cmd_refbox::RefboxArgs),
    /// A team's base station: RefBox commands to the robots, the team's worldstate to the RefBox.
    #[command(
        after_help = "Example:\n  dynpush basestation --team A --refbox 127.0.0.1:28097 --connect tcp/127.0.0.1:7447"
    )]
    Basestation(cmd_basestation::BasestationArgs),
    /// Check scenario files (or every `.toml` in a directory) and report the first error of each.
    #[command(after_help = "Example:\n  dynpush check deploy/scenarios")]
    Check(cmd_check::CheckArgs),
    /// Record every bus message of a running match into an MCAP file (Foxglove opens it).
    #[command(
        after_help = "Example:\n  dynpush record game.mcap --connect tcp/127.0.0.1:7447 --until-end-game"
    )]
    Record(cmd_record::RecordArgs),
    /// Play a recording into the view, or rerun a robot's brain on its recorded inputs.
    #[command(after_help = "Example:\n  dynpush replay game.mcap --view 127.0.0.1:8600")]
    Replay(cmd_replay::ReplayArgs),
    /// The live view of a running match: a web page (field, robots, beliefs, plans, mu-fields).
    #[command(
        after_help = "Example:\n  dynpush view --connect tcp/127.0.0.1:7447 --listen 127.0.0.1:8600"
    )]
    View(cmd_view::ViewArgs),
    /// Evaluate a push scenario over many randomized trials (the lab).
    #[command(
        after_help = "Example:\n  dynpush eval --match deploy/scenarios/match-5v5.toml --matches 20 --half-s 120 --planner-b nopush --json"
    )]
    Eval(cmd_eval::EvalArgs),
    /// Measure world steps/s and the real-time factor of a 2-robot scenario on this machine.
    #[command(after_help = "Example:\n  dynpush bench --seconds 20")]
    Bench(cmd_bench::BenchArgs),
    /// Put a run's part files (from `eval --shard I/N --out DIR`, or a sweep's) back together:
    /// the same report as the whole run.
    #[command(after_help = "Example:\n  dynpush merge parts/ --json")]
    Merge(cmd_merge::MergeArgs),
    /// A lab run over a grid of cells (robot figures, vision, field, planners, loss), sharded,
    /// resumable, with a summary and a heat map.
    #[command(
        after_help = "Example:\n  dynpush sweep deploy/sweeps/speed.toml --out sweeps/speed --plot speed.svg"
    )]
    Sweep(cmd_sweep::SweepArgs),
    /// Game statistics from the official MSL RefBox's logs of a game (event log, worldstate logs).
    #[command(
        after_help = "Example:\n  dynpush stats logs/20160703_155014.msl\n  dynpush stats robocup2016-20160703_155014.zip --json"
    )]
    Stats(cmd_stats::StatsArgs),
    /// Print the JSON schema of a document a command prints (generated from its types).
    #[command(after_help = "Example:\n  dynpush schema match-summary > match-summary.schema.json")]
    Schema(cmd_schema::SchemaArgs),
    /// A new team secret in a file (mode 600), for `--team-key-file`: every robot and the base
    /// station of a team hold the same one.
    #[command(after_help = "Example:\n  dynpush keygen team-a.key")]
    Keygen(shell::team_key::KeygenArgs),
    /// Zenoh access control for a deployment: the router's config and every process's own
    /// credentials, each allowed to publish only its own keys (`dynpush router` runs it).
    #[command(
        after_help = "Example:\n  dynpush acl acl/ --router tcp/127.0.0.1:7447\n  dynpush router --zenoh acl/router.json5 &\n  dynpush robot --team A --id 1 --zenoh acl/robot-A1.json5 ..."
    )]
    Acl(shell::zenoh_acl::AclArgs),
    /// A zenoh router enforcing `dynpush acl`'s access control; prints what it refused.
    #[command(after_help = "Example:\n  dynpush router --zenoh acl/router.json5")]
    Router(cmd_router::RouterArgs),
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
    // A closed pipe (`dynpush … | head`) ends the process quietly, as for any command-line tool,
    // instead of a panic in the next print.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of one signal, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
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
        Command::Merge(a) => cmd_merge::run(a),
        Command::Sweep(a) => cmd_sweep::run(a),
        Command::Stats(a) => cmd_stats::run(a),
        Command::Schema(a) => cmd_schema::run(a),
        Command::Keygen(a) => shell::team_key::keygen(a),
        Command::Acl(a) => shell::zenoh_acl::write_cmd(a),
        Command::Router(a) => cmd_router::run(a),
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
