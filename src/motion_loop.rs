//! The motion loop of a robot daemon (docs/src/architecture/overview.md): the brain at 1 kHz, fed from a queue that
//! never blocks its senders, handing its command, its share and a snapshot for `status` to a
//! sink. It is the daemon's loop itself, not a copy: the daemon runs it on its motion thread with
//! the wall clock, and `tests/drivers.rs` runs it with a manual clock against the lockstep
//! driver to show both give the brain the same inputs and get the same commands.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::team::TeamShare;
use serde::Serialize;

use crate::brain::{Brain, BrainInput, BrainStatus, Inbox, PlanView, RefereeMode};
use crate::clock::PaceClock;
use crate::clock::{Clock, Micros};
use crate::record::trace::TickRecord;
use crate::rt::{LoopStats, Pacer};
use crate::team::TeamWorldView;

/// Ticks between snapshots (20 Hz): enough for a person, cheap for the loop.
pub const SNAPSHOT_EVERY: u64 = 50;
/// Ticks between refreshes of the loop's percentiles, which sort their samples.
const STATS_EVERY: u64 = 500;

/// What the motion loop last published about itself, for `status`.
#[derive(Debug, Clone, Default, Serialize)]
pub struct MotionSnapshot {
    pub t_us: Micros,
    pub brain: Option<BrainStatus>,
    pub last_abort: Option<&'static str>,
    pub last_abort_us: Option<u64>,
    pub push_state: Option<&'static str>,
    pub loop_stats: LoopStats,
    pub last_cmd: RobotCommand,
    pub referee_mode: Option<RefereeMode>,
    pub signalling: bool,
    /// The team's merged worldmodel as this robot's brain holds it.
    pub team_world: Option<TeamWorldView>,
    /// Share of the run in each role (sampled at every snapshot; a team player's roles change).
    pub roles: std::collections::BTreeMap<&'static str, f64>,
    /// What the brain plans (goal, path, mu-field), for the view.
    pub plan: Option<PlanView>,
}

/// Where the loop's outputs go. Implementations must not block: the daemon's uses a
/// latest-value channel, an unbounded queue and `try_lock`.
pub trait MotionSink {
    fn command(&mut self, cmd: RobotCommand);
    fn share(&mut self, share: TeamShare);
    fn snapshot(&mut self, snap: MotionSnapshot);
    /// Whether the loop should record every tick (`trace`); off by default, since recording
    /// clones each input.
    fn tracing(&self) -> bool {
        false
    }
    /// One tick's record (only when `tracing`): what the brain took and gave.
    fn trace(&mut self, _tick: TickRecord) {}
}

/// Runs until `stop` is set; returns the loop's statistics.
pub fn run_motion_loop<P: PaceClock>(
    brain: &mut Brain,
    clock: &impl Clock,
    pacer: &mut Pacer<P>,
    inputs: &Receiver<BrainInput>,
    stop: &AtomicBool,
    sink: &mut impl MotionSink,
) -> LoopStats {
    let mut inbox = Inbox::default();
    let mut stats = LoopStats::default();
    let mut role_samples: std::collections::BTreeMap<&'static str, u64> = Default::default();
    let tracing = sink.tracing();
    let mut tick = 0u64;
    while !stop.load(Ordering::Relaxed) {
        pacer.wait();
        let now = clock.now_us();
        let mut taken = Vec::new();
        while let Ok(m) = inputs.try_recv() {
            if tracing {
                taken.push(m.clone());
            }
            inbox.push(m);
        }
        let out = inbox.tick(brain, now);
        sink.command(out.cmd);
        if tracing {
            sink.trace(TickRecord {
                tick,
                now_us: now,
                inputs: taken,
                cmd: out.cmd,
                share: out.share.clone(),
            });
        }
        tick += 1;
        if let Some(s) = out.share {
            sink.share(s);
        }
        let ticks = pacer.ticks();
        if ticks % SNAPSHOT_EVERY == 0 {
            stats = if ticks % STATS_EVERY == 0 {
                pacer.stats()
            } else {
                LoopStats { ticks, ..stats }
            };
            *role_samples.entry(brain.role_now()).or_default() += 1;
            let mut snap = snapshot(brain, now, out.cmd, stats);
            let all: u64 = role_samples.values().sum();
            snap.roles = role_samples
                .iter()
                .map(|(r, n)| (*r, *n as f64 / all as f64))
                .collect();
            sink.snapshot(snap);
        }
    }
    pacer.stats()
}

/// What `status` and the view read of a brain (built on the motion thread every
/// `SNAPSHOT_EVERY` ticks; `dynpush bench` times it).
pub fn snapshot(
    brain: &Brain,
    now: Micros,
    cmd: RobotCommand,
    loop_stats: LoopStats,
) -> MotionSnapshot {
    let hs = brain.handshake();
    MotionSnapshot {
        t_us: now,
        brain: Some(brain.status(now)),
        last_abort: hs.and_then(|h| h.last_abort),
        last_abort_us: hs.and_then(|h| h.last_abort_us),
        push_state: hs.map(|h| h.state.name()),
        loop_stats,
        last_cmd: cmd,
        referee_mode: Some(brain.referee_mode()),
        signalling: brain.signalling(now),
        team_world: Some(brain.team_view(now)),
        roles: Default::default(),
        plan: Some(brain.plan_view(now)),
    }
}
