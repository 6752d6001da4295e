//! `dynpush merge`: part files (or directories of them) back into the whole run's report, the
//! same as `dynpush eval` of the whole run would print; or a sweep's cells into its summary and
//! heat map. Parts of other runs, of another build, duplicated or missing indices are refused
//! with what is wrong (exit 2).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use dynpush::lab::{
    gather, heat_map, summarize, sweep_report, Gathered, LabReport, Part, Record, Timing, WholeRun,
};

use crate::cmd_eval::print_report;
use crate::shell::lab_run::build_version;
use crate::UsageError;

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Part files, or directories searched for `*.jsonl` parts.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// A drill run: its plot (as `eval --plot`); a sweep: its heat map, as SVG.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// Every `*.jsonl` below `p` (or `p` itself), in name order.
fn part_files(p: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    if !p.is_dir() {
        out.push(p.to_path_buf());
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(p)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for e in entries {
        if e.is_dir() {
            part_files(&e, out)?;
        } else if e.extension().is_some_and(|x| x == "jsonl") {
            out.push(e);
        }
    }
    Ok(())
}

/// The time the records took, summed: the merged report's rates are per core.
fn timing(records: &[Record]) -> Timing {
    let wall_s = records
        .iter()
        .map(|r| match r {
            Record::Trial(t) => t.wall_s,
            Record::Game { report, .. } => report.wall_time_s,
        })
        .sum();
    Timing { wall_s, threads: 1 }
}

fn report_of(
    run: WholeRun,
) -> anyhow::Result<(
    dynpush::lab::RunSpec,
    dynpush::scenario::ScenarioFile,
    LabReport,
)> {
    let file = run.spec.file()?;
    let t = timing(&run.records);
    let report = summarize(&run.spec, run.records, t);
    Ok((run.spec, file, report))
}

pub fn run(a: MergeArgs) -> anyhow::Result<ExitCode> {
    let mut files = Vec::new();
    for p in &a.parts {
        part_files(p, &mut files).map_err(|e| UsageError(format!("{}: {e}", p.display())))?;
    }
    let mut parts = Vec::new();
    for f in &files {
        let part = Part::read(f).map_err(|e| UsageError(e.to_string()))?;
        if part.dropped_tail {
            eprintln!(
                "dynpush merge: {}: its last line is damaged and left out (rerun the shard to complete it)",
                f.display()
            );
        }
        parts.push(part);
    }
    let gathered = gather(parts, Some(build_version())).map_err(|e| UsageError(e.to_string()))?;
    match gathered {
        Gathered::Run(run) => {
            let (spec, file, report) = report_of(*run)?;
            print_report(&spec, &file, &report, a.json, a.plot.as_deref(), None)?;
        }
        Gathered::Sweep { sweep, cells } => {
            let axes = crate::cmd_sweep::axis_labels(&cells);
            let mut reports = Vec::new();
            for cell in cells {
                let (spec, _, report) = report_of(cell)?;
                reports.push((spec, report));
            }
            let r = sweep_report(&sweep, axes, &reports);
            if let Some(path) = &a.plot {
                std::fs::write(path, heat_map(&r))
                    .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
            }
            crate::cmd_sweep::print_sweep(&r, a.json)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
