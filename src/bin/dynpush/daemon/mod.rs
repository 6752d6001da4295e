//! `dynpush robot`: one process per robot (docs/src/architecture/overview.md). The brain runs at 1 kHz on the motion
//! thread (`dynpush::motion_loop::run_motion_loop`); tokio tasks around it move sensor frames in, commands
//! and shares out, answer `status` and watch the teammates' presence tokens. Everything a brain
//! decides with (the team merge, the kick hold, the referee's mode) lives in the brain itself,
//! so this shell only decodes, hands over and encodes.

mod bus_state;
mod config;
pub mod motion_task;
mod outbox;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::mpsc::{sync_channel, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};

use anyhow::Context;
use clap::Args;
use dynpush::brain::{Brain, BrainInput};
use dynpush::bus::{FaultInjector, Faults, PeerBook, Presence, Refused};
use dynpush::clock::TeamClock;
use dynpush::clock::{s_to_micros, Clock};
use dynpush::motion_loop::MotionSnapshot;
use dynpush::play::Planner;
use dynpush::proto::refbox::RefereeFrame;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush::proto::team::TeamShare;
use dynpush::proto::{decode, encode, keys, Envelope, Expect, Plausible, RobotId, Team, TeamKey};
use dynpush::record::trace::{BootSpec, TickRecord, TraceBatch, BATCH_BYTES, BATCH_TICKS};
use dynpush::scenario::ScenarioFile;
use serde::de::DeserializeOwned;
use serde_json::json;
use zenoh::qos::CongestionControl;
use zenoh::sample::SampleKind;

use self::bus_state::BusState;
use self::config::{Hardware, RobotConfigFile};
use self::motion_task::{MotionTask, MotionWiring};
use self::outbox::{Commands, OutboxIn, ShareOut, Shares};
use crate::shell::args::{self, FaultArgs};
use crate::shell::multicast::{TeamBus, TeamNetArgs};
use crate::shell::{age_ms, lock, until_stopped, zerr, ZenohArgs};
use crate::UsageError;

#[derive(Args, Debug)]
pub struct RobotArgs {
    /// Team: A or B.
    #[arg(long)]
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
    #[arg(long, value_enum)]
    planner: Option<Planner>,
    /// A robot in the `team` role plays without the depth pass + push (the lab's `nopush`).
    #[arg(long)]
    no_push: bool,
    /// Team-bus share rate, Hz.
    #[arg(long, value_parser = args::share_hz)]
    share_hz: Option<f64>,
    /// Faults injected into this robot's outgoing team messages (seeded).
    #[command(flatten)]
    faults: FaultArgs,
    /// Run the motion thread under SCHED_FIFO at this priority (1..=99; needs root or
    /// CAP_SYS_NICE), as on a real robot. Default: the normal scheduler.
    #[arg(long, value_parser = clap::value_parser!(i32).range(1..=99))]
    rt_priority: Option<i32>,
    /// Stand still until the referee's first START (a match with a RefBox); without it the
    /// robot plays at once (drills).
    #[arg(long)]
    wait_for_start: bool,
    /// Stop by itself after this many seconds (default: run until SIGINT/SIGTERM).
    #[arg(long, value_parser = args::duration_s)]
    duration: Option<f64>,
    /// Publish what the brain took and gave every tick on `dynpush/team/{t}/{id}/trace` (and
    /// what it was built from on `.../boot`), for `dynpush record` and `replay --rerun`. The
    /// robot waits up to 5 s for a listener before its first tick, so the trace is whole.
    #[arg(long)]
    trace: bool,
    /// Where the robot's hardware is: the sim server's keys, or a driver process's
    /// (`dynpush/hw/{team}/{id}/…`; docs/src/architecture/hardware.md). Default: sim.
    #[arg(long, value_enum)]
    hardware: Option<Hardware>,
    /// The robot's calibration file (TOML: camera offset and yaw, odometry scale, kicker table,
    /// limits; docs/src/guide/robot-config.md#calibration), applied to its frames and commands.
    #[arg(long)]
    calibration: Option<PathBuf>,
    #[command(flatten)]
    team_net: TeamNetArgs,
    #[command(flatten)]
    zenoh: ZenohArgs,
}

/// Bound of the queue into the motion task: 2 s of sensor frames; a full queue means the motion
/// task stalled, and frames are dropped (counted) rather than blocking zenoh's threads.
const INPUT_QUEUE: usize = 1024;

/// One robot's daemon, resolved from its flags, config file and scenario.
struct Daemon {
    team: Team,
    id: RobotId,
    index: usize,
    seed: u64,
    brain: Brain,
    faults: Faults,
    duration_s: Option<f64>,
    rt_priority: Option<i32>,
    team_net: TeamNetArgs,
    share_period_us: u64,
    zenoh: ZenohArgs,
    /// The team's key: shares and referee frames are sealed with it (`proto::seal`).
    key: Option<TeamKey>,
    /// What the brain was built from; published when tracing.
    boot: BootSpec,
    trace: bool,
    hardware: Hardware,
}

pub fn run(a: RobotArgs) -> anyhow::Result<ExitCode> {
    let d = resolve(a)?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .context("starting the tokio runtime")?;
    rt.block_on(daemon(d))
}

/// Flags over the config file over the defaults; the brain from the scenario.
fn resolve(a: RobotArgs) -> anyhow::Result<Daemon> {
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
    let planner = a.planner.or(file_cfg.planner).unwrap_or(Planner::Dynpush);
    let share_hz = a.share_hz.or(file_cfg.share_hz).unwrap_or(10.0);
    let faults = a.faults.faults(file_cfg.faults());
    let source = scenario_path.display().to_string();
    let text = std::fs::read_to_string(&scenario_path)
        .map_err(|e| dynpush::scenario::ScenarioError::io(&source, &e))?;
    let file = ScenarioFile::parse(&source, &text)?;
    let seed = a.seed.or(file_cfg.seed).unwrap_or(file.seed);
    if file.resolve(seed).robot(a.team, a.id).is_none() {
        return Err(
            UsageError(format!("scenario {source} has no robot {}{}", a.team, a.id)).into(),
        );
    }
    let calibration_toml = match a.calibration.as_ref().or(file_cfg.calibration.as_ref()) {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| UsageError(format!("calibration {}: {e}", path.display())))?;
            // Checked here, with the file's name, before the brain is built from it.
            dynpush::calibration::Calibration::parse(&path.display().to_string(), &text)
                .map_err(|e| UsageError(format!("calibration {e}")))?;
            tracing::info!(file = %path.display(), "calibration applied");
            Some(text)
        }
        None => None,
    };
    // The daemon's brain and a replay's are built by the same function from the same spec.
    let boot = BootSpec {
        team: a.team,
        id: a.id,
        scenario_source: source,
        scenario_toml: text,
        seed,
        planner,
        push_skill: !a.no_push,
        share_hz,
        wait_for_start: a.wait_for_start,
        calibration_toml,
    };
    let (index, brain) = boot.brain()?;
    let share_period_us = s_to_micros(1.0 / share_hz);
    let key = crate::shell::team_key::load(
        a.team_net.team_key_file.as_deref(),
        &format!("dynpush robot {}{}", a.team, a.id),
    )?;
    let mut zenoh = a.zenoh.clone();
    if zenoh.zenoh.is_none() {
        zenoh.zenoh = file_cfg.zenoh.clone();
    }
    Ok(Daemon {
        team: a.team,
        id: a.id,
        index,
        seed,
        brain,
        faults,
        duration_s: a.duration,
        rt_priority: a.rt_priority,
        team_net: a.team_net,
        share_period_us,
        zenoh,
        key,
        boot,
        trace: a.trace,
        hardware: a.hardware.or(file_cfg.hardware).unwrap_or_default(),
    })
}

/// Hands an input to the motion task without ever blocking the caller.
fn hand_over(tx: &SyncSender<BrainInput>, bus: &Mutex<BusState>, m: BrainInput) {
    if let Err(TrySendError::Full(_)) = tx.try_send(m) {
        if let Ok(mut b) = bus.lock() {
            b.input_overflow += 1;
        }
    }
}

/// What every subscription callback needs: where inputs go and where counters live.
#[derive(Clone)]
struct Wires {
    team: Team,
    id: RobotId,
    tx: SyncSender<BrainInput>,
    bus: Arc<Mutex<BusState>>,
    key: Option<TeamKey>,
}

impl Wires {
    /// A frame of the sim or the hardware (not sealed: they are not the team's).
    fn expect(&self) -> Expect {
        Expect::team_at(self.team, TeamClock.now_us())
    }

    /// A frame of the team (a share, a referee command): sealed with the team's key if it
    /// has one.
    fn expect_team(&self) -> Expect {
        self.expect().with_key(self.key)
    }

    /// A sensor frame decoded and handed to the motion task (a refused one counted by kind),
    /// its bus latency counted.
    fn sensor<T: DeserializeOwned + Plausible + 'static>(
        &self,
        wrap: fn(T) -> BrainInput,
    ) -> impl Fn(zenoh::sample::Sample) + Send + Sync + 'static {
        let w = self.clone();
        move |s| match decode::<T>(&s.payload().to_bytes(), w.expect()) {
            Ok(env) => {
                lock(&w.bus)
                    .sensor_latency_ms
                    .add(age_ms(env.stamp_us, TeamClock.now_us()));
                hand_over(&w.tx, &w.bus, wrap(env.body));
            }
            Err(e) => lock(&w.bus).rejects.count(&e),
        }
    }

    /// A teammate's share that passed its channel's checks: counted per peer by sequence
    /// number (a restarted sender's sequence begins again), handed to the brain, whose merge
    /// keeps the newest.
    fn take_share(
        &self,
        mut b: std::sync::MutexGuard<'_, BusState>,
        env: Envelope<TeamShare>,
        restarted: bool,
    ) {
        let peer = format!("{}{}", env.team, env.robot);
        if restarted {
            b.tracker.new_life(&peer);
        }
        let latency = age_ms(env.stamp_us, TeamClock.now_us());
        if b.tracker.observe(&peer, env.seq, latency) {
            drop(b);
            hand_over(&self.tx, &self.bus, BrainInput::Share(env.robot, env.body));
        }
    }

    /// A teammate's share: its sender must be the robot its key names; counted per peer by
    /// sequence number; handed to the brain, whose merge keeps the newest.
    fn share(&self) -> impl Fn(zenoh::sample::Sample) + Send + Sync + 'static {
        let w = self.clone();
        move |s| {
            let key_id = keys::parse_robot(s.key_expr().as_str()).map(|(_, id)| id);
            let mut b = lock(&w.bus);
            match decode::<TeamShare>(&s.payload().to_bytes(), w.expect_team()) {
                Ok(env) if key_id != Some(env.robot) => b.rejects.count_kind("key_mismatch"),
                Ok(env) if env.robot == w.id => {}
                Ok(env) => w.take_share(b, env, false),
                Err(e) => b.rejects.count(&e),
            }
        }
    }

    /// Teammates' presence tokens coming and going.
    fn presence(&self) -> impl Fn(zenoh::sample::Sample) + Send + Sync + 'static {
        let w = self.clone();
        move |s| {
            let Some((_, id)) = keys::parse_robot(s.key_expr().as_str()) else {
                return;
            };
            if id == w.id {
                return;
            }
            match s.kind() {
                SampleKind::Delete => {
                    tracing::warn!(peer = id, "teammate vanished");
                    lock(&w.bus).peers_vanished += 1;
                    hand_over(&w.tx, &w.bus, BrainInput::PeerGone(id));
                }
                SampleKind::Put => tracing::info!(peer = id, "teammate present"),
            }
        }
    }

    /// One datagram off the team's multicast group.
    fn datagram(&self, bytes: &[u8], src: std::net::SocketAddr, book: &mut PeerBook) {
        let now = TeamClock.now_us();
        let presence = {
            let mut b = lock(&self.bus);
            b.channel.datagrams_in += 1;
            b.channel.bytes_in += bytes.len() as u64;
            let env = match decode::<TeamShare>(bytes, self.expect_team()) {
                Ok(env) => env,
                Err(e) => return b.rejects.count(&e),
            };
            let presence = match book.admit(env.robot, env.seq, env.stamp_us, src, now) {
                Ok(p) => p,
                Err(Refused::Own) => return,
                Err(r) => return b.rejects.count_kind(r.kind()),
            };
            b.give_up_ms = book
                .give_up_us()
                .into_iter()
                .map(|(id, us)| (id, us / 1_000))
                .collect();
            self.take_share(b, env, matches!(presence, Some(Presence::Restarted(_))));
            presence
        };
        if let Some(p) = presence {
            self.presence_change(p, book);
        }
    }

    fn presence_change(&self, p: Presence, book: &PeerBook) {
        let mut b = lock(&self.bus);
        b.present = book.present();
        match p {
            Presence::Joined(id) | Presence::Restarted(id) => {
                b.channel.joins += 1;
                tracing::info!(peer = id, "teammate on the team channel");
            }
            Presence::Left(id) => {
                b.channel.leaves += 1;
                b.peers_vanished += 1;
                drop(b);
                tracing::warn!(peer = id, "teammate silent on the team channel: gone");
                hand_over(&self.tx, &self.bus, BrainInput::PeerGone(id));
            }
        }
    }

    /// The base station's referee commands, sealed with the team's key if it has one. Each
    /// must be stamped later than the last one taken: a genuine frame sent again (a stranger
    /// replaying an old STOP or START) is refused. A restarted base station stamps on the
    /// team clock, which went on, so it is heard at once.
    fn referee(&self) -> impl Fn(zenoh::sample::Sample) + Send + Sync + 'static {
        let w = self.clone();
        move |s| w.referee_frame(&s.payload().to_bytes(), false)
    }

    /// A referee frame decoded and handed to the brain; one not later than the last taken is
    /// a replay, refused and counted. `asked`: the base station's answer to this robot's
    /// question at start (`catch_up_referee`); one older than a frame already heard is no
    /// replay but the live frame overtaking it, and is dropped uncounted.
    fn referee_frame(&self, bytes: &[u8], asked: bool) {
        let mut b = lock(&self.bus);
        match decode::<RefereeFrame>(bytes, self.expect_team()) {
            Ok(env) if env.stamp_us <= b.last_referee_stamp_us => {
                if !asked {
                    b.rejects.count_kind("referee_replayed")
                }
            }
            Ok(env) => {
                b.last_referee_stamp_us = env.stamp_us;
                if asked {
                    b.referee_caught_up += 1;
                }
                drop(b);
                hand_over(&self.tx, &self.bus, BrainInput::Referee(env.body));
            }
            Err(e) => b.rejects.count(&e),
        }
    }
}

async fn daemon(d: Daemon) -> anyhow::Result<ExitCode> {
    let (team, id) = (d.team, d.id);
    let name = format!("{team}{id}");
    let session = d.zenoh.open().await?;
    let bus = Arc::new(Mutex::new(BusState::new()));
    let snapshot = Arc::new(Mutex::new(MotionSnapshot::default()));
    let (in_tx, in_rx) = sync_channel::<BrainInput>(INPUT_QUEUE);
    let cmd_slot = Arc::new(dynpush::rt::LatestSlot::new());
    let (share_tx, share_rx) = std::sync::mpsc::channel::<TeamShare>();
    let role_name = d.brain.role().name();
    let w = Wires {
        team,
        id,
        tx: in_tx,
        bus: bus.clone(),
        key: d.key,
    };

    let [vision_key, odom_key, cmd_key] = d.hardware.keys(team, id);
    tracing::info!(vision = %vision_key, odometry = %odom_key, commands = %cmd_key, "hardware");
    let subscribers = vec![
        session
            .declare_subscriber(vision_key)
            .callback(w.sensor::<VisionFrame>(BrainInput::Vision))
            .await
            .map_err(zerr)?,
        session
            .declare_subscriber(odom_key)
            .callback(w.sensor::<OdometryFrame>(BrainInput::Odometry))
            .await
            .map_err(zerr)?,
        session
            .declare_subscriber(keys::team_referee(team))
            .callback(w.referee())
            .await
            .map_err(zerr)?,
    ];
    let referee_catch_up = tokio::spawn(catch_up_referee(session.clone(), w.clone()));
    let (team_in, share_out) = open_team_channel(&session, &d, &w).await?;
    let token = session
        .liveliness()
        .declare_token(keys::team_alive(team, id))
        .await
        .map_err(zerr)?;
    let alive_sub = session
        .liveliness()
        .declare_subscriber(keys::team_alive_all(team))
        .history(true)
        .callback(w.presence())
        .await
        .map_err(zerr)?;
    drop(w);

    let (trace_tx, trace_task) = if d.trace {
        let (tx, rx) = std::sync::mpsc::channel::<TickRecord>();
        let task = start_trace(&session, &d.boot, rx).await?;
        (Some(tx), Some(task))
    } else {
        (None, None)
    };
    let motion = motion_task::spawn(
        d.brain,
        MotionWiring {
            inputs: in_rx,
            out: OutboxIn {
                cmd: cmd_slot.clone(),
                share: share_tx,
            },
            snapshot: snapshot.clone(),
            rt_priority: d.rt_priority,
            trace: trace_tx,
        },
    )
    .context("starting the motion thread")?;
    let plan_task = tokio::spawn(publish_plans(
        session
            .declare_publisher(keys::robot_plan(team, id))
            .congestion_control(CongestionControl::Drop)
            .await
            .map_err(zerr)?,
        snapshot.clone(),
    ));

    // Commands to the sim, latest value only; express: no batching delay on a 1 kHz stream.
    let cmd_pub = Arc::new(
        session
            .declare_publisher(cmd_key)
            .congestion_control(CongestionControl::Drop)
            .express(true)
            .await
            .map_err(zerr)?,
    );
    let outbox_task = tokio::spawn(outbox::run(
        cmd_slot.clone(),
        Commands {
            team,
            id,
            publisher: cmd_pub.clone(),
            seq: 0,
        },
        share_rx,
        Shares {
            team,
            id,
            out: share_out,
            faults: FaultInjector::new(d.faults, d.seed, d.index),
            bus: bus.clone(),
            seq: 0,
            key: d.key,
        },
    ));
    // This robot's latest share as JSON, with the team channel's counters, for a person
    // with zenoh-cli (`zenoh get -s 'dynpush/team/A/*/share'`): the wire format is bincode.
    let share_query_task = {
        let bus = bus.clone();
        answer(&session, keys::team_share(team, id), move || {
            let b = lock(&bus);
            json!({
                "seq": b.latest_share.as_ref().map(|(seq, _)| *seq),
                "share": b.latest_share.as_ref().map(|(_, s)| s),
                "team_channel": b.channel,
                "present": b.present,
            })
        })
        .await?
    };
    // `status`: what a person needs to see, as JSON.
    let status = {
        let (bus, snapshot, name) = (bus.clone(), snapshot.clone(), name.clone());
        let rt_priority = d.rt_priority;
        let slot = cmd_slot.clone();
        let key_id = d.key.map(|k| k.id_hex());
        move || {
            let mut s = status_json(&name, team, id, role_name, rt_priority, &bus, &snapshot);
            // Commands the motion thread dropped because the outbox held the slot that instant.
            s["cmd_handoff_busy"] = slot.busy().into();
            // Which key seals the team's frames (its public id; null: none).
            s["team_key"] = key_id.clone().into();
            s
        }
    };
    let status_task = answer(&session, keys::robot_status(team, id), status.clone()).await?;

    eprintln!("dynpush robot {name}: up ({role_name})");
    until_stopped(d.duration_s).await;

    // Shutdown: stop the motion thread, halt the robot, then undeclare and leave.
    let loop_stats = stop_motion(motion).await;
    plan_task.abort();
    if let Some(t) = trace_task {
        // The motion thread has dropped its sender: the task sends what is left and ends.
        let _ = t.await;
    }
    outbox_task.abort();
    let halt = encode(&Envelope::new(
        team,
        id,
        u32::MAX,
        TeamClock.now_us(),
        RobotCommand::HALT,
    ));
    let _ = cmd_pub.put(halt).await;
    share_query_task.abort();
    referee_catch_up.abort();
    status_task.abort();
    team_in.close().await;
    let mut final_status = status();
    final_status["motion"] = serde_json::to_value(loop_stats)?;
    drop(token);
    drop((subscribers, alive_sub));
    let _ = session.close().await;
    println!("{final_status}");
    Ok(ExitCode::SUCCESS)
}

/// The trace's publisher, once someone listens (≤ 5 s), the boot record, then a task that
/// sends the motion loop's ticks in batches until the loop ends. Nothing is dropped: the bus's
/// back-pressure blocks this task, never the motion thread (its queue is unbounded, and it
/// wakes nobody: this task polls it every millisecond, `shell::poll_interval`).
async fn start_trace(
    session: &zenoh::Session,
    boot: &BootSpec,
    rx: std::sync::mpsc::Receiver<TickRecord>,
) -> anyhow::Result<tokio::task::JoinHandle<()>> {
    let (team, id) = (boot.team, boot.id);
    let publisher = session
        .declare_publisher(keys::robot_trace(team, id))
        .congestion_control(CongestionControl::Block)
        .await
        .map_err(zerr)?;
    let boot_pub = session
        .declare_publisher(keys::robot_boot(team, id))
        .congestion_control(CongestionControl::Block)
        .await
        .map_err(zerr)?;
    let deadline = tokio::time::Instant::now() + std::time::Duration::from_secs(5);
    loop {
        let trace_heard = publisher.matching_status().await.map_err(zerr)?.matching();
        let boot_heard = boot_pub.matching_status().await.map_err(zerr)?.matching();
        if trace_heard && boot_heard {
            break;
        }
        if tokio::time::Instant::now() > deadline {
            tracing::warn!("nobody listens to the trace of {team}{id}: tracing anyway");
            break;
        }
        tokio::time::sleep(std::time::Duration::from_millis(20)).await;
    }
    let env = Envelope::new(team, id, 0, TeamClock.now_us(), boot.clone());
    boot_pub.put(encode(&env)).await.map_err(zerr)?;
    Ok(tokio::spawn(async move {
        let mut seq = 0u32;
        let mut batch = TraceBatch::default();
        let mut bytes = 0usize;
        let mut tick = crate::shell::poll_interval();
        loop {
            tick.tick().await;
            let end = loop {
                match rx.try_recv() {
                    Ok(t) => {
                        bytes += t.approx_bytes();
                        batch.ticks.push(t);
                    }
                    Err(std::sync::mpsc::TryRecvError::Empty) => break false,
                    Err(std::sync::mpsc::TryRecvError::Disconnected) => break true,
                }
                if batch.ticks.len() >= BATCH_TICKS || bytes >= BATCH_BYTES {
                    let body = std::mem::take(&mut batch);
                    let env = Envelope::new(team, id, seq, TeamClock.now_us(), body);
                    seq = seq.wrapping_add(1);
                    bytes = 0;
                    let _ = publisher.put(encode(&env)).await;
                }
            };
            if end {
                if !batch.ticks.is_empty() {
                    let env = Envelope::new(team, id, seq, TeamClock.now_us(), batch);
                    let _ = publisher.put(encode(&env)).await;
                }
                return;
            }
        }
    }))
}

/// The brain's plan (goal, path, mu-field) and pose as JSON at 10 Hz, for the view.
async fn publish_plans(
    publisher: zenoh::pubsub::Publisher<'static>,
    snapshot: Arc<Mutex<MotionSnapshot>>,
) {
    let mut tick = tokio::time::interval(std::time::Duration::from_millis(100));
    loop {
        tick.tick().await;
        let body = {
            let s = lock(&snapshot);
            json!({ "t_us": s.t_us, "plan": s.plan, "pose": s.brain.as_ref().map(|b| b.pose) })
        };
        let _ = publisher.put(body.to_string()).await;
    }
}

/// Where teammates' shares come in: a zenoh subscriber, or the receive task on the group.
enum TeamIn {
    Zenoh(zenoh::pubsub::Subscriber<()>),
    Multicast(tokio::task::JoinHandle<()>),
}

impl TeamIn {
    async fn close(self) {
        match self {
            TeamIn::Zenoh(sub) => {
                let _ = sub.undeclare().await;
            }
            TeamIn::Multicast(task) => task.abort(),
        }
    }
}

/// The team channel (issue 11): the team's multicast group (`receive_multicast`, one socket to
/// send from), or the zenoh share keys.
async fn open_team_channel(
    session: &zenoh::Session,
    d: &Daemon,
    w: &Wires,
) -> anyhow::Result<(TeamIn, ShareOut)> {
    let (team, id) = (d.team, d.id);
    Ok(match d.team_net.team_bus {
        TeamBus::Zenoh => {
            let sub = session
                .declare_subscriber(keys::team_share_all(team))
                .callback(w.share())
                .await
                .map_err(zerr)?;
            let publisher = session
                .declare_publisher(keys::team_share(team, id))
                .congestion_control(CongestionControl::Drop)
                .express(true)
                .await
                .map_err(zerr)?;
            (TeamIn::Zenoh(sub), ShareOut::Zenoh(Arc::new(publisher)))
        }
        TeamBus::Multicast => {
            let group = d.team_net.group(team);
            let book = PeerBook::new(id, d.share_period_us, d.team_net.silent_periods)
                .sealed(w.key.is_some());
            let rx = tokio::spawn(receive_multicast(
                w.clone(),
                group.receiver()?,
                book,
                d.share_period_us,
            ));
            let out = ShareOut::Multicast(Arc::new(group.sender()?), group);
            (TeamIn::Multicast(rx), out)
        }
    })
}

/// A queryable on `key` answering `body()` as JSON, until aborted.
async fn answer(
    session: &zenoh::Session,
    key: String,
    body: impl Fn() -> serde_json::Value + Send + 'static,
) -> anyhow::Result<tokio::task::JoinHandle<()>> {
    let queryable = session.declare_queryable(&key).await.map_err(zerr)?;
    Ok(tokio::spawn(async move {
        while let Ok(q) = queryable.recv_async().await {
            let _ = q.reply(&key, body().to_string()).await;
        }
    }))
}

/// A robot that starts in the middle of a game (restarted by hand, or late) asks its base
/// station once for the referee's current mode, after its referee subscriber is up so that
/// nothing falls between the two. It asks as soon as zenoh sees the base station's answer
/// declared (a querier's matching status: right after `open` the links to the other
/// processes may not be up yet); without an answer (nothing said yet) it waits for the
/// referee's next frame as always.
async fn catch_up_referee(session: zenoh::Session, w: Wires) {
    let Ok(querier) = session
        .declare_querier(keys::team_referee(w.team))
        .timeout(std::time::Duration::from_secs(2))
        .await
    else {
        return;
    };
    let Ok(matching) = querier.matching_listener().await else {
        return;
    };
    if !querier.matching_status().await.is_ok_and(|m| m.matching()) {
        loop {
            match matching.recv_async().await {
                Ok(m) if m.matching() => break,
                Ok(_) => continue,
                Err(_) => return,
            }
        }
    }
    let Ok(replies) = querier.get().parameters(format!("robot={}", w.id)).await else {
        return;
    };
    while let Ok(reply) = replies.recv_async().await {
        if let Ok(sample) = reply.result() {
            w.referee_frame(&sample.payload().to_bytes(), true);
        }
    }
}

async fn stop_motion(motion: MotionTask) -> dynpush::rt::LoopStats {
    motion
        .stop
        .store(true, std::sync::atomic::Ordering::Relaxed);
    tokio::task::spawn_blocking(move || motion.join.join())
        .await
        .ok()
        .and_then(|r| r.ok())
        .unwrap_or_default()
}

/// The team's multicast group, read as fast as datagrams come: each decoded and checked
/// (`proto::decode`, then the peer book: own, replayed, impostor), counted per peer, handed to
/// the brain; once a share period, teammates silent for too long are handed over as gone.
async fn receive_multicast(
    w: Wires,
    sock: tokio::net::UdpSocket,
    mut book: PeerBook,
    period_us: u64,
) {
    let mut buf = vec![0u8; 65_536];
    let mut tick = tokio::time::interval(std::time::Duration::from_micros(period_us));
    loop {
        tokio::select! {
            r = sock.recv_from(&mut buf) => {
                let Ok((n, src)) = r else { continue };
                w.datagram(&buf[..n], src, &mut book);
            }
            _ = tick.tick() => {
                for p in book.expire(TeamClock.now_us()) {
                    w.presence_change(p, &book);
                }
            }
        }
    }
}

fn status_json(
    name: &str,
    team: Team,
    id: RobotId,
    role: &str,
    rt_priority: Option<i32>,
    bus: &Mutex<BusState>,
    snapshot: &Mutex<MotionSnapshot>,
) -> serde_json::Value {
    let snap = snapshot.lock().map(|s| s.clone()).unwrap_or_default();
    let report = bus.lock().ok().map(|b| b.report());
    json!({
        "name": name,
        "team": team.as_str(),
        "id": id,
        "role": role,
        "rt_priority": rt_priority,
        "push_state": snap.push_state,
        "last_abort": snap.last_abort,
        "last_abort_us": snap.last_abort_us,
        "brain": snap.brain,
        "referee_stopped": snap.referee_mode.is_some_and(|m| m != dynpush::brain::RefereeMode::Play),
        "referee_mode": snap.referee_mode,
        "signalling": snap.signalling,
        "last_cmd": [snap.last_cmd.vx_mps, snap.last_cmd.vy_mps, snap.last_cmd.omega_radps],
        "team_world": snap.team_world,
        "motion": snap.loop_stats,
        "roles": snap.roles,
        "bus": report,
        "t_us": TeamClock.now_us(),
    })
}
