//! `dynpush record FILE.mcap`: every message of a running match (or drill) into an MCAP file
//! until SIGINT/SIGTERM, `--duration`, or the referee's END_GAME.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use dynpush::record::catalogue::Kind;
use dynpush::record::recorder::Recorder;

use crate::shell::args;
use crate::shell::shutdown_signal;
use crate::shell::tap::{self, TapArgs};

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
    let mut rec = Recorder::new(std::io::BufWriter::new(file))?;
    let (tap, mut rx) = tap::open(&a.tap).await?;
    println!("dynpush record: ready, writing {}", a.file.display());
    let stop_after = async {
        match a.duration {
            Some(s) => tokio::time::sleep(std::time::Duration::from_secs_f64(s)).await,
            None => std::future::pending().await,
        }
    };
    tokio::pin!(stop_after);
    let signal = shutdown_signal();
    tokio::pin!(signal);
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
                rec.record(&m.key, m.log_ns, &m.bytes)?;
            }
            _ = &mut stop_after => break,
            _ = &mut signal => break,
            _ = end_game => break,
        }
    }
    // What is already queued belongs to the recording too.
    let dropped = tap.dropped.load(std::sync::atomic::Ordering::Relaxed);
    drop(tap);
    while let Ok(m) = rx.try_recv() {
        rec.record(&m.key, m.log_ns, &m.bytes)?;
    }
    let summary = rec.finish().context("finishing the recording")?;
    let mut v = serde_json::to_value(&summary)?;
    v["file"] = a.file.display().to_string().into();
    v["dropped"] = dropped.into();
    println!("{v}");
    Ok(ExitCode::SUCCESS)
}
