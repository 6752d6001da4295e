//! `dynpush schema`: the JSON schema of a document a command prints, generated from the very
//! types that write it (so a script can validate what it reads).

use std::process::ExitCode;

use clap::Args;
use dynpush::summary::{
    schema_of, BaseStationSummary, MatchSummary, RecordingSummary, RefboxSummary, SimSummary,
    ViewSummary,
};

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum Document {
    /// `dynpush match --json`.
    #[value(name = "match-summary")]
    Match,
    /// `dynpush sim --json` (real time), its last line.
    #[value(name = "sim-summary")]
    Sim,
    /// `dynpush refbox`, its last line.
    #[value(name = "refbox-summary")]
    Refbox,
    /// `dynpush basestation`, its last line.
    #[value(name = "basestation-summary")]
    Basestation,
    /// `dynpush view` and `dynpush replay --view`, their last line.
    #[value(name = "view-summary")]
    View,
    /// `dynpush record`, its last line.
    #[value(name = "recording-summary")]
    Recording,
}

#[derive(Args, Debug)]
pub struct SchemaArgs {
    /// Which document.
    #[arg(value_enum)]
    document: Document,
}

pub fn run(a: SchemaArgs) -> anyhow::Result<ExitCode> {
    let schema = match a.document {
        Document::Match => schema_of::<MatchSummary>(),
        Document::Sim => schema_of::<SimSummary>(),
        Document::Refbox => schema_of::<RefboxSummary>(),
        Document::Basestation => schema_of::<BaseStationSummary>(),
        Document::View => schema_of::<ViewSummary>(),
        Document::Recording => schema_of::<RecordingSummary>(),
    };
    println!("{schema}");
    Ok(ExitCode::SUCCESS)
}
