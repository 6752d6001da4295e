use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::scenario::ScenarioFile;

#[derive(Args)]
pub struct CheckArgs {
    /// Scenario files or directories of them.
    #[arg(required = true)]
    paths: Vec<PathBuf>,
}

fn collect(p: &Path, out: &mut Vec<PathBuf>) -> anyhow::Result<()> {
    if p.is_dir() {
        // Every scenario below the directory (the drill family keeps its held-out set in a
        // subdirectory), in a stable order.
        let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
            .with_context(|| format!("cannot read {}", p.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|e| e.is_dir() || e.extension().is_some_and(|x| x == "toml"))
            .collect();
        entries.sort();
        for e in entries {
            if e.is_dir() {
                collect(&e, out)?;
            } else {
                out.push(e);
            }
        }
    } else {
        out.push(p.to_path_buf());
    }
    Ok(())
}

pub fn run(a: CheckArgs) -> anyhow::Result<ExitCode> {
    let mut files = Vec::new();
    for p in &a.paths {
        collect(p, &mut files)?;
    }
    let mut bad = 0;
    for f in &files {
        match ScenarioFile::load(f) {
            Ok(s) => println!(
                "ok    {} ({}, {} robots)",
                f.display(),
                s.name,
                s.robots.len()
            ),
            Err(e) => {
                bad += 1;
                println!("error {e}");
            }
        }
    }
    println!("{} scenario files, {} with errors", files.len(), bad);
    Ok(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}
