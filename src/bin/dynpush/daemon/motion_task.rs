//! The motion thread: `dynpush::motion_loop::run_motion_loop` (the brain at 1 kHz, docs/src/architecture/overview.md) on its own
//! OS thread with the wall clock. It never waits on the network: its inputs arrive on a bounded
//! queue that it drains each tick; its command goes out through a latest-value slot, its share
//! and its trace through unbounded std queues and its snapshot through `try_lock`: none of which
//! can block it, and none wakes another thread (the shell polls them, `super::outbox`).

use std::sync::atomic::AtomicBool;
use std::sync::mpsc::{Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use dynpush::brain::{Brain, BrainInput};
use dynpush::clock::TeamClock;
use dynpush::motion_loop::{run_motion_loop, MotionSink, MotionSnapshot};
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::team::TeamShare;
use dynpush::record::trace::TickRecord;
use dynpush::rt::{set_realtime_priority, LoopStats, Pacer};

use super::outbox::OutboxIn;

pub struct MotionTask {
    pub stop: Arc<AtomicBool>,
    pub join: JoinHandle<LoopStats>,
}

pub struct MotionWiring {
    pub inputs: Receiver<BrainInput>,
    pub out: OutboxIn,
    pub snapshot: Arc<Mutex<MotionSnapshot>>,
    /// SCHED_FIFO priority for the motion thread (`None`: the default scheduler).
    pub rt_priority: Option<i32>,
    /// Every tick's record, when the robot is traced (`--trace`).
    pub trace: Option<Sender<TickRecord>>,
}

struct DaemonSink {
    out: OutboxIn,
    snapshot: Arc<Mutex<MotionSnapshot>>,
    trace: Option<Sender<TickRecord>>,
}

impl MotionSink for DaemonSink {
    fn command(&mut self, cmd: RobotCommand) {
        // Dropped only when the outbox is taking the last one this instant (counted in the
        // slot); the next tick's command replaces it 1 ms later.
        self.out.cmd.put(cmd);
    }
    fn share(&mut self, share: TeamShare) {
        // The receiver is gone only during shutdown.
        let _ = self.out.share.send(share);
    }
    fn snapshot(&mut self, snap: MotionSnapshot) {
        if let Ok(mut s) = self.snapshot.try_lock() {
            *s = snap;
        }
    }
    fn tracing(&self) -> bool {
        self.trace.is_some()
    }
    fn trace(&mut self, tick: TickRecord) {
        if let Some(t) = &self.trace {
            let _ = t.send(tick);
        }
    }
}

pub fn spawn(mut brain: Brain, w: MotionWiring) -> std::io::Result<MotionTask> {
    let stop = Arc::new(AtomicBool::new(false));
    let stop_flag = stop.clone();
    let join = std::thread::Builder::new()
        .name("motion".into())
        .spawn(move || {
            dynpush::rt::tighten_timer_slack();
            if let Some(p) = w.rt_priority {
                match set_realtime_priority(p) {
                    Ok(()) => tracing::info!(priority = p, "motion thread runs SCHED_FIFO"),
                    Err(e) => tracing::warn!(priority = p, "motion thread stays SCHED_OTHER: {e}"),
                }
            }
            let mut sink = DaemonSink {
                out: w.out,
                snapshot: w.snapshot,
                trace: w.trace,
            };
            let mut pacer = Pacer::new(Duration::from_millis(1));
            run_motion_loop(
                &mut brain, &TeamClock, &mut pacer, &w.inputs, &stop_flag, &mut sink,
            )
        })?;
    Ok(MotionTask { stop, join })
}
