//! `dynpush basestation --team A --refbox HOST:PORT`: connects to a RefBox (ours or the official
//! one) like a real team's base station, forwards its commands to the robots on
//! `dynpush/team/{team}/referee`, and sends the team's worldstate (MSLWMD schema) at 10 Hz, built
//! from the robots' shares merged into the team worldmodel. Reconnects when the link drops.

use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use anyhow::Context;
use clap::Args;
use dynpush::clock::Clock;
use dynpush::proto::refbox::{Command, Framer, Message, RefereeFrame, Worldstate, WsBall, WsRobot};
use dynpush::proto::team::TeamShare;
use dynpush::proto::{decode, encode, keys, Envelope, Expect, Team};
use dynpush::rt::TeamClock;
use dynpush::team::{TeamWorld, TeamWorldView};
use serde_json::json;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

use crate::daemon::{parse_team, zerr};
use crate::shell::{key_robot_id, shutdown_signal, ZenohArgs};

#[derive(Args, Debug)]
pub struct BasestationArgs {
    #[arg(long, value_parser = parse_team)]
    team: Team,
    /// The RefBox, host:port.
    #[arg(long, default_value = "127.0.0.1:28097")]
    refbox: String,
    /// Team name in the worldstate.
    #[arg(long, default_value = "dynpush")]
    name: String,
    /// Worldstate rate, Hz (the RefBox asks for at least 10).
    #[arg(long, default_value_t = 10.0)]
    worldstate_hz: f64,
    /// Stop by itself after this many seconds.
    #[arg(long)]
    duration: Option<f64>,
    #[command(flatten)]
    zenoh: ZenohArgs,
}

/// The MSL worldstate of a team from its merged worldmodel.
pub fn worldstate(team_name: &str, view: &TeamWorldView, shares: &[(u8, TeamShare)]) -> Worldstate {
    let robots = shares
        .iter()
        .map(|(id, s)| WsRobot {
            id: *id,
            pose: s.pose,
            target_pose: s.push.intercept.map_or(s.pose, |p| [p[0], p[1], s.pose[2]]),
            velocity: [s.vel[0], s.vel[1], 0.0],
            intention: format!("{:?}", s.role),
            battery_level: 100.0,
            ball_engaged: u8::from(s.ball.as_ref().is_some_and(|b| b.held)),
        })
        .collect();
    let balls = view
        .ball
        .iter()
        .map(|b| WsBall {
            position: [b.pos.x, b.pos.y, 0.0],
            velocity: [b.vel.x, b.vel.y, 0.0],
            confidence: (1.0 / (1.0 + 10.0 * b.pos_sigma_m)).clamp(0.0, 1.0),
        })
        .collect();
    Worldstate {
        kind: "worldstate".into(),
        team_name: team_name.to_string(),
        intention: "dynamic push".into(),
        robots,
        balls,
        obstacles: Vec::new(),
        age_ms: view.mates.iter().map(|m| m.age_ms).fold(0.0, f64::max),
    }
}

/// Which robot goes out for a REPAIR: the highest shirt number not in the push play, else the
/// highest.
pub fn repair_pick(shares: &std::collections::BTreeMap<u8, TeamShare>) -> Option<u8> {
    use dynpush::proto::team::RoleTag;
    shares
        .iter()
        .rev()
        .find(|(_, s)| s.role == RoleTag::Other)
        .or_else(|| shares.iter().next_back())
        .map(|(id, _)| *id)
}

/// What the base station knows of its team.
struct TeamPicture {
    world: TeamWorld,
    shares: std::collections::BTreeMap<u8, TeamShare>,
}

pub fn run(a: BasestationArgs) -> anyhow::Result<ExitCode> {
    if !(1.0..=50.0).contains(&a.worldstate_hz) {
        return Err(crate::UsageError(format!(
            "--worldstate-hz {}: within 1..=50",
            a.worldstate_hz
        ))
        .into());
    }
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let duration = async {
            match a.duration {
                Some(s) => tokio::time::sleep(Duration::from_secs_f64(s.max(0.0))).await,
                None => std::future::pending().await,
            }
        };
        tokio::select! {
            r = station(&a) => r,
            _ = shutdown_signal() => Ok(ExitCode::SUCCESS),
            _ = duration => Ok(ExitCode::SUCCESS),
        }
    })
}

async fn station(a: &BasestationArgs) -> anyhow::Result<ExitCode> {
    let session = a.zenoh.open().await?;
    let clock = TeamClock;
    let team = Arc::new(Mutex::new(TeamPicture {
        world: TeamWorld::default(),
        shares: Default::default(),
    }));
    let _shares = {
        let team = team.clone();
        let expect = Expect { team: Some(a.team) };
        session
            .declare_subscriber(format!("{}/team/{}/*/share", keys::PREFIX, a.team))
            .callback(move |s| {
                let id = key_robot_id(s.key_expr().as_str());
                if let Ok(env) = decode::<TeamShare>(&s.payload().to_bytes(), expect) {
                    if id == Some(env.robot) {
                        if let Ok(mut t) = team.lock() {
                            t.world.hear(env.robot, &env.body, clock.now_us());
                            t.shares.insert(env.robot, env.body);
                        }
                    }
                }
            })
            .await
            .map_err(zerr)?
    };
    let referee_pub = session
        .declare_publisher(keys::team_referee(a.team))
        .await
        .map_err(zerr)?;
    let mut seq = 0u32;
    loop {
        let stream = match TcpStream::connect(&a.refbox).await {
            Ok(s) => s,
            Err(e) => {
                tracing::warn!("refbox {}: {e}; retrying in 1 s", a.refbox);
                tokio::time::sleep(Duration::from_secs(1)).await;
                continue;
            }
        };
        eprintln!("dynpush basestation {}: connected to {}", a.team, a.refbox);
        let (mut rd, mut wr) = stream.into_split();
        let mut target: Option<String> = None;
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
                        if msg.command == Command::Welcome {
                            target = Some(msg.target_team.clone());
                            continue;
                        }
                        let for_us = msg.target_team.is_empty() || Some(&msg.target_team) == target.as_ref();
                        let robot_id = match (msg.command, msg.robot_id, for_us) {
                            // REPAIR names no robot on the wire: the team sends out its
                            // highest shirt number that is not in the push play.
                            (Command::Repair, None, true) => {
                                let t = team.lock().map_err(|_| anyhow::anyhow!("team lock poisoned"))?;
                                repair_pick(&t.shares)
                            }
                            (_, id, _) => id,
                        };
                        let frame = RefereeFrame { command: msg.command, for_us, robot_id };
                        seq = seq.wrapping_add(1);
                        let _ = referee_pub.put(encode(&Envelope::new(a.team, 0, seq, clock.now_us(), frame))).await;
                        eprintln!("dynpush basestation {}: {} {}", a.team, msg.command.wire(), if for_us { "(ours)" } else { "(theirs)" });
                    }
                }
                _ = tick.tick() => {
                    let ws = {
                        let t = team.lock().map_err(|_| anyhow::anyhow!("team lock poisoned"))?;
                        let now = clock.now_us();
                        let view = t.world.view(None, now);
                        let fresh: Vec<(u8, TeamShare)> = t.shares.iter()
                            .filter(|(id, _)| view.mates.iter().any(|m| m.id == **id))
                            .map(|(id, s)| (*id, s.clone())).collect();
                        worldstate(&a.name, &view, &fresh)
                    };
                    let mut bytes = serde_json::to_vec(&ws).context("worldstate JSON")?;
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
        tokio::time::sleep(Duration::from_millis(500)).await;
    }
}
