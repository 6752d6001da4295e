//! World, sensors and brains stepped together on a logical clock. Sensor frames reach a brain at
//! their delivery time (vision latency included), team shares cross a lossy, late channel, and
//! a brain's command reaches the wheels after the actuation delay: the same timing a real robot
//! sees, with no wall clock anywhere.

use std::time::Instant;

use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::team::TeamShare;
use dynpush_proto::RobotId;

use super::report::{FinalBall, FinalRobot, FinalState, Report};
use super::team_channel::{ChannelFaults, TeamChannel};
use crate::brain::{Brain, BrainConfig, BrainInputs};
use crate::clock::Micros;
use crate::fusion::BallFilterParams;
use crate::play::{Planner, PlayParams};
use crate::scenario::{RobotSetup, Scenario};
use crate::sensors::{Delivery, SensorFrame, Sensors};
use crate::world::{Event, Obstacle, RobotSpec, World, DT_US};

/// How a run is played beyond what the scenario file says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    pub planner: Planner,
    pub faults: ChannelFaults,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            planner: Planner::Dynpush,
            faults: ChannelFaults::default(),
        }
    }
}

pub fn brain_config(scn: &Scenario, r: &RobotSetup, opts: &RunOptions) -> BrainConfig {
    let p = &scn.params;
    BrainConfig {
        team: r.team,
        id: r.id,
        field: scn.field,
        robot: p.robot.clone(),
        kicker: p.kicker.clone(),
        ball_radius_m: p.ball.radius_m,
        restitution: p.contact.restitution,
        friction_mu: p.contact.friction_mu,
        vision_model: p.vision.clone(),
        ball_filter: BallFilterParams {
            a_prior_mps2: p.ball.a_roll_mps2,
            ..BallFilterParams::default()
        },
        play: PlayParams {
            planner: opts.planner,
            push_target: scn.push_target,
            ..PlayParams::default()
        },
    }
}

pub fn build_world(scn: &Scenario) -> World {
    let specs: Vec<RobotSpec> = scn
        .robots
        .iter()
        .map(|r| RobotSpec {
            team: r.team,
            id: r.id,
            pose: r.pose,
        })
        .collect();
    let obstacles = scn
        .obstacles
        .iter()
        .map(|o| Obstacle {
            pos: o.pos,
            vel: o.vel,
            radius_m: scn.params.obstacle.radius_m,
        })
        .collect();
    World::new(
        scn.params.clone(),
        scn.field,
        &specs,
        obstacles,
        scn.ball_pos,
        scn.ball_vel,
        scn.seed,
    )
}

pub struct Lockstep {
    pub world: World,
    pub brains: Vec<Brain>,
    sensors: Sensors,
    in_flight: Vec<Delivery>,
    vision_buf: Vec<Vec<VisionFrame>>,
    odom_buf: Vec<Vec<OdometryFrame>>,
    team_buf: Vec<Vec<(RobotId, TeamShare)>>,
    pub channel: TeamChannel,
    pub events: Vec<Event>,
}

impl Lockstep {
    pub fn new(scn: &Scenario) -> Self {
        Self::with_options(scn, &RunOptions::default())
    }

    pub fn with_options(scn: &Scenario, opts: &RunOptions) -> Self {
        let world = build_world(scn);
        let brains = scn
            .robots
            .iter()
            .map(|r| Brain::new(brain_config(scn, r, opts), r.role.clone()))
            .collect();
        let n = scn.robots.len();
        let members = scn.robots.iter().map(|r| (r.team, r.id)).collect();
        let mut ls = Lockstep {
            sensors: Sensors::new(&scn.params, n, scn.seed),
            world,
            brains,
            in_flight: Vec::new(),
            vision_buf: vec![Vec::new(); n],
            odom_buf: vec![Vec::new(); n],
            team_buf: vec![Vec::new(); n],
            channel: TeamChannel::new(opts.faults, members, scn.seed),
            events: Vec::new(),
        };
        ls.sensors.sample(&ls.world, &mut ls.in_flight);
        ls
    }

    pub fn now_us(&self) -> Micros {
        self.world.now_us()
    }

    /// One millisecond: deliver due frames and shares, tick every brain, step the world, sample
    /// the sensors. Returns the events of this step.
    pub fn step(&mut self) -> &[Event] {
        let now = self.world.now_us();
        // Frames due now, in delivery order (ties keep sampling order).
        let mut due: Vec<Delivery> = Vec::new();
        self.in_flight.retain(|d| {
            if d.deliver_at_us <= now {
                due.push(d.clone());
                false
            } else {
                true
            }
        });
        due.sort_by_key(|d| d.deliver_at_us);
        for d in due {
            match d.frame {
                SensorFrame::Vision(f) => self.vision_buf[d.robot].push(f),
                SensorFrame::Odometry(f) => self.odom_buf[d.robot].push(f),
            }
        }
        self.channel.deliver(now, &mut self.team_buf);
        for (i, brain) in self.brains.iter_mut().enumerate() {
            let inputs = BrainInputs {
                vision: &self.vision_buf[i],
                odometry: &self.odom_buf[i],
                team: &self.team_buf[i],
            };
            let out = brain.tick(now, &inputs);
            self.world.set_command(i, out.cmd);
            if let Some(share) = out.share {
                self.channel.send(now, i, &share);
            }
            self.vision_buf[i].clear();
            self.odom_buf[i].clear();
            self.team_buf[i].clear();
        }
        let first_new = self.events.len();
        self.events.extend(self.world.step());
        self.sensors.sample(&self.world, &mut self.in_flight);
        &self.events[first_new..]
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
        let w = &self.world;
        Report {
            scenario: scn.name.clone(),
            seed: scn.seed,
            field: scn.field.name,
            sim_time_s: w.now_us() as f64 * 1e-6,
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
