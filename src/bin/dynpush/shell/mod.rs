//! What every real-time shell (sim server, robot daemon) shares: opening a zenoh session from
//! the command line's options, and waiting for SIGINT/SIGTERM.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
pub mod args;
pub mod lab_run;
pub mod msl_game;
pub mod msl_logs;
pub mod multicast;
pub mod proc_sample;
pub mod restart_at;
pub mod tap;
pub mod team_key;
pub mod web;
pub mod zenoh_acl;
pub mod zenoh_config;

pub use zenoh_config::{zenoh_config, EndpointOverrides};

#[derive(Args, Debug, Clone, Default)]
pub struct ZenohArgs {
    /// Zenoh config file (JSON5); default: the built-in loopback config
    /// (deploy/zenoh/loopback.json5: 127.0.0.1 only, multicast scouting off).
    #[arg(long, value_name = "CONFIG")]
    pub zenoh: Option<PathBuf>,
    /// Endpoint to listen on (replaces the config's list; repeatable), e.g. tcp/127.0.0.1:7447.
    #[arg(long, value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// Endpoint to connect to (replaces the config's list; repeatable).
    #[arg(long, value_name = "ENDPOINT")]
    pub connect: Vec<String>,
}

impl ZenohArgs {
    pub async fn open(&self) -> anyhow::Result<zenoh::Session> {
        let cfg = zenoh_config(
            self.zenoh.as_deref(),
            &EndpointOverrides {
                listen: self.listen.clone(),
                connect: self.connect.clone(),
            },
        )
        .map_err(|e| crate::UsageError(e.to_string()))?;
        zenoh::open(cfg)
            .await
            .map_err(|e| anyhow::anyhow!("{e}"))
            .context("opening the zenoh session")
    }
}

/// Zenoh's errors as `anyhow`'s, for the `?` of every shell.
pub fn zerr(e: zenoh::Error) -> anyhow::Error {
    anyhow::anyhow!("zenoh: {e}")
}

/// A shell's shared state, even after a thread panicked while holding it: the state itself is
/// counters and latest values, still good to serve, and one panic must not take every
/// connection down with a poisoned lock.
pub fn lock<T>(m: &std::sync::Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The clock a shell task polls a real-time thread's queues on: every millisecond (the loops'
/// period), a late wake not made up in a burst. The real-time threads only store, so they never
/// pay for waking a task (`dynpush::rt::LatestSlot` has the measurement).
pub fn poll_interval() -> tokio::time::Interval {
    let mut tick = tokio::time::interval(std::time::Duration::from_millis(1));
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    tick
}

/// Resolves on SIGINT or SIGTERM.
pub async fn shutdown_signal() {
    use tokio::signal::unix::{signal, SignalKind};
    let (Ok(mut int), Ok(mut term)) = (
        signal(SignalKind::interrupt()),
        signal(SignalKind::terminate()),
    ) else {
        // Without signal handlers a shell still stops on its duration or by SIGKILL.
        std::future::pending::<()>().await;
        return;
    };
    tokio::select! {
        _ = int.recv() => {}
        _ = term.recv() => {}
    }
}

/// Resolves on SIGINT or SIGTERM, or after `duration_s` when given: how every shell that runs
/// "until stopped or for so long" waits.
pub async fn until_stopped(duration_s: Option<f64>) {
    match duration_s {
        Some(s) => {
            tokio::select! {
                _ = shutdown_signal() => {}
                _ = tokio::time::sleep(std::time::Duration::from_secs_f64(s)) => {}
            }
        }
        None => shutdown_signal().await,
    }
}

/// Milliseconds between a sender's team-clock stamp and now (never negative).
pub fn age_ms(stamp_us: u64, now_us: u64) -> f64 {
    now_us.saturating_sub(stamp_us) as f64 * 1e-3
}
