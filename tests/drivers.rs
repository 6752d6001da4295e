//! One code path, two drivers (docs/src/architecture/overview.md): the lab's lockstep driver and the robot daemon's
//! motion loop give a brain the same inputs at the same times and get the same commands back,
//! tick for tick. The motion loop here is the daemon's own (`dynpush::motion_loop::run_motion_loop`,
//! which the daemon's motion thread runs), driven by a scripted clock instead of the wall clock
//! and fed through the same `std::sync::mpsc` queue the daemon's zenoh callbacks fill.

use std::cell::Cell;
use std::collections::VecDeque;
use std::path::Path;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Sender};
use std::sync::Arc;
use std::time::Duration;

use dynpush::brain::{Brain, BrainInput};
use dynpush::clock::PaceClock;
use dynpush::clock::{Clock, Micros};
use dynpush::motion_loop::{run_motion_loop, MotionSink, MotionSnapshot};
use dynpush::play::Planner;
use dynpush::proto::robot_to_sim::RobotCommand;
use dynpush::proto::team::TeamShare;
use dynpush::rt::Pacer;
use dynpush::scenario::ScenarioFile;
use dynpush::sim::{Lockstep, RunOptions, TickRecord};
use dynpush::world::EventKind;

const PERIOD: Duration = Duration::from_millis(1);

/// Pacer time: each sleep reaches the next deadline, and just then the inputs the lockstep
/// delivered at that tick go into the motion loop's queue, as zenoh's callbacks would have put
/// them there during the sleep. The brain's clock reads the same time one period earlier (the
/// pacer's first deadline is one period after its start, the lockstep's first tick at 0).
struct ScriptedTime {
    now: Rc<Cell<Duration>>,
    script: VecDeque<Vec<BrainInput>>,
    tx: Sender<BrainInput>,
    stop: Arc<AtomicBool>,
}

impl PaceClock for ScriptedTime {
    fn now(&self) -> Duration {
        self.now.get()
    }
    fn sleep(&mut self, d: Duration) {
        self.now.set(self.now.get() + d);
        for m in self.script.pop_front().unwrap_or_default() {
            self.tx.send(m).unwrap();
        }
        if self.script.is_empty() {
            // This tick runs, then the loop sees the flag and ends.
            self.stop.store(true, Ordering::Relaxed);
        }
    }
}

struct BrainClock(Rc<Cell<Duration>>);

impl Clock for BrainClock {
    fn now_us(&self) -> Micros {
        (self.0.get() - PERIOD).as_micros() as Micros
    }
}

#[derive(Default)]
struct Recorder {
    cmds: Vec<RobotCommand>,
    shares: Vec<TeamShare>,
    snapshots: usize,
}

impl MotionSink for Recorder {
    fn command(&mut self, cmd: RobotCommand) {
        self.cmds.push(cmd);
    }
    fn share(&mut self, share: TeamShare) {
        self.shares.push(share);
    }
    fn snapshot(&mut self, _snap: MotionSnapshot) {
        self.snapshots += 1;
    }
}

/// The commands the daemon's motion loop gives for `ticks`' inputs.
fn through_the_motion_loop(mut brain: Brain, ticks: &[TickRecord]) -> Recorder {
    let now = Rc::new(Cell::new(Duration::ZERO));
    let (tx, rx) = channel();
    let stop = Arc::new(AtomicBool::new(false));
    let time = ScriptedTime {
        now: now.clone(),
        script: ticks.iter().map(|t| t.inputs.clone()).collect(),
        tx,
        stop: stop.clone(),
    };
    let mut pacer = Pacer::with_clock(PERIOD, time);
    let mut sink = Recorder::default();
    let stats = run_motion_loop(
        &mut brain,
        &BrainClock(now),
        &mut pacer,
        &rx,
        &stop,
        &mut sink,
    );
    assert_eq!(stats.ticks, ticks.len() as u64);
    assert_eq!(stats.skipped, 0);
    sink
}

#[test]
fn the_lockstep_and_the_motion_loop_give_identical_commands_tick_for_tick() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("deploy/scenarios/push-no-obstacles.toml");
    let scn = ScenarioFile::load(&path).unwrap().resolve(7);
    let opts = RunOptions::default();
    let mut ls = Lockstep::with_options(&scn, &opts);
    ls.record_ticks();
    let mut goal_at = None;
    for _ in 0..(scn.duration_s * 1000.0) as u64 {
        let events = ls.step();
        if goal_at.is_none() && events.iter().any(|e| e.kind == EventKind::Goal) {
            goal_at = Some(ls.now_us());
        }
    }
    // Not a comparison of two idle streams: the drill was played and scored.
    assert!(goal_at.is_some(), "no goal in the lockstep run");
    let recording = ls.recording.take().unwrap();
    for (i, r) in scn.robots.iter().enumerate() {
        let ticks = &recording.ticks[i];
        assert_eq!(ticks.len() as u64, (scn.duration_s * 1000.0) as u64);
        assert!(ticks
            .iter()
            .enumerate()
            .all(|(k, t)| t.now_us == k as u64 * 1000));
        let fresh = Brain::new(scn.brain_config(r, Planner::Dynpush), r.role.clone());
        let got = through_the_motion_loop(fresh, ticks);
        for (k, (want, got)) in ticks.iter().zip(&got.cmds).enumerate() {
            assert_eq!(
                &want.cmd, got,
                "robot {}{}: commands differ first at tick {k} (t = {} µs)",
                r.team, r.id, want.now_us
            );
        }
        assert_eq!(got.cmds.len(), ticks.len());
        assert!(got.snapshots > 0);
        // The streams hold the play: the passer kicked (its kick held over several ticks, in
        // both drivers) and both robots drove.
        let kicks = got.cmds.iter().filter(|c| c.kick_effort > 0.0).count();
        let moving = got
            .cmds
            .iter()
            .filter(|c| c.vx_mps.hypot(c.vy_mps) > 0.1)
            .count();
        assert!(moving > 100, "robot {}{} barely moved", r.team, r.id);
        if r.role == dynpush::brain::Role::AttackerMain {
            assert!(kicks >= 2, "the passer's kick was not held: {kicks} ticks");
        }
    }
}
