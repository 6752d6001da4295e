//! `dynpush robot`: one process per robot (DESIGN §1). The brain runs at 1 kHz on the motion
//! thread; tokio tasks around it move sensor frames in, commands and shares out, keep the team
//! worldmodel, answer `status` and watch the teammates' presence tokens.

mod bus_state;
mod config;
pub mod motion_task;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::{sync_channel, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};

use anyhow::Context;
use clap::Args;
use dynpush::brain::Brain;
use dynpush::bus::{FaultInjector, Faults};
use dynpush::clock::{s_to_micros, Clock};
use dynpush::play::Planner;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush::proto::team::TeamShare;
use dynpush::proto::{decode, encode, keys, Envelope, Expect, RobotId, Team};
use dynpush::rt::TeamClock;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::{brain_config, RunOptions};
use serde_json::json;
use tokio::sync::{mpsc, watch};
use zenoh::qos::CongestionControl;
use zenoh::sample::SampleKind;

use self::bus_state::BusState;
use self::config::RobotConfigFile;
use self::motion_task::{MotionInput, MotionSnapshot, MotionWiring};
use crate::cmd_sim::parse_planner;
use crate::shell::{age_ms, key_robot_id, shutdown_signal, ZenohArgs};
use crate::UsageError;

#[derive(Args, Debug)]
pub struct RobotArgs {
    /// Team: A or B.
    #[arg(long, value_parser = parse_team)]
    team: Team,
    /// Shirt number.
    #[arg(long)]
    id: RobotId,
    /// Scenario the robot takes its field, parameters and role from.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Robot config file (TOML); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Scenario seed (must match the sim's to agree on ranged values).
    #[arg(long)]
    seed: Option<u64>,
    #[arg(long, value_parser = parse_planner)]
    planner: Option<Planner>,
    /// Team-bus share rate, Hz.
    #[arg(long)]
    share_hz: Option<f64>,
    /// Drop this fraction of outgoing team messages (seeded).
    #[arg(long)]
    loss: Option<f64>,
    /// Delay outgoing team messages by this many ms.
    #[arg(long)]
    delay_ms: Option<u64>,
    /// Run the motion thread under SCHED_FIFO at this priority (1..=99; needs root or
    /// CAP_SYS_NICE), as on a real robot. Default: the normal scheduler.
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    rt_priority: Option<i32>,
    /// Stand still until the referee's first START (a match with a RefBox); without it the
    /// robot plays at once (drills).
    #[arg(long)]
    wait_for_start: bool,
    /// Stop by itself after this many seconds (default: run until SIGINT/SIGTERM).
    #[arg(long)]
    duration: Option<f64>,
    #[command(flatten)]
    zenoh: ZenohArgs,
}

pub fn parse_team(s: &str) -> Result<Team, String> {
    Team::parse(s).ok_or_else(|| format!("unknown team `{s}` (expected A or B)"))
}

/// Bound of the queue into the motion task: 2 s of sensor frames; a full queue means the motion
/// task stalled, and frames are dropped (counted) rather than blocking zenoh's threads.
const INPUT_QUEUE: usize = 1024;

pub fn run(a: RobotArgs) -> anyhow::Result<ExitCode> {
    let file_cfg = match &a.config {
        Some(p) => RobotConfigFile::load(p).map_err(UsageError)?,
        None => RobotConfigFile::default(),
    };
    let scenario_path = a
        .scenario
        .clone()
        .or(file_cfg.scenario.clone())
        .ok_or_else(|| {
            UsageError("no scenario: give --scenario FILE or `scenario` in --config".into())
        })?;
    let planner = match (a.planner, &file_cfg.planner) {
        (Some(p), _) => p,
        (None, Some(s)) => parse_planner(s).map_err(UsageError)?,
        (None, None) => Planner::Dynpush,
    };
    let share_hz = a.share_hz.or(file_cfg.share_hz).unwrap_or(10.0);
    if !(1.0..=50.0).contains(&share_hz) {
        return Err(UsageError(format!("--share-hz {share_hz}: must be within 1..=50")).into());
    }
    let faults = Faults {
        loss: a.loss.or(file_cfg.loss).unwrap_or(0.0),
        delay_us: a.delay_ms.or(file_cfg.delay_ms).unwrap_or(0) * 1000,
    };
    if !(0.0..=1.0).contains(&faults.loss) {
        return Err(UsageError(format!("--loss {}: must be within 0..=1", faults.loss)).into());
    }
    let file = ScenarioFile::load(&scenario_path)?;
    let seed = a.seed.or(file_cfg.seed).unwrap_or(file.seed);
    let scn = file.resolve(seed);
    let Some((index, setup)) = scn
        .robots
        .iter()
        .enumerate()
        .find(|(_, r)| r.team == a.team && r.id == a.id)
    else {
        return Err(UsageError(format!(
            "scenario {} has no robot {}{}",
            scenario_path.display(),
            a.team,
            a.id
        ))
        .into());
    };
    let mut cfg = brain_config(
        &scn,
        setup,
        &RunOptions {
            planner,
            ..RunOptions::default()
        },
    );
    cfg.play.share_period_us = s_to_micros(1.0 / share_hz);
    let mut brain = Brain::new(cfg, setup.role.clone());
    if a.wait_for_start {
        brain.referee = dynpush::brain::RefereeMode::Stand;
    }
    let mut zenoh_args = a.zenoh.clone();
    if zenoh_args.zenoh.is_none() {
        zenoh_args.zenoh = file_cfg.zenoh.clone();
    }
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the tokio runtime")?;
    rt.block_on(daemon(Daemon {
        team: a.team,
        id: a.id,
        index,
        seed,
        brain,
        faults,
        duration_s: a.duration,
        rt_priority: a.rt_priority,
        zenoh: zenoh_args,
    }))
}

struct Daemon {
    team: Team,
    id: RobotId,
    index: usize,
    seed: u64,
    brain: Brain,
    faults: Faults,
    duration_s: Option<f64>,
    rt_priority: Option<i32>,
    zenoh: ZenohArgs,
}

pub fn zerr(e: zenoh::Error) -> anyhow::Error {
    anyhow::anyhow!("zenoh: {e}")
}

/// Hands a frame to the motion task without ever blocking the caller.
fn hand_over(tx: &SyncSender<MotionInput>, bus: &Mutex<BusState>, m: MotionInput) {
    if let Err(TrySendError::Full(_)) = tx.try_send(m) {
        if let Ok(mut b) = bus.lock() {
            b.input_overflow += 1;
        }
    }
}

async fn daemon(d: Daemon) -> anyhow::Result<ExitCode> {
    let name = format!("{}{}", d.team, d.id);
    let session = d.zenoh.open().await?;
    let clock = TeamClock;
    let bus = Arc::new(Mutex::new(BusState::new()));
    let snapshot = Arc::new(Mutex::new(MotionSnapshot::default()));
    let (in_tx, in_rx) = sync_channel::<MotionInput>(INPUT_QUEUE);
    let (cmd_tx, mut cmd_rx) = watch::channel(RobotCommand::HALT);
    let (share_tx, mut share_rx) = mpsc::unbounded_channel::<TeamShare>();
    let role_name = d.brain.role().name();
    let expect = Expect { team: Some(d.team) };

    // Sensor frames from the sim.
    let vision_sub = {
        let (tx, bus) = (in_tx.clone(), bus.clone());
        session
            .declare_subscriber(keys::sim_vision(d.team, d.id))
            .callback(
                move |s| match decode::<VisionFrame>(&s.payload().to_bytes(), expect) {
                    Ok(env) => {
                        if let Ok(mut b) = bus.lock() {
                            b.sensor_latency_ms
                                .add(age_ms(env.stamp_us, clock.now_us()));
                        }
                        hand_over(&tx, &bus, MotionInput::Vision(env.body));
                    }
                    Err(e) => bus.lock().map(|mut b| b.rejects.count(&e)).unwrap_or(()),
                },
            )
            .await
            .map_err(zerr)?
    };
    let odom_sub = {
        let (tx, bus) = (in_tx.clone(), bus.clone());
        session
            .declare_subscriber(keys::sim_odom(d.team, d.id))
            .callback(
                move |s| match decode::<OdometryFrame>(&s.payload().to_bytes(), expect) {
                    Ok(env) => {
                        if let Ok(mut b) = bus.lock() {
                            b.sensor_latency_ms
                                .add(age_ms(env.stamp_us, clock.now_us()));
                        }
                        hand_over(&tx, &bus, MotionInput::Odometry(env.body));
                    }
                    Err(e) => bus.lock().map(|mut b| b.rejects.count(&e)).unwrap_or(()),
                },
            )
            .await
            .map_err(zerr)?
    };
    // Teammates' shares: counted per peer by sequence number, merged into the team worldmodel
    // and handed to the brain.
    let share_sub = {
        let (tx, bus, own) = (in_tx.clone(), bus.clone(), d.id);
        session
            .declare_subscriber(format!("{}/team/{}/*/share", keys::PREFIX, d.team))
            .callback(move |s| {
                let key_id = key_robot_id(s.key_expr().as_str());
                let Ok(mut b) = bus.lock() else { return };
                match decode::<TeamShare>(&s.payload().to_bytes(), expect) {
                    Ok(env) if key_id != Some(env.robot) => b.rejects.count_kind("key_mismatch"),
                    Ok(env) if env.robot == own => {}
                    Ok(env) => {
                        let now = clock.now_us();
                        let peer = format!("{}{}", env.team, env.robot);
                        if b.tracker.observe(&peer, env.seq, age_ms(env.stamp_us, now)) {
                            b.world.hear(env.robot, &env.body, now);
                            drop(b);
                            hand_over(&tx, &bus, MotionInput::Share(env.robot, env.body));
                        }
                    }
                    Err(e) => b.rejects.count(&e),
                }
            })
            .await
            .map_err(zerr)?
    };
    // Presence: our token, and the teammates' tokens coming and going.
    let token = session
        .liveliness()
        .declare_token(keys::team_alive(d.team, d.id))
        .await
        .map_err(zerr)?;
    let alive_sub = {
        let (tx, bus, own) = (in_tx.clone(), bus.clone(), d.id);
        session
            .liveliness()
            .declare_subscriber(format!("{}/team/{}/*/alive", keys::PREFIX, d.team))
            .history(true)
            .callback(move |s| {
                let Some(id) = key_robot_id(s.key_expr().as_str()) else {
                    return;
                };
                if id == own {
                    return;
                }
                match s.kind() {
                    SampleKind::Delete => {
                        tracing::warn!(peer = id, "teammate vanished");
                        if let Ok(mut b) = bus.lock() {
                            b.peers_vanished += 1;
                            b.world.forget(id);
                        }
                        hand_over(&tx, &bus, MotionInput::PeerGone(id));
                    }
                    SampleKind::Put => tracing::info!(peer = id, "teammate present"),
                }
            })
            .await
            .map_err(zerr)?
    };
    // Referee commands from the base station.
    let referee_sub = {
        let (tx, bus) = (in_tx.clone(), bus.clone());
        session
            .declare_subscriber(keys::team_referee(d.team))
            .callback(move |s| {
                match decode::<dynpush::proto::refbox::RefereeFrame>(
                    &s.payload().to_bytes(),
                    expect,
                ) {
                    Ok(env) => hand_over(&tx, &bus, MotionInput::Referee(env.body)),
                    Err(e) => bus.lock().map(|mut b| b.rejects.count(&e)).unwrap_or(()),
                }
            })
            .await
            .map_err(zerr)?
    };
    drop(in_tx);

    let motion = motion_task::spawn(
        d.brain,
        MotionWiring {
            inputs: in_rx,
            cmd: cmd_tx,
            share: share_tx,
            snapshot: snapshot.clone(),
            rt_priority: d.rt_priority,
        },
    )
    .context("starting the motion thread")?;

    // Commands to the sim, latest value only; express: no batching delay on a 1 kHz stream.
    let cmd_pub = Arc::new(
        session
            .declare_publisher(keys::sim_cmd(d.team, d.id))
            .congestion_control(CongestionControl::Drop)
            .express(true)
            .await
            .map_err(zerr)?,
    );
    let (team, id) = (d.team, d.id);
    let cmd_task = {
        let cmd_pub = cmd_pub.clone();
        tokio::spawn(async move {
            let mut seq = 0u32;
            while cmd_rx.changed().await.is_ok() {
                let body = *cmd_rx.borrow_and_update();
                let bytes = encode(&Envelope::new(team, id, seq, clock.now_us(), body));
                seq = seq.wrapping_add(1);
                let _ = cmd_pub.put(bytes).await;
            }
        })
    };

    // Shares to the team, through the fault injector.
    let share_pub = Arc::new(
        session
            .declare_publisher(keys::team_share(d.team, d.id))
            .congestion_control(CongestionControl::Drop)
            .express(true)
            .await
            .map_err(zerr)?,
    );
    let share_task = {
        let bus = bus.clone();
        let mut faults = FaultInjector::new(d.faults, d.seed, d.index);
        tokio::spawn(async move {
            let mut seq = 0u32;
            while let Some(share) = share_rx.recv().await {
                let now = clock.now_us();
                let e = Envelope::new(team, id, seq, now, share);
                seq = seq.wrapping_add(1);
                let Some(at) = faults.schedule(now) else {
                    if let Ok(mut b) = bus.lock() {
                        b.injected_drops += 1;
                    }
                    continue;
                };
                let bytes = encode(&e);
                if let Ok(mut b) = bus.lock() {
                    b.sent += 1;
                    b.bytes_sent += bytes.len() as u64;
                }
                if at > now {
                    let p = share_pub.clone();
                    tokio::spawn(async move {
                        tokio::time::sleep(std::time::Duration::from_micros(at - now)).await;
                        let _ = p.put(bytes).await;
                    });
                } else {
                    let _ = share_pub.put(bytes).await;
                }
            }
        })
    };

    // `status`: what a person needs to see, as JSON.
    let status_key = keys::robot_status(d.team, d.id);
    let queryable = session.declare_queryable(&status_key).await.map_err(zerr)?;
    let status = {
        let (bus, snapshot, name) = (bus.clone(), snapshot.clone(), name.clone());
        move || -> serde_json::Value {
            let snap = snapshot.lock().map(|s| s.clone()).unwrap_or_default();
            let now = clock.now_us();
            let (report, world) = match bus.lock() {
                Ok(b) => (Some(b.report()), Some(b.world.view(snap.own_ball, now))),
                Err(_) => (None, None),
            };
            json!({
                "name": name,
                "team": team.as_str(),
                "id": id,
                "role": role_name,
                "rt_priority": d.rt_priority,
                "push_state": snap.push_state,
                "last_abort": snap.last_abort,
                "last_abort_us": snap.last_abort_us,
                "brain": snap.brain,
                "referee_stopped": snap.referee_stopped,
                "referee_mode": snap.referee_mode,
                "signalling": snap.signalling,
                "last_cmd": [snap.last_cmd.vx_mps, snap.last_cmd.vy_mps, snap.last_cmd.omega_radps],
                "team_world": world,
                "motion": snap.loop_stats,
                "bus": report,
                "t_us": now,
            })
        }
    };
    let status_task = {
        let status = status.clone();
        let key = status_key.clone();
        tokio::spawn(async move {
            while let Ok(q) = queryable.recv_async().await {
                let body = status().to_string();
                let _ = q.reply(&key, body).await;
            }
        })
    };

    eprintln!("dynpush robot {name}: up ({role_name})");
    match d.duration_s {
        Some(s) => {
            tokio::select! {
                _ = shutdown_signal() => {}
                _ = tokio::time::sleep(std::time::Duration::from_secs_f64(s.max(0.0))) => {}
            }
        }
        None => shutdown_signal().await,
    }

    // Shutdown: stop the motion thread, halt the robot, then undeclare and leave.
    motion
        .stop
        .store(true, std::sync::atomic::Ordering::Relaxed);
    let loop_stats = tokio::task::spawn_blocking(move || motion.join.join())
        .await
        .ok()
        .and_then(|r| r.ok())
        .unwrap_or_default();
    cmd_task.abort();
    let halt = encode(&Envelope::new(
        team,
        id,
        u32::MAX,
        clock.now_us(),
        RobotCommand::HALT,
    ));
    let _ = cmd_pub.put(halt).await;
    share_task.abort();
    status_task.abort();
    let mut final_status = status();
    final_status["motion"] = serde_json::to_value(loop_stats)?;
    drop(token);
    drop((vision_sub, odom_sub, share_sub, alive_sub, referee_sub));
    let _ = session.close().await;
    println!("{final_status}");
    Ok(ExitCode::SUCCESS)
}
