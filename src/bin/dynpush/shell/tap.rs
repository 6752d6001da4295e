//! A listener on the whole bus, for `dynpush record` and `dynpush view`: every zenoh key under
//! `dynpush/**`, the teams' multicast groups (shares travel there, not on zenoh), and the
//! `status` queryables polled. Each message comes out as its key, the time it was heard and
//! its payload, untouched; what it means is `dynpush::record::catalogue`'s business.

use std::net::Ipv4Addr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use clap::Args;
use dynpush::clock::TeamClock;
use dynpush::proto::team::TeamShare;
use dynpush::proto::{decode, keys, Expect, Team};
use tokio::sync::mpsc;

use super::multicast::{iface_addr, TeamGroup};
use super::{zerr, ZenohArgs};
use dynpush::clock::Clock;

/// `TEAM=GROUP:PORT`, a team's multicast group.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroupSpec {
    pub team: Team,
    pub group: Ipv4Addr,
    pub port: u16,
}

fn group_spec(s: &str) -> Result<GroupSpec, String> {
    let err = || format!("`{s}`: expected TEAM=GROUP:PORT, e.g. A=224.16.32.127:7450");
    let (team, rest) = s.split_once('=').ok_or_else(err)?;
    let (group, port) = rest.split_once(':').ok_or_else(err)?;
    Ok(GroupSpec {
        team: team.parse().map_err(|e: String| e)?,
        group: group.parse().map_err(|_| err())?,
        port: port.parse().map_err(|_| err())?,
    })
}

#[derive(Args, Debug, Clone)]
pub struct TapArgs {
    /// A team's multicast group to listen on, TEAM=GROUP:PORT (repeatable; default
    /// A=224.16.32.127:7450 and B=224.16.32.127:7451, the robots' defaults).
    #[arg(long = "group", value_parser = group_spec)]
    pub groups: Vec<GroupSpec>,
    /// Listen to zenoh only (the teams share on zenoh, `--team-bus zenoh`).
    #[arg(long)]
    pub no_multicast: bool,
    /// The interface to join the groups on.
    #[arg(long, default_value = "127.0.0.1", value_parser = iface_addr)]
    pub team_iface: Ipv4Addr,
    /// How often the robots' and the sim's `status` are asked for, Hz.
    #[arg(long, default_value_t = 2.0)]
    pub status_hz: f64,
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// One message off the bus.
#[derive(Debug, Clone)]
pub struct Tapped {
    pub key: String,
    /// When it was heard, team clock, nanoseconds.
    pub log_ns: u64,
    pub bytes: Vec<u8>,
}

/// The open tap; dropping it stops every listener.
pub struct Tap {
    _session: zenoh::Session,
    _subs: Vec<zenoh::pubsub::Subscriber<()>>,
    tasks: Vec<tokio::task::JoinHandle<()>>,
    /// Messages dropped because the consumer fell behind.
    pub dropped: Arc<AtomicU64>,
}

impl Drop for Tap {
    fn drop(&mut self) {
        for t in &self.tasks {
            t.abort();
        }
    }
}

fn now_ns() -> u64 {
    TeamClock.now_us() * 1000
}

/// Bound of the queue to the consumer: seconds of a whole match's traffic.
const QUEUE: usize = 1 << 16;

/// Opens the tap on the zenoh keys `keys` (the recorder: `dynpush/**`; the view only what it
/// draws, so a match's 10 kHz of commands and sensor frames never reach it), the teams' groups
/// and the statuses.
pub async fn open(a: &TapArgs, keys: &[&str]) -> anyhow::Result<(Tap, mpsc::Receiver<Tapped>)> {
    let session = a.zenoh.open().await?;
    let (tx, rx) = mpsc::channel::<Tapped>(QUEUE);
    let dropped = Arc::new(AtomicU64::new(0));
    let push = {
        let (tx, dropped) = (tx.clone(), dropped.clone());
        move |t: Tapped| {
            if tx.try_send(t).is_err() {
                dropped.fetch_add(1, Ordering::Relaxed);
            }
        }
    };
    let mut subs = Vec::new();
    for key in keys {
        let push = push.clone();
        subs.push(
            session
                .declare_subscriber(key.to_string())
                .callback(move |s| {
                    push(Tapped {
                        key: s.key_expr().as_str().to_owned(),
                        log_ns: now_ns(),
                        bytes: s.payload().to_bytes().into_owned(),
                    })
                })
                .await
                .map_err(zerr)?,
        );
    }
    let mut tasks = Vec::new();
    if !a.no_multicast {
        let groups = if a.groups.is_empty() {
            vec![
                GroupSpec {
                    team: Team::A,
                    group: Ipv4Addr::new(224, 16, 32, 127),
                    port: 7450,
                },
                GroupSpec {
                    team: Team::B,
                    group: Ipv4Addr::new(224, 16, 32, 127),
                    port: 7451,
                },
            ]
        } else {
            a.groups.clone()
        };
        for g in groups {
            let sock = TeamGroup {
                group: g.group,
                port: g.port,
                iface: a.team_iface,
            }
            .receiver()?;
            let push = push.clone();
            tasks.push(tokio::spawn(async move {
                let mut buf = vec![0u8; 65_536];
                while let Ok((n, _)) = sock.recv_from(&mut buf).await {
                    let bytes = &buf[..n];
                    // The datagram's key is the one the robot would use on zenoh; a datagram
                    // that does not decode is kept under the team's group key, so the record
                    // shows it was there.
                    let key = match decode::<TeamShare>(bytes, Expect::default()) {
                        Ok(env) if env.team == g.team => keys::team_share(g.team, env.robot),
                        _ => format!("dynpush/team/{}/group", g.team),
                    };
                    push(Tapped {
                        key,
                        log_ns: now_ns(),
                        bytes: bytes.to_vec(),
                    });
                }
            }));
        }
    }
    if a.status_hz > 0.0 {
        let session = session.clone();
        let period = std::time::Duration::from_secs_f64(1.0 / a.status_hz);
        tasks.push(tokio::spawn(async move {
            let mut tick = tokio::time::interval(period);
            loop {
                tick.tick().await;
                for sel in ["dynpush/team/*/*/status", "dynpush/sim/status"] {
                    let Ok(replies) = session
                        .get(sel)
                        .timeout(std::time::Duration::from_millis(500))
                        .await
                    else {
                        continue;
                    };
                    while let Ok(r) = replies.recv_async().await {
                        if let Ok(s) = r.result() {
                            push(Tapped {
                                key: s.key_expr().as_str().to_owned(),
                                log_ns: now_ns(),
                                bytes: s.payload().to_bytes().into_owned(),
                            });
                        }
                    }
                }
            }
        }));
    }
    Ok((
        Tap {
            _session: session,
            _subs: subs,
            tasks,
            dropped,
        },
        rx,
    ))
}
