//! The motion task: the brain at 1 kHz on its own OS thread (DESIGN §3). It never waits on the
//! network: sensor frames, teammates' shares and presence changes arrive on a bounded lock-free
//! channel that it drains each tick; its command goes out through a latest-value `watch` and its
//! share through an unbounded queue, neither of which can block the sender.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use dynpush::brain::{Brain, BrainInputs, BrainStatus};
use dynpush::clock::Clock;
use dynpush::fusion::BallEstimate;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush::proto::team::TeamShare;
use dynpush::proto::RobotId;
use dynpush::rt::{set_realtime_priority, LoopStats, Pacer, TeamClock};
use tokio::sync::{mpsc, watch};

pub enum MotionInput {
    Vision(VisionFrame),
    Odometry(OdometryFrame),
    Share(RobotId, TeamShare),
    PeerGone(RobotId),
    Referee(dynpush::proto::refbox::RefereeFrame),
}

/// What the motion task last published about itself, for `status` and the worldmodel task.
#[derive(Debug, Clone, Default)]
pub struct MotionSnapshot {
    pub brain: Option<BrainStatus>,
    pub own_ball: Option<BallEstimate>,
    pub last_abort: Option<&'static str>,
    pub last_abort_us: Option<u64>,
    pub push_state: Option<&'static str>,
    pub loop_stats: LoopStats,
    pub last_cmd: RobotCommand,
    pub referee_stopped: bool,
    pub referee_mode: Option<dynpush::brain::RefereeMode>,
    pub signalling: bool,
}

pub struct MotionTask {
    pub stop: Arc<AtomicBool>,
    pub join: JoinHandle<LoopStats>,
}

pub struct MotionWiring {
    pub inputs: Receiver<MotionInput>,
    pub cmd: watch::Sender<RobotCommand>,
    pub share: mpsc::UnboundedSender<TeamShare>,
    pub snapshot: Arc<Mutex<MotionSnapshot>>,
    /// SCHED_FIFO priority for the motion thread (`None`: the default scheduler).
    pub rt_priority: Option<i32>,
}

/// Ticks between snapshot updates (20 Hz): enough for a person, cheap for the loop.
const SNAPSHOT_EVERY: u64 = 50;
const STATS_EVERY: u64 = 500;
/// How long a kick command is repeated (far below the kicker's 0.5 s recharge).
const KICK_HOLD_US: u64 = 20_000;

pub fn spawn(mut brain: Brain, w: MotionWiring) -> std::io::Result<MotionTask> {
    let stop = Arc::new(AtomicBool::new(false));
    let stop_flag = stop.clone();
    let join = std::thread::Builder::new()
        .name("motion".into())
        .spawn(move || {
            tighten_timer_slack();
            if let Some(p) = w.rt_priority {
                match set_realtime_priority(p) {
                    Ok(()) => tracing::info!(priority = p, "motion thread runs SCHED_FIFO"),
                    Err(e) => tracing::warn!(priority = p, "motion thread stays SCHED_OTHER: {e}"),
                }
            }
            let clock = TeamClock;
            let mut pacer = Pacer::new(Duration::from_millis(1));
            let (mut vision, mut odometry, mut team) = (Vec::new(), Vec::new(), Vec::new());
            let mut gone = Vec::new();
            let mut kick_hold: Option<(f64, u64)> = None;
            while !stop_flag.load(Ordering::Relaxed) {
                pacer.wait();
                let now = clock.now_us();
                while let Ok(m) = w.inputs.try_recv() {
                    match m {
                        MotionInput::Vision(f) => vision.push(f),
                        MotionInput::Odometry(f) => odometry.push(f),
                        MotionInput::Share(id, s) => team.push((id, s)),
                        MotionInput::PeerGone(id) => gone.push(id),
                        MotionInput::Referee(f) => {
                            brain.referee(clock.now_us(), f.command, f.for_us, f.robot_id)
                        }
                    }
                }
                for id in gone.drain(..) {
                    brain.peer_vanished(now, id);
                }
                let out = brain.tick(
                    now,
                    &BrainInputs {
                        vision: &vision,
                        odometry: &odometry,
                        team: &team,
                    },
                );
                vision.clear();
                odometry.clear();
                team.clear();
                // A kick is one tick's command in a latest-value stream: the publisher (and
                // the sim, which applies the newest command per step) may skip that tick. Hold
                // the effort for 20 ms; the kicker fires once per charge, so it kicks once.
                let mut cmd = out.cmd;
                if cmd.kick_effort > 0.0 {
                    kick_hold = Some((cmd.kick_effort, now + KICK_HOLD_US));
                } else if let Some((effort, until)) = kick_hold {
                    if now < until {
                        cmd.kick_effort = effort;
                    } else {
                        kick_hold = None;
                    }
                }
                w.cmd.send_replace(cmd);
                if let Some(s) = out.share {
                    // The receiver is gone only during shutdown.
                    let _ = w.share.send(s);
                }
                if pacer.ticks() % SNAPSHOT_EVERY == 0 {
                    if let Ok(mut snap) = w.snapshot.try_lock() {
                        let hs = brain
                            .passer
                            .as_ref()
                            .map(|p| &p.hs)
                            .or(brain.pusher.as_ref().map(|p| &p.hs));
                        // The loop's percentiles sort their samples: twice a second is plenty.
                        let loop_stats = if pacer.ticks() % STATS_EVERY == 0 {
                            pacer.stats()
                        } else {
                            LoopStats {
                                ticks: pacer.ticks(),
                                ..snap.loop_stats
                            }
                        };
                        *snap = MotionSnapshot {
                            brain: Some(brain.status(now)),
                            own_ball: brain.ball(now),
                            last_abort: hs.and_then(|h| h.last_abort),
                            last_abort_us: hs.and_then(|h| h.last_abort_us),
                            push_state: hs.map(|h| h.state.name()),
                            loop_stats,
                            last_cmd: out.cmd,
                            referee_stopped: brain.referee_stopped(),
                            referee_mode: Some(brain.referee),
                            signalling: now < brain.signal_until_us,
                        };
                    }
                }
            }
            pacer.stats()
        })?;
    Ok(MotionTask { stop, join })
}

/// Linux lets a thread ask for 1 ns of timer slack instead of the default 50 µs: the kernel then
/// does not defer our wake-ups to batch them with others'.
pub fn tighten_timer_slack() {
    #[cfg(target_os = "linux")]
    // SAFETY: PR_SET_TIMERSLACK takes an integer and only affects the calling thread.
    unsafe {
        libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong, 0, 0, 0);
    }
}
