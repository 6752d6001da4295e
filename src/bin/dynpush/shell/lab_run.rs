//! Running a lab run's shard from the command line (`eval`, `sweep`): its part file continued
//! where it stopped, the records run on every core, a progress bar on a terminal.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

use dynpush::lab::{run_indices, PartWriter, Record, RunSpec, Shard};
use dynpush::scenario::ScenarioFile;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// This build, as part files name it: the package version, the protocol version, and a hash of
/// the executable itself (parts of another build are not merged: their records may differ).
pub fn build_version() -> &'static str {
    static V: OnceLock<String> = OnceLock::new();
    V.get_or_init(|| {
        let exe = std::env::current_exe()
            .ok()
            .and_then(|p| std::fs::read(p).ok())
            .map_or_else(
                || "unknown".to_string(),
                |b| blake3::hash(&b).to_hex()[..12].to_string(),
            );
        format!(
            "dynpush {} (protocol {}, build {exe})",
            env!("CARGO_PKG_VERSION"),
            dynpush::proto::PROTOCOL_VERSION
        )
    })
}

/// done/total, rate and ETA on stderr; nothing when `quiet` or stderr is not a terminal.
pub fn progress(total: u64, done: u64, what: &str, quiet: bool) -> ProgressBar {
    let target = if quiet || !std::io::stderr().is_terminal() {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    let bar = ProgressBar::with_draw_target(Some(total), target);
    let template = format!("{{bar:40}} {{pos}}/{{len}} {what}, {{per_sec}}, ETA {{eta}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar.set_position(done);
    bar
}

/// What a shard's run left: every record of the shard (those from before a restart included),
/// where its part file is, how long this invocation took.
pub struct ShardRun {
    pub records: Vec<Record>,
    pub part: Option<std::path::PathBuf>,
    pub resumed: usize,
    pub wall_s: f64,
}

/// Runs `shard` of `spec`: with `out`, into its part file there (continued where a killed run
/// left it; each record appended and flushed as it ends), else in memory only.
pub fn run_shard(
    spec: &RunSpec,
    file: &ScenarioFile,
    shard: Shard,
    out: Option<&Path>,
    threads: usize,
    plot: bool,
    quiet: bool,
) -> anyhow::Result<ShardRun> {
    let started = Instant::now();
    let (mut writer, mut records) = match out {
        Some(dir) => {
            let (w, have) =
                PartWriter::open(dir, spec, shard).map_err(|e| crate::UsageError(e.to_string()))?;
            (Some(w), have)
        }
        None => (None, Vec::new()),
    };
    let resumed = records.len();
    let have: std::collections::BTreeSet<u64> = records.iter().map(Record::index).collect();
    let todo: Vec<u64> = shard
        .indices(spec.total())
        .filter(|i| !have.contains(i))
        .collect();
    let what = match spec.kind {
        dynpush::lab::RunKind::Drill { .. } => "trials",
        dynpush::lab::RunKind::Match { .. } => "games",
    };
    let bar = progress((todo.len() + resumed) as u64, resumed as u64, what, quiet);
    let mut failed: Option<anyhow::Error> = None;
    run_indices(spec, file, &todo, threads, plot || writer.is_some(), |r| {
        if let (Some(w), None) = (&mut writer, &failed) {
            if let Err(e) = w.append(&r) {
                failed = Some(e.into());
            }
        }
        bar.inc(1);
        records.push(r);
    });
    bar.finish_and_clear();
    if let Some(e) = failed {
        return Err(e);
    }
    Ok(ShardRun {
        records,
        part: writer.map(|w| w.path().to_path_buf()),
        resumed,
        wall_s: started.elapsed().as_secs_f64(),
    })
}
