//! `dynpush basestation --team A --refbox HOST:PORT`: connects to a RefBox (ours or the official
//! one) like a real team's base station, forwards its commands to the robots on
//! `dynpush/team/{team}/referee`, and sends the team's worldstate (MSLWMD schema) at 10 Hz, built
//! from the robots' shares merged into the team worldmodel. Reconnects when the link drops.
//! Answers queries on the referee key with the referee's current mode, for a robot that
//! starts while a game is on.

use std::process::ExitCode;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use dynpush::clock::Clock;
use dynpush::clock::TeamClock;
use dynpush::proto::refbox::{Framer, Message};
use dynpush::proto::team::TeamShare;
use dynpush::proto::{decode, encode, keys, seal_with, Envelope, Expect, Team};
use dynpush::refbox::BaseStation;
use serde_json::json;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use zenoh::Wait;

use crate::shell::args;
use crate::shell::multicast::{TeamBus, TeamNetArgs};
use crate::shell::{lock, shutdown_signal, zerr, ZenohArgs};

#[derive(Args, Debug)]
pub struct BasestationArgs {
    #[arg(long)]
    team: Team,
    /// The RefBox, host:port.
    #[arg(long, default_value = "127.0.0.1:28097")]
    refbox: String,
    /// Team name in the worldstate.
    #[arg(long, default_value = "dynpush")]
    name: String,
    /// Worldstate rate, Hz (the RefBox asks for at least 10).
    #[arg(long, default_value_t = 10.0, value_parser = args::rate_hz)]
    worldstate_hz: f64,
    /// Stop by itself after this many seconds.
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    #[command(flatten)]
    team_net: TeamNetArgs,
    #[command(flatten)]
    zenoh: ZenohArgs,
}

pub fn run(a: BasestationArgs) -> anyhow::Result<ExitCode> {
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let duration = async {
            match a.duration {
                Some(s) => tokio::time::sleep(Duration::from_secs_f64(s)).await,
                None => std::future::pending().await,
            }
        };
        let state = Arc::new(Mutex::new(BaseStation::default()));
        let r = tokio::select! {
            r = station(&a, state.clone()) => r,
            _ = shutdown_signal() => Ok(ExitCode::SUCCESS),
            _ = duration => Ok(ExitCode::SUCCESS),
        };
        // Last line: what the team channel said about the team's roles and returns.
        let summary = {
            let st = lock(&state);
            dynpush::summary::BaseStationSummary {
                basestation: a.team.as_str().to_string(),
                roles: st.agreement,
                rejoins: st.rejoins.rejoins.clone(),
            }
        };
        println!("{}", serde_json::to_string(&summary).unwrap_or_default());
        r
    })
}

async fn station(
    a: &BasestationArgs,
    station: Arc<Mutex<BaseStation>>,
) -> anyhow::Result<ExitCode> {
    let key = crate::shell::team_key::load(
        a.team_net.team_key_file.as_deref(),
        &format!("dynpush basestation {}", a.team),
    )?;
    let session = a.zenoh.open().await?;
    let clock = TeamClock;
    // The team's shares: on the team's multicast group (joined like a robot's), or zenoh.
    let _shares = match a.team_net.team_bus {
        TeamBus::Zenoh => {
            let (station, team) = (station.clone(), a.team);
            Some(
                session
                    .declare_subscriber(keys::team_share_all(a.team))
                    .callback(move |s| {
                        let id = keys::parse_robot(s.key_expr().as_str()).map(|(_, id)| id);
                        if let Ok(env) = decode::<TeamShare>(
                            &s.payload().to_bytes(),
                            Expect::team_at(team, clock.now_us()).with_key(key),
                        ) {
                            if id == Some(env.robot) {
                                lock(&station).hear(env.robot, env.seq, &env.body, clock.now_us());
                            }
                        }
                    })
                    .await
                    .map_err(zerr)?,
            )
        }
        TeamBus::Multicast => {
            let sock = a.team_net.group(a.team).receiver()?;
            let (station, team) = (station.clone(), a.team);
            // The base station only listens: the merge keeps each robot's newest share by its
            // stamp, and a datagram of another team or a bad frame never gets that far.
            tokio::spawn(async move {
                let mut buf = vec![0u8; 65_536];
                while let Ok((n, _)) = sock.recv_from(&mut buf).await {
                    let now = clock.now_us();
                    let expect = Expect::team_at(team, now).with_key(key);
                    if let Ok(env) = decode::<TeamShare>(&buf[..n], expect) {
                        lock(&station).hear(env.robot, env.seq, &env.body, now);
                    }
                }
            });
            None
        }
    };
    let referee_pub = session
        .declare_publisher(keys::team_referee(a.team))
        .await
        .map_err(zerr)?;
    let worldstate_pub = session
        .declare_publisher(keys::team_worldstate(a.team))
        .congestion_control(zenoh::qos::CongestionControl::Drop)
        .await
        .map_err(zerr)?;
    let seq = Arc::new(AtomicU32::new(0));
    // A robot that starts in the middle of a game asks for the referee's current mode (a
    // `get` on the referee key) instead of standing until the referee's next command: it is
    // told the last frame that set the mode (or the one that sent it off the field), stamped
    // and sealed now (the stored frame's own stamp would be too old for the robots' clock
    // check a minute later).
    let _current = {
        let (station, seq, team) = (station.clone(), seq.clone(), a.team);
        session
            .declare_queryable(keys::team_referee(a.team))
            .callback(move |q| {
                // The asking robot names itself (`?robot=3`): one the referee has off the
                // field is told that rather than the game's mode.
                let me = q.parameters().get("robot").and_then(|r| r.parse().ok());
                let frame = {
                    let st = lock(&station);
                    match me {
                        Some(me) => st.current_for(me).cloned(),
                        None => st.current().cloned(),
                    }
                };
                let Some(frame) = frame else {
                    return;
                };
                let n = seq.fetch_add(1, Ordering::Relaxed).wrapping_add(1);
                let env = Envelope::new(team, 0, n, clock.now_us(), frame);
                let bytes = seal_with(key.as_ref(), encode(&env));
                let _ = q.reply(q.key_expr().clone(), bytes).wait();
            })
            .await
            .map_err(zerr)?
    };
    let mut backoff = RECONNECT_FIRST;
    loop {
        let stream = match TcpStream::connect(&a.refbox).await {
            Ok(s) => s,
            Err(e) => {
                tracing::warn!("refbox {}: {e}; retrying in {backoff:?}", a.refbox);
                tokio::time::sleep(backoff).await;
                backoff = (backoff * 2).min(RECONNECT_MAX);
                continue;
            }
        };
        backoff = RECONNECT_FIRST;
        eprintln!("dynpush basestation {}: connected to {}", a.team, a.refbox);
        lock(&station).reconnected();
        let (mut rd, mut wr) = stream.into_split();
        let mut framer = Framer::default();
        let mut buf = vec![0u8; 8192];
        let mut tick = tokio::time::interval(Duration::from_secs_f64(1.0 / a.worldstate_hz));
        loop {
            tokio::select! {
                r = rd.read(&mut buf) => {
                    let n = match r { Ok(0) | Err(_) => break, Ok(n) => n };
                    for m in framer.push(&buf[..n]) {
                        let Ok(v) = m else {
                            tracing::warn!("refbox sent a bad frame: {m:?}");
                            continue;
                        };
                        let Ok(msg) = serde_json::from_value::<Message>(v.clone()) else {
                            tracing::warn!("refbox sent an unknown message: {v}");
                            continue;
                        };
                        let Some(frame) = lock(&station).on_message(&msg, clock.now_us()) else {
                            continue;
                        };
                        let n = seq.fetch_add(1, Ordering::Relaxed).wrapping_add(1);
                        let for_us = frame.for_us;
                        let env = Envelope::new(a.team, 0, n, clock.now_us(), frame);
                        let _ = referee_pub.put(seal_with(key.as_ref(), encode(&env))).await;
                        eprintln!("dynpush basestation {}: {} {}", a.team, msg.command.wire(), if for_us { "(ours)" } else { "(theirs)" });
                    }
                }
                _ = tick.tick() => {
                    lock(&station).sample_roles(clock.now_us(), 1.0 / a.worldstate_hz);
                    let ws = lock(&station).worldstate(&a.name, clock.now_us());
                    let mut bytes = serde_json::to_vec(&ws).context("worldstate JSON")?;
                    let _ = worldstate_pub.put(bytes.clone()).await;
                    bytes.push(0);
                    if wr.write_all(&bytes).await.is_err() {
                        break;
                    }
                }
            }
        }
        eprintln!(
            "{}",
            json!({"basestation": a.team.as_str(), "event": "refbox link lost; reconnecting"})
        );
        tokio::time::sleep(RECONNECT_FIRST).await;
    }
}

/// A lost or refused RefBox link is tried again after this, doubling up to `RECONNECT_MAX`: a
/// restarted emulator is back within a second or so, one that is down for good is asked every
/// few seconds, not hammered.
const RECONNECT_FIRST: Duration = Duration::from_millis(250);
const RECONNECT_MAX: Duration = Duration::from_secs(4);
