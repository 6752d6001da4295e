//! The world side of a run, the same for both drivers: the world stepped at 1 ms, every robot's
//! sensors sampled after each step into frames that fall due after their latency, and the
//! referee's view of the world every `REFEREE_LOOK_EVERY_STEPS` steps. The lab's lockstep hands
//! due frames to brains in the same process; the sim server publishes them on zenoh and its
//! referee's view as ground truth. Commands go in with `World::set_command` in both.

use dynpush_proto::world::WorldSnapshot;
use dynpush_proto::Team;

use crate::clock::Micros;
use crate::refbox::REFEREE_LOOK_EVERY_STEPS;
use crate::scenario::Scenario;
use crate::sensors::{Delivery, InFlight, SensorFrame, Sensors};
use crate::world::{Event, Obstacle, RobotSpec, TeamHardware, World};

/// The world of a scenario as its first step finds it.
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
    let mut world = World::new(
        scn.params.clone(),
        scn.field,
        &specs,
        obstacles,
        scn.ball_pos,
        scn.ball_vel,
        scn.seed,
    );
    // Each team drives and kicks by its own profile; the field and the ball are the world's.
    for team in [Team::A, Team::B] {
        world.set_team_hardware(team, TeamHardware::of(scn.params_of(team)));
    }
    world
}

pub struct WorldSide {
    pub world: World,
    sensors: Sensors,
    in_flight: InFlight,
    steps: u64,
    view_every: u64,
    /// Per robot, the imperfections of its hardware (`imperfect`); none: ideal hardware.
    imperfections: Vec<Option<crate::calibration::Calibration>>,
}

impl WorldSide {
    /// The scenario's world with its sensors, sampled once at time zero.
    pub fn new(scn: &Scenario) -> Self {
        let world = build_world(scn);
        let mut ws = WorldSide {
            sensors: Sensors::each(
                &(scn.robots.iter())
                    .map(|r| scn.params_of(r.team))
                    .collect::<Vec<_>>(),
                scn.seed,
            ),
            world,
            in_flight: InFlight::default(),
            steps: 0,
            view_every: REFEREE_LOOK_EVERY_STEPS,
            imperfections: vec![None; scn.robots.len()],
        };
        ws.sensors.sample(&ws.world, &mut ws.in_flight);
        ws
    }

    /// The referee's view every `steps` steps instead (the sim server's `--world-hz`).
    pub fn with_view_every(mut self, steps: u64) -> Self {
        self.view_every = steps.max(1);
        self
    }

    pub fn now_us(&self) -> Micros {
        self.world.now_us()
    }

    /// Gives robot `i` the hardware `c` describes: its camera turned and off centre, its wheels
    /// mis-reading, its kicker off (`Calibration::distort_*`). The world's physics is not
    /// touched: the robot's own sensors and kicker are.
    pub fn imperfect(&mut self, i: usize, c: crate::calibration::Calibration) {
        if let Some(slot) = self.imperfections.get_mut(i) {
            *slot = Some(c);
        }
    }

    /// The next frame due at `now` (frames come out in delivery order; ties in sampling order),
    /// as the robot's own hardware reports it.
    pub fn pop_due(&mut self, now: Micros) -> Option<Delivery> {
        let mut d = self.in_flight.pop_due(now).map(|(_, d)| d)?;
        if let Some(Some(c)) = self.imperfections.get(d.robot) {
            d.frame = match &d.frame {
                SensorFrame::Vision(f) => SensorFrame::Vision(c.distort_vision(f)),
                SensorFrame::Odometry(f) => SensorFrame::Odometry(c.distort_odometry(f)),
            };
        }
        Some(d)
    }

    /// Robot `i`'s command to its hardware: an imperfect kicker kicks as its table says.
    pub fn set_command(&mut self, i: usize, mut cmd: dynpush_proto::robot_to_sim::RobotCommand) {
        if let Some(Some(c)) = self.imperfections.get(i) {
            cmd.kick_effort = c.distort_kick(cmd.kick_effort);
        }
        self.world.set_command(i, cmd);
    }

    /// One 1 ms step of the world, then the sensors sampled on its new state. Returns the
    /// step's events.
    pub fn step(&mut self) -> Vec<Event> {
        let events = self.world.step();
        self.sensors.sample(&self.world, &mut self.in_flight);
        self.steps += 1;
        events
    }

    /// Whether the referee looks at the world after the step just taken (the first step, then
    /// every `REFEREE_LOOK_EVERY_STEPS`).
    pub fn referee_looks(&self) -> bool {
        self.steps > 0 && (self.steps - 1) % self.view_every == 0
    }

    /// What the referee (and a viewer) sees of the world now.
    pub fn referee_view(&self) -> WorldSnapshot {
        self.world.snapshot()
    }
}
