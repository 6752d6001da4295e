//! `dynpush sweep SWEEP.toml`: a lab run over a grid of cells (world parameters, the field, what
//! each side plays, the loss), each cell split into shards. Locally it runs every cell's shards
//! (continuing where a stopped sweep left off) and prints the summary; for a cluster it lists
//! its tasks and runs one (`--task K`, an engine's array index), `dynpush merge` then builds the
//! summary from the parts.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Args;
use dynpush::lab::{
    axis_label, heat_map, summarize, sweep_report, RunSpec, Shard, Sweep, SweepReport, Timing,
    WholeRun,
};

use crate::cmd_eval::threads_or_cores;
use crate::shell::lab_run::{build_version, run_shard};
use crate::UsageError;

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// The sweep file (TOML): its base run and its axes.
    sweep: PathBuf,
    /// Where the cells' part files go (DIR/cell-C/part-I-of-N.jsonl).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print the tasks (cell and shard), one a line, and nothing else.
    #[arg(long, conflicts_with_all = ["task", "tasks"])]
    list: bool,
    /// Print how many tasks there are (an engine's array size).
    #[arg(long, conflicts_with = "task")]
    tasks: bool,
    /// Run task K only (0-based, as `--list` numbers them): one shard of one cell.
    #[arg(long, value_name = "K")]
    task: Option<u64>,
    /// Worker threads (default: every core). Results do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
    threads: Option<u64>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    /// Draw the sweep's heat map to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// The axes' labels of a sweep's cells, with their units.
pub fn axis_labels(cells: &[WholeRun]) -> Vec<String> {
    cells
        .first()
        .and_then(|c| c.spec.cell.as_ref())
        .map_or_else(Vec::new, |c| {
            c.values.iter().map(|(k, _)| axis_label(k)).collect()
        })
}

pub fn print_sweep(r: &SweepReport, json: bool) -> anyhow::Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(r)?);
        return Ok(());
    }
    println!("sweep {} ({}): {} cells", r.sweep, r.figure, r.cells.len());
    for c in &r.cells {
        let at: Vec<String> = c.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let pushes = c.pushes.as_ref().map_or(String::new(), |p| {
            let k = &p.keeper;
            let moved = k.target_moved_p50_s.map_or(String::new(), |s| {
                format!(", the keeper moving at p50 {s:.2} s")
            });
            format!(
                "; {} pushes tried {}, made {}, scored {}{moved}, in the path in time {} of {}",
                p.setup, p.tried, p.made, p.scored, k.in_time, k.pushes
            )
        });
        println!(
            "  cell {:>3} [{}]: {:+.3} ({:+.3} … {:+.3}) over {}{pushes}",
            c.index,
            at.join(", "),
            c.value,
            c.ci95[0],
            c.ci95[1],
            c.games_or_trials
        );
    }
    Ok(())
}

fn cell_dir(out: &Path, c: u64) -> PathBuf {
    out.join(format!("cell-{c:03}"))
}

pub fn run(a: SweepArgs) -> anyhow::Result<ExitCode> {
    let text = std::fs::read_to_string(&a.sweep)
        .map_err(|e| UsageError(format!("sweep {}: {e}", a.sweep.display())))?;
    let sweep =
        Sweep::parse(&text).map_err(|e| UsageError(format!("{}: {e}", a.sweep.display())))?;
    let base = a.sweep.parent().unwrap_or(Path::new("."));
    let scenario = base.join(&sweep.scenario_path);
    let scenario_text = std::fs::read_to_string(&scenario).map_err(|e| {
        UsageError(format!(
            "{}: scenario {}: {e}",
            a.sweep.display(),
            scenario.display()
        ))
    })?;
    let source = scenario.display().to_string();
    let cells: Vec<RunSpec> = (0..sweep.cell_count())
        .map(|c| sweep.cell(c, &source, &scenario_text, build_version()))
        .collect::<Result<_, _>>()
        .map_err(|e| UsageError(format!("{}: {e}", a.sweep.display())))?;
    let tasks = sweep.tasks();
    if a.tasks {
        println!("{}", tasks.len());
        return Ok(ExitCode::SUCCESS);
    }
    if a.list {
        for (k, (c, shard)) in tasks.iter().enumerate() {
            let at: Vec<String> = cells[*c as usize]
                .cell
                .iter()
                .flat_map(|cs| cs.values.iter().map(|(key, v)| format!("{key}={v}")))
                .collect();
            println!("{k} cell {c} shard {shard} {}", at.join(" "));
        }
        return Ok(ExitCode::SUCCESS);
    }
    let out = a
        .out
        .clone()
        .ok_or_else(|| UsageError("a sweep writes part files: give --out DIR".into()))?;
    let threads = threads_or_cores(a.threads);
    let run = |c: u64, shard: Shard| -> anyhow::Result<Vec<dynpush::lab::Record>> {
        let spec = &cells[c as usize];
        let file = spec.file()?;
        let dir = cell_dir(&out, c);
        Ok(run_shard(spec, &file, shard, Some(&dir), threads, false, a.json)?.records)
    };
    if let Some(k) = a.task {
        let &(c, shard) = tasks.get(k as usize).ok_or_else(|| {
            UsageError(format!(
                "--task {k}: the sweep has {} tasks (0..{})",
                tasks.len(),
                tasks.len()
            ))
        })?;
        let n = run(c, shard)?.len();
        let dir = cell_dir(&out, c).display().to_string();
        if a.json {
            println!(
                "{}",
                serde_json::json!({"task": k, "cell": c, "shard": shard.to_string(), "records": n, "dir": dir})
            );
        } else {
            println!("task {k}: cell {c} shard {shard}: {n} records in {dir}");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let mut reports = Vec::new();
    for (c, spec) in cells.iter().enumerate() {
        let mut records = Vec::new();
        let started = std::time::Instant::now();
        for shard in (0..sweep.shards).map(|index| Shard {
            index,
            count: sweep.shards,
        }) {
            records.extend(run(c as u64, shard)?);
        }
        let t = Timing {
            wall_s: started.elapsed().as_secs_f64(),
            threads,
        };
        reports.push((spec.clone(), summarize(spec, records, t)));
    }
    let labels = sweep.axes.iter().map(|x| x.label()).collect();
    let r = sweep_report(&format!("{} {}", sweep.name, sweep.hash), labels, &reports);
    if let Some(path) = &a.plot {
        std::fs::write(path, heat_map(&r))
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
    }
    print_sweep(&r, a.json)?;
    Ok(ExitCode::SUCCESS)
}
