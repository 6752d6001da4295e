//! `dynpush record FILE.mcap`: every message of a running match (or drill) into an MCAP file
//! until SIGINT/SIGTERM, `--duration`, or the referee's END_GAME.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::record::catalogue::Kind;
use dynpush::record::recorder::Recorder;
use dynpush::record::spool::SpoolWriter;

use crate::shell::args;
use crate::shell::tap::{self, TapArgs};
use crate::shell::until_stopped;

#[derive(Args, Debug)]
pub struct RecordArgs {
    /// The MCAP file to write (replaced if it exists).
    file: PathBuf,
    /// Stop after this many seconds.
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    /// Stop a second after the referee's END_GAME.
    #[arg(long)]
    until_end_game: bool,
    #[command(flatten)]
    tap: TapArgs,
}

pub fn run(a: RecordArgs) -> anyhow::Result<ExitCode> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the tokio runtime")?;
    rt.block_on(record(a))
}

async fn record(a: RecordArgs) -> anyhow::Result<ExitCode> {
    let file =
        std::fs::File::create(&a.file).with_context(|| format!("creating {}", a.file.display()))?;
    let spool_path = a.file.with_extension("mcap.spool");
    let mut spool = SpoolWriter::create(&spool_path)
        .with_context(|| format!("creating {}", spool_path.display()))?;
    let (tap, mut rx) = tap::open(&a.tap, &["dynpush/**"]).await?;
    println!("dynpush record: ready, writing {}", a.file.display());
    let stopped = until_stopped(a.duration);
    tokio::pin!(stopped);
    let mut end_at: Option<tokio::time::Instant> = None;
    loop {
        let end_game = async {
            match end_at {
                Some(t) => tokio::time::sleep_until(t).await,
                None => std::future::pending().await,
            }
        };
        tokio::select! {
            m = rx.recv() => {
                let Some(m) = m else { break };
                if a.until_end_game && end_at.is_none() && Kind::of_key(&m.key) == Some(Kind::Referee) {
                    let over = Kind::Referee
                        .to_json(&m.bytes)
                        .is_ok_and(|j| j["body"]["command"] == "END_GAME");
                    if over {
                        end_at = Some(tokio::time::Instant::now() + std::time::Duration::from_secs(1));
                    }
                }
                spool.push(&m.key, m.log_ns, &m.bytes)?;
            }
            _ = &mut stopped => break,
            _ = end_game => break,
        }
    }
    // What is already queued belongs to the recording too.
    let dropped = tap.dropped.load(std::sync::atomic::Ordering::Relaxed);
    drop(tap);
    while let Ok(m) = rx.try_recv() {
        spool.push(&m.key, m.log_ns, &m.bytes)?;
    }
    // The match is over (or this recorder was stopped): now the CPU is free for the JSON.
    let mut rec = Recorder::new(std::io::BufWriter::new(file))?;
    let mut messages = spool.finish().context("reading the spool back")?;
    while let Some((key, log_ns, bytes)) = messages.next_message() {
        rec.record(&key, log_ns, &bytes)?;
    }
    drop(messages);
    let summary = rec.finish().context("finishing the recording")?;
    let s = dynpush::summary::RecordingSummary {
        file: a.file.display().to_string(),
        mcap: summary.mcap,
        rejected: summary.rejected,
        missed: summary.missed,
        dropped,
    };
    println!("{}", serde_json::to_string(&s)?);
    Ok(ExitCode::SUCCESS)
}
