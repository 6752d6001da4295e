//! World, sensors and brains stepped together on a logical clock. Sensor frames reach a brain at
//! their delivery time (vision latency included), team shares cross a lossy, late channel, and
//! a brain's command reaches the wheels after the actuation delay: the same timing a real robot
//! sees, with no wall clock anywhere.

use std::time::Instant;

use super::report::{FinalBall, FinalRobot, FinalState, Report};
use super::team_channel::TeamChannel;
use crate::brain::{Brain, BrainInput, BrainOutput, Inbox};
use crate::bus::Faults;
use crate::clock::{micros_to_s, Micros};
use crate::config::TeamSetup;
use crate::play::Planner;
pub use crate::record::trace::TickRecord;
use crate::scenario::Scenario;
use crate::sensors::SensorFrame;
use crate::world::{Event, World, DT_US};

use super::world_side::WorldSide;

/// How a run is played beyond what the scenario file says.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    pub planner: Planner,
    pub faults: Faults,
    /// Per team (A, B), what it plays; `None`: `planner` for everyone, the push skill on.
    pub teams: Option<[TeamSetup; 2]>,
    /// Robots with imperfect hardware (and maybe the calibration that undoes it).
    pub hardware: Vec<RobotHardware>,
}

/// A robot whose sim hardware has the imperfections a calibration describes (its camera turned
/// and off centre, its wheels mis-reading, its kicker off); `calibrated`: its brain applies that
/// calibration.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RobotHardware {
    pub team: dynpush_proto::Team,
    pub id: dynpush_proto::RobotId,
    pub imperfections: crate::calibration::Calibration,
    pub calibrated: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            planner: Planner::Dynpush,
            faults: Faults::default(),
            teams: None,
            hardware: Vec::new(),
        }
    }
}

pub struct Lockstep {
    /// The world, its sensors and the referee's view, as the sim server steps them.
    pub side: WorldSide,
    pub brains: Vec<Brain>,
    inboxes: Vec<Inbox>,
    pub channel: TeamChannel,
    pub events: Vec<Event>,
    /// Every brain's inputs and commands, when asked for (`record_ticks`).
    pub recording: Option<TickRecording>,
    /// Each brain's tick, wall-clock µs, when asked for (`time_brains`, for `dynpush bench`):
    /// measured, never decided on.
    pub brain_cost_us: Option<Vec<crate::rt::Percentiles>>,
    /// Each brain's last tick, wall-clock µs, while `time_brains` is on (a game's bench files
    /// it under the role the robot plays at that tick).
    pub last_brain_us: Vec<f64>,
    /// Each robot's last team share sent: what its base station would report of it.
    pub last_shares: Vec<Option<dynpush_proto::team::TeamShare>>,
}

/// Per robot, every tick's inputs and outputs: the very record a traced daemon publishes
/// (`record::trace`), so `record::rerun` checks either.
#[derive(Debug, Clone, Default)]
pub struct TickRecording {
    pending: Vec<Vec<BrainInput>>,
    pub ticks: Vec<Vec<TickRecord>>,
}

impl Lockstep {
    pub fn new(scn: &Scenario) -> Self {
        Self::with_options(scn, &RunOptions::default())
    }

    pub fn with_options(scn: &Scenario, opts: &RunOptions) -> Self {
        let mut brains: Vec<Brain> = scn
            .robots
            .iter()
            .map(|r| {
                let setup = opts.teams.map_or(
                    TeamSetup {
                        planner: opts.planner,
                        push_skill: true,
                    },
                    |t| t[r.team.index()],
                );
                let mut cfg = scn.brain_config(r, setup.planner);
                cfg.play.team.push_skill = setup.push_skill;
                Brain::new(cfg, r.role.clone())
            })
            .collect();
        let n = scn.robots.len();
        let members = scn.robots.iter().map(|r| (r.team, r.id)).collect();
        let mut side = WorldSide::new(scn);
        for h in &opts.hardware {
            let Some(i) = scn
                .robots
                .iter()
                .position(|r| r.team == h.team && r.id == h.id)
            else {
                continue;
            };
            side.imperfect(i, h.imperfections.clone());
            if h.calibrated {
                brains[i].calibrate(h.imperfections.clone());
            }
        }
        Lockstep {
            side,
            brains,
            inboxes: vec![Inbox::default(); n],
            channel: TeamChannel::new(opts.faults, members, scn.seed),
            events: Vec::new(),
            recording: None,
            brain_cost_us: None,
            last_brain_us: vec![0.0; n],
            last_shares: vec![None; n],
        }
    }

    pub fn now_us(&self) -> Micros {
        self.side.now_us()
    }

    pub fn world(&self) -> &World {
        &self.side.world
    }

    /// Keep every brain's inputs and command of every tick from now on (in `ticks`).
    pub fn record_ticks(&mut self) {
        let n = self.brains.len();
        self.recording = Some(TickRecording {
            pending: vec![Vec::new(); n],
            ticks: vec![Vec::new(); n],
        });
    }

    fn hand_over(&mut self, robot: usize, m: BrainInput) {
        if let Some(r) = &mut self.recording {
            r.pending[robot].push(m.clone());
        }
        self.inboxes[robot].push(m);
    }

    /// One millisecond: deliver due frames and shares, tick every brain, step the world, sample
    /// the sensors. Returns the events of this step.
    pub fn step(&mut self) -> &[Event] {
        let now = self.side.now_us();
        // Frames due now, in delivery order (ties keep sampling order).
        while let Some(d) = self.side.pop_due(now) {
            let m = match d.frame {
                SensorFrame::Vision(f) => BrainInput::Vision(f),
                SensorFrame::Odometry(f) => BrainInput::Odometry(f),
            };
            self.hand_over(d.robot, m);
        }
        let mut shares = Vec::new();
        self.channel.deliver(now, |to, m| shares.push((to, m)));
        for (to, m) in shares {
            self.hand_over(to, m);
        }
        for i in 0..self.brains.len() {
            let out = self.tick_brain(i, now);
            self.side.set_command(i, out.cmd);
            if let Some(share) = out.share {
                self.channel.send(now, i, &share);
                self.last_shares[i] = Some(share);
            }
        }
        let first_new = self.events.len();
        let events = self.side.step();
        self.events.extend(events);
        &self.events[first_new..]
    }

    /// A referee command to every brain, taken at their next tick (as the daemon's motion task
    /// takes one off its queue).
    pub fn referee(&mut self, frame_for: impl Fn(&Brain) -> dynpush_proto::refbox::RefereeFrame) {
        for i in 0..self.brains.len() {
            let f = frame_for(&self.brains[i]);
            self.hand_over(i, BrainInput::Referee(f));
        }
    }

    /// Time every brain's tick from now on (in `brain_cost_us`).
    pub fn time_brains(&mut self) {
        self.brain_cost_us = Some(vec![
            crate::rt::Percentiles::new(1 << 16);
            self.brains.len()
        ]);
    }

    fn tick_brain(&mut self, i: usize, now: Micros) -> BrainOutput {
        let started = self.brain_cost_us.is_some().then(Instant::now);
        let out = self.inboxes[i].tick(&mut self.brains[i], now);
        if let (Some(t), Some(c)) = (started, &mut self.brain_cost_us) {
            let us = t.elapsed().as_secs_f64() * 1e6;
            c[i].add(us);
            self.last_brain_us[i] = us;
        }
        if let Some(r) = &mut self.recording {
            let tick = r.ticks[i].len() as u64;
            r.ticks[i].push(TickRecord {
                tick,
                now_us: now,
                inputs: std::mem::take(&mut r.pending[i]),
                cmd: out.cmd,
                share: out.share.clone(),
            });
        }
        out
    }

    /// Runs a whole scenario and reports it.
    pub fn run(scn: &Scenario) -> Report {
        Self::run_with(scn, &RunOptions::default())
    }

    pub fn run_with(scn: &Scenario, opts: &RunOptions) -> Report {
        let started = Instant::now();
        let mut ls = Lockstep::with_options(scn, opts);
        let steps = (scn.duration_s * 1e6 / DT_US as f64).round() as u64;
        for _ in 0..steps {
            ls.step();
        }
        ls.report(scn, started.elapsed().as_secs_f64())
    }

    pub fn report(&self, scn: &Scenario, wall_time_s: f64) -> Report {
        let w = &self.side.world;
        Report {
            scenario: scn.name.clone(),
            seed: scn.seed,
            field: scn.field.name,
            sim_time_s: micros_to_s(w.now_us()),
            wall_time_s,
            a_roll_mps2: w.a_roll_mps2(),
            events: self.events.clone(),
            final_state: FinalState {
                ball: FinalBall {
                    pos: w.ball.pos.to_array(),
                    vel: w.ball.vel.to_array(),
                },
                robots: w
                    .robots
                    .iter()
                    .zip(&self.brains)
                    .map(|(r, b)| FinalRobot {
                        name: r.name(),
                        pose: r.pose.to_array(),
                        vel: [r.vel.v_mps.x, r.vel.v_mps.y, r.vel.omega_radps],
                        status: b.status(w.now_us()),
                    })
                    .collect(),
            },
        }
    }
}
