//! The simulated world: ball, robots, obstacles and goals, stepped at a fixed 1 ms.
//!
//! Pure and deterministic: `step()` is a function of the state, the commands set since the last
//! step and the seeded kicker noise. The sim server and the lab both drive this same type.

mod ball_contacts;
mod body;
mod events;
mod kicker;
mod rules;
mod separation;

pub use body::{Obstacle, RobotBody, RobotSpec};
pub use events::{Event, EventKind};

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::world::{BallState, ObstacleState, RobotState, WorldSnapshot};

use crate::clock::Micros;
use crate::field::Field;
use crate::geom::Vec2;
use crate::params::{KickerParams, RobotParams, WorldParams};
use crate::physics::footprint::Footprint;
use crate::physics::roll::roll;
use crate::rng::{SimRng, Stream};

/// The world's fixed step.
pub const DT_US: Micros = 1_000;
pub const DT_S: f64 = 1e-3;

#[derive(Debug, Clone)]
pub struct Ball {
    pub pos: Vec2,
    pub vel: Vec2,
    /// Index of the robot whose handler holds it.
    pub held_by: Option<usize>,
    /// False once it has gone into a goal or out; the referee (later) puts it back.
    pub in_play: bool,
    /// Index of the robot that touched it last: its kick, a contact at speed (an event), or
    /// its handler taking it. The referee gives throw-ins, corners and goal kicks against that
    /// robot's team; a placement does not clear it (nobody touched the ball then).
    pub last_touch: Option<usize>,
}

#[derive(Debug, Clone)]
pub struct World {
    pub params: WorldParams,
    pub field: Field,
    pub ball: Ball,
    pub robots: Vec<RobotBody>,
    pub obstacles: Vec<Obstacle>,
    t_us: Micros,
    /// The last housing the free ball touched: robot, normal, surface velocity, when (a ball
    /// pinched between two housings touches them on alternate steps).
    last_housing: Option<(usize, Vec2, Vec2, Micros)>,
    /// This run's true rolling deceleration (the drawn factor applied): unknown to the robots.
    a_roll_mps2: f64,
    footprint: Footprint,
    kick_rng: SimRng,
    /// Team A's and team B's drive and kicker (their robot profiles); the footprint and the
    /// ball's handling stay `params`'s, one for everybody.
    team_hw: [TeamHardware; 2],
}

/// What a team's robots drive and kick with: its profile's figures.
#[derive(Debug, Clone, PartialEq)]
pub struct TeamHardware {
    pub robot: RobotParams,
    pub kicker: KickerParams,
}

impl TeamHardware {
    pub fn of(p: &WorldParams) -> Self {
        TeamHardware {
            robot: p.robot.clone(),
            kicker: p.kicker.clone(),
        }
    }
}

impl World {
    pub fn new(
        params: WorldParams,
        field: Field,
        robots: &[RobotSpec],
        obstacles: Vec<Obstacle>,
        ball_pos: Vec2,
        ball_vel: Vec2,
        seed: u64,
    ) -> Self {
        let mut world_rng = SimRng::new(seed, Stream::World, 0);
        let [lo, hi] = params.ball.a_roll_factor;
        let a_roll_mps2 = params.ball.a_roll_mps2 * world_rng.range(lo, hi);
        World {
            footprint: Footprint::new(&params.robot),
            robots: robots.iter().map(RobotBody::new).collect(),
            obstacles,
            ball: Ball {
                pos: ball_pos,
                vel: ball_vel,
                held_by: None,
                in_play: true,
                last_touch: None,
            },
            t_us: 0,
            last_housing: None,
            a_roll_mps2,
            kick_rng: SimRng::new(seed, Stream::Kicker, 0),
            team_hw: [TeamHardware::of(&params), TeamHardware::of(&params)],
            params,
            field,
        }
    }

    pub fn now_us(&self) -> Micros {
        self.t_us
    }

    /// Team `team`'s robots drive and kick with `hw` from now on (a scenario's profiles).
    pub fn set_team_hardware(&mut self, team: dynpush_proto::Team, hw: TeamHardware) {
        self.team_hw[team.index()] = hw;
    }

    /// What robot `i` drives and kicks with.
    pub fn hardware_of(&self, i: usize) -> &TeamHardware {
        &self.team_hw[self.robots.get(i).map_or(0, |r| r.team.index())]
    }

    pub fn footprint(&self) -> &Footprint {
        &self.footprint
    }

    /// The rolling deceleration in force this run (ground truth, for tests and reports).
    pub fn a_roll_mps2(&self) -> f64 {
        self.a_roll_mps2
    }

    /// The referee puts the ball down for a restart: still, free, in play. A robot holding it
    /// lets go (its handler cannot keep a ball the referee takes away).
    pub fn place_ball(&mut self, pos: Vec2) {
        self.ball = Ball {
            pos,
            vel: Vec2::ZERO,
            held_by: None,
            in_play: true,
            last_touch: self.ball.last_touch,
        };
    }

    /// Queues a robot's command; it acts after the actuation delay.
    pub fn set_command(&mut self, robot: usize, cmd: RobotCommand) {
        let delay_us =
            (self.hardware_of(robot).robot.actuation_delay_ms * 1000.0).round() as Micros;
        if let Some(r) = self.robots.get_mut(robot) {
            r.queue(self.t_us + delay_us, cmd);
        }
    }

    /// Advances the world by one fixed step and returns what happened in it.
    pub fn step(&mut self) -> Vec<Event> {
        let mut events = Vec::new();
        let t = self.t_us;
        for r in &mut self.robots {
            r.actuate(t, &self.team_hw[r.team.index()].robot, DT_S);
        }
        kicker::handle_commands(self, &mut events);
        for o in &mut self.obstacles {
            o.advance(&self.field, DT_S);
        }
        if self.ball.held_by.is_none() {
            self.ball.vel = roll(self.ball.vel, self.a_roll_mps2, DT_S);
        }
        // Sub-step so no body moves more than a quarter ball radius relative to another per
        // sub-step: an 8 m/s ball meeting a robot at full speed cannot tunnel.
        let fastest_robot = self
            .robots
            .iter()
            .map(|r| {
                r.vel.v_mps.norm() + r.vel.omega_radps.abs() * self.params.robot.body_radius_m()
            })
            .fold(0.0, f64::max);
        let fastest_obstacle = self
            .obstacles
            .iter()
            .map(|o| o.vel.norm())
            .fold(0.0, f64::max);
        let rel = self.ball.vel.norm() + fastest_robot.max(fastest_obstacle);
        let max_move = 0.25 * self.params.ball.radius_m;
        let substeps = ((rel * DT_S / max_move).ceil() as usize).clamp(1, 1000);
        let h = DT_S / substeps as f64;
        for _ in 0..substeps {
            for r in &mut self.robots {
                r.integrate(h);
            }
            match self.ball.held_by {
                Some(i) => self.snap_held_ball(i),
                None => {
                    self.ball.pos += self.ball.vel * h;
                    ball_contacts::resolve(self, &mut events);
                }
            }
        }
        separation::keep_apart(self);
        if let Some(i) = self.ball.held_by {
            self.snap_held_ball(i);
        }
        kicker::handler_capture(self);
        rules::goal_and_out(self, &mut events);
        self.t_us += DT_US;
        events
    }

    /// Where the held ball sits: in the mouth, moving with the robot.
    fn snap_held_ball(&mut self, i: usize) {
        let r = &self.robots[i];
        let p = &self.params;
        let mouth = Vec2::new(
            p.robot.face_distance_m + p.ball.radius_m - p.robot.mouth_depth_m,
            0.0,
        );
        let pos = r.pose.robot_to_field(mouth);
        self.ball.vel = r.point_velocity(pos);
        self.ball.pos = pos;
    }

    /// Ground truth, as the sim server publishes it and the report prints it.
    pub fn snapshot(&self) -> WorldSnapshot {
        WorldSnapshot {
            ball_holder: self.ball.held_by.map(|h| h as u16),
            last_touch: self.ball.last_touch.map(|h| h as u16),
            t_us: self.t_us,
            ball: BallState {
                x_m: self.ball.pos.x,
                y_m: self.ball.pos.y,
                vx_mps: self.ball.vel.x,
                vy_mps: self.ball.vel.y,
            },
            robots: self
                .robots
                .iter()
                .map(|r| RobotState {
                    team: r.team,
                    id: r.id,
                    x_m: r.pose.pos.x,
                    y_m: r.pose.pos.y,
                    heading_rad: r.pose.heading_rad,
                    vx_mps: r.vel.v_mps.x,
                    vy_mps: r.vel.v_mps.y,
                    omega_radps: r.vel.omega_radps,
                })
                .collect(),
            obstacles: self
                .obstacles
                .iter()
                .map(|o| ObstacleState {
                    x_m: o.pos.x,
                    y_m: o.pos.y,
                    radius_m: o.radius_m,
                })
                .collect(),
        }
    }
}
