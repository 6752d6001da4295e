use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::Lockstep;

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
    let report = Lockstep::run(&scn);
    if a.json {
        println!("{}", report.to_json());
    } else {
        print!("{}", report.to_text());
    }
    Ok(ExitCode::SUCCESS)
}
