//! One robot's brain: `tick(now, inputs) -> outputs`. No I/O, no wall clock, no global RNG: the
//! lab and the robot daemon drive the very same code (docs/src/architecture/overview.md).

mod inbox;
mod kick_hold;
mod mate_links;
mod obstacle_cache;
mod plan_view;
mod referee_mode;
mod role;
mod sensor_watch;
mod share;
mod team_cadence;
mod team_decide;

pub use crate::config::BrainConfig;
pub use inbox::{BrainInput, Inbox};
pub use kick_hold::{KickHold, KICK_HOLD_US};
pub use plan_view::{MuView, PlanView};
pub use referee_mode::RefereeMode;
pub use role::Role;
pub use sensor_watch::{SensorWatch, SensorWatchStats, ODOMETRY_SILENCE_US, VISION_SILENCE_US};

use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::team::{RoleTag, TeamShare};
use dynpush_proto::RobotId;
use serde::Serialize;

use crate::clock::Micros;
use crate::fusion::{BallEstimate, BallFilterStats, Fusion};
use crate::geom::{Circle, FieldVel, Pose2, Vec2};
use crate::motion::{GotoController, MotionLimits};
use crate::play::{Handshake, KickSkill, Motion, Passer, PlayContext, PlayOutput, Pusher};
use crate::strategy::push::PushLife;
use crate::strategy::{Restart, SetPiece, TeamFrame, TeamPlay, TeamRole};
use crate::team::{is_a_robot, OwnPicture, TeamWorld, TeamWorldView, TrackReport};
use obstacle_cache::ObstacleCache;
use team_cadence::TeamCadence;

/// How long an IS_ALIVE makes the robot signal (its status, lights on a real robot).
const SIGNAL_US: Micros = 3_000_000;

/// Frames that arrived since the previous tick.
#[derive(Debug, Clone, Copy, Default)]
pub struct BrainInputs<'a> {
    pub vision: &'a [VisionFrame],
    pub odometry: &'a [OdometryFrame],
    /// Teammates' shares (sender id, share).
    pub team: &'a [(RobotId, TeamShare)],
}

#[derive(Debug, Clone, PartialEq)]
pub struct BrainOutput {
    pub cmd: RobotCommand,
    /// This robot's share, when one is due (every `share_period_us`).
    pub share: Option<TeamShare>,
}

/// What a person (or the `status` queryable) wants to see of a brain.
#[derive(Debug, Clone, Serialize)]
pub struct BrainStatus {
    pub role: &'static str,
    pub phase: &'static str,
    pub pose: [f64; 3],
    pub ball: Option<BallEstimate>,
    /// The ball filter's frames: taken, dropped as outliers, restarts, bounces followed, and
    /// runs that looked like a bounce with no body in reach (kept as ordinary frames).
    pub ball_filter: BallFilterStats,
    pub ball_held: bool,
    pub obstacles: usize,
    pub aborts: u32,
    /// Pushes declined as the passer (team play).
    pub push_declines: u32,
    /// The team play's role and skill (a robot in the `team` role).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub team: Option<crate::strategy::TeamPlayStatus>,
    /// Its hardware's silences and whether it stands in its safe state now.
    pub sensors: SensorWatchStats,
    /// Whether a calibration is applied.
    pub calibrated: bool,
}

#[derive(Debug, Clone)]
pub struct Brain {
    cfg: BrainConfig,
    role: Role,
    fusion: Fusion,
    goto: GotoController,
    kick: KickSkill,
    passer: Option<Passer>,
    pusher: Option<Pusher>,
    /// The team's merged worldmodel (docs/src/architecture/worldmodel.md) as this robot hears it: the very merge the base
    /// station and `status` show, in the lab and in the daemon alike.
    team: TeamWorld,
    next_share_us: Micros,
    /// The last kick taken into the ball filter (sender's stamp).
    kick_seen_us: Option<Micros>,
    kick_hold: KickHold,
    /// The safe state when the wheels or the camera go quiet.
    sensors: SensorWatch,
    /// The robot's own calibration, applied to what its hardware reports and is sent.
    calibration: Option<crate::calibration::Calibration>,
    /// What the referee lets this robot do (plays from the start when there is no referee).
    referee: RefereeMode,
    /// IS_ALIVE for this robot: it signals (status, lights on a real robot) until then.
    signal_until_us: Micros,
    /// The team play, for a robot in the `team` role.
    team_play: Option<TeamPlay>,
    /// The restart the referee gave, until it is taken.
    restart: Option<Restart>,
    /// The push the team play directs this robot to play (its side, its aim).
    push_life: PushLife,
    /// Pushes this robot gave up as the passer before the pass: no clear depth pass found in
    /// time (the report's check after the mu-field, §3.5.1, declining).
    pub push_declines: u32,
    /// The team's obstacles as last merged.
    obstacle_cache: ObstacleCache,
    /// When the team play decides next, and its last decision.
    cadence: TeamCadence,
    /// Each teammate's share loss: how long the push's partner may be silent.
    links: mate_links::MateLinks,
}

impl Brain {
    pub fn new(cfg: BrainConfig, role: Role) -> Self {
        let hs = Handshake::new(cfg.play.handshake);
        Brain {
            fusion: Fusion::new(
                cfg.vision_model.clone(),
                cfg.ball_filter.clone(),
                &cfg.field,
                cfg.robot.body_radius_m(),
                cfg.ball_radius_m,
            ),
            goto: GotoController::new(MotionLimits::from_robot(&cfg.robot)),
            kick: KickSkill::default(),
            passer: matches!(role, Role::AttackerMain).then(|| Passer::new(hs.clone())),
            pusher: matches!(role, Role::AttackerAssist).then(|| Pusher::new(hs)),
            team: TeamWorld::default(),
            next_share_us: 0,
            kick_seen_us: None,
            kick_hold: KickHold::default(),
            sensors: SensorWatch::default(),
            calibration: None,
            referee: RefereeMode::Play,
            signal_until_us: 0,
            team_play: matches!(role, Role::Team).then(TeamPlay::default),
            restart: None,
            push_life: PushLife::default(),
            push_declines: 0,
            obstacle_cache: ObstacleCache::default(),
            cadence: TeamCadence::default(),
            links: mate_links::MateLinks::default(),
            role,
            cfg,
        }
    }

    pub fn role(&self) -> &Role {
        &self.role
    }

    /// Self-localisation has a fix: the brain acts and shares.
    pub fn localised(&self) -> bool {
        self.fusion.self_pose.is_initialized()
    }

    pub fn config(&self) -> &BrainConfig {
        &self.cfg
    }

    /// The push handshake of this robot's play, when it plays one.
    pub fn handshake(&self) -> Option<&Handshake> {
        if self.team_play.is_some() {
            return match self.push_life.side {
                Some(TeamRole::AttackerMain) => self.passer.as_ref().map(|p| &p.hs),
                Some(_) => self.pusher.as_ref().map(|p| &p.hs),
                None => None,
            };
        }
        self.passer
            .as_ref()
            .map(|p| &p.hs)
            .or(self.pusher.as_ref().map(|p| &p.hs))
    }

    /// The team play, for a robot in the `team` role.
    pub fn team_play(&self) -> Option<&TeamPlay> {
        self.team_play.as_ref()
    }

    /// The role this robot plays now: the team play's when it has one, else the scenario's.
    pub fn role_now(&self) -> &'static str {
        match &self.team_play {
            Some(tp) => tp.role.map_or("-", TeamRole::name),
            None => self.role.name(),
        }
    }

    /// The side of a push this robot plays now.
    pub fn push_side(&self) -> Option<TeamRole> {
        self.push_life.side
    }

    /// Which partner's shares the push handshake listens to.
    fn partner_tag(&self) -> Option<RoleTag> {
        let side = match (&self.role, self.push_life.side) {
            (Role::AttackerMain, _) | (Role::Team, Some(TeamRole::AttackerMain)) => {
                TeamRole::AttackerMain
            }
            (Role::AttackerAssist, _) | (Role::Team, Some(TeamRole::AttackerAssist)) => {
                TeamRole::AttackerAssist
            }
            _ => return None,
        };
        Some(if side == TeamRole::AttackerMain {
            RoleTag::AttackerAssist
        } else {
            RoleTag::AttackerMain
        })
    }

    /// The passer's state, when this robot is the passer (the lab's plot reads its plan).
    pub fn passer(&self) -> Option<&Passer> {
        self.passer.as_ref()
    }

    pub fn referee_mode(&self) -> RefereeMode {
        self.referee
    }

    /// Stand until the referee's first START (a match with a RefBox).
    pub fn wait_for_start(&mut self) {
        self.referee = RefereeMode::Stand;
    }

    /// Answering an IS_ALIVE for this robot.
    pub fn signalling(&self, now: Micros) -> bool {
        now < self.signal_until_us
    }

    /// The team's picture as this robot holds it: its own ball and obstacle tracks fused with
    /// the teammates'.
    pub fn team_view(&self, now: Micros) -> TeamWorldView {
        let own = OwnPicture {
            ball: self.ball(now),
            pos: Some(self.fusion.pose(now).pos),
            tracks: self.own_tracks(now),
        };
        self.team.view(&own, now)
    }

    /// Where pushes go: the scenario's `push_target`, else the centre of the attacked goal.
    pub fn push_target(&self) -> Vec2 {
        if let Some(aim) = self.push_life.aim.filter(|_| self.push_life.side.is_some()) {
            return aim;
        }
        self.cfg.play.push_target.unwrap_or_else(|| {
            self.cfg
                .field
                .goal_centre(TeamFrame::of(self.cfg.team).attacked_goal())
        })
    }

    /// Applies `c` from now on: to every vision and odometry frame before fusion, and to every
    /// command before it leaves (docs/src/guide/robot-config.md#calibration).
    pub fn calibrate(&mut self, c: crate::calibration::Calibration) {
        self.calibration = Some(c);
    }

    pub fn tick(&mut self, now: Micros, inputs: &BrainInputs) -> BrainOutput {
        for f in inputs.odometry {
            match &self.calibration {
                Some(c) => self.fusion.on_odometry(&c.odometry(f)),
                None => self.fusion.on_odometry(f),
            }
        }
        for f in inputs.vision {
            match &self.calibration {
                Some(c) => self.fusion.on_vision(&c.vision(f)),
                None => self.fusion.on_vision(f),
            }
            self.obstacle_cache.invalidate();
        }
        for (id, share) in inputs.team {
            self.hear(now, *id, share);
        }
        self.sensors
            .heard(now, !inputs.odometry.is_empty(), !inputs.vision.is_empty());
        let decided = if self.sensors.safe(now) {
            // Driving blind: stand still, handler off, no kick, until the hardware speaks again.
            self.goto.reset();
            RobotCommand::HALT
        } else {
            self.decide(now)
        };
        let cmd = self.kick_hold.apply(now, decided);
        let cmd = match &self.calibration {
            Some(c) => c.command(cmd),
            None => cmd,
        };
        let share =
            (now >= self.next_share_us && self.fusion.self_pose.is_initialized()).then(|| {
                self.next_share_us = now + self.cfg.play.share_period_us;
                self.share(now)
            });
        BrainOutput { cmd, share }
    }

    fn hear(&mut self, now: Micros, id: RobotId, share: &TeamShare) {
        if id == self.cfg.id {
            return;
        }
        if let Some(k) = share.push.kick {
            self.take_kick(&k);
        }
        // Late frames can arrive out of order: the merge keeps the newest by the sender's stamp,
        // and the handshake hears only what the merge took.
        if !self.team.hear(id, share, now) {
            return;
        }
        let period = self.cfg.play.share_period_us;
        self.links.heard(id, share.t_us, period);
        self.obstacle_cache.invalidate();
        let Some(partner_tag) = self.partner_tag() else {
            return;
        };
        if share.role == partner_tag {
            let floor = self.cfg.play.handshake.partner_lost_us;
            let lost_us = self.links.silence_us(id, floor, period);
            if let Some(p) = &mut self.passer {
                p.hs.follow_link(lost_us);
                p.hear(now, share);
            }
            if let Some(p) = &mut self.pusher {
                p.hs.follow_link(lost_us);
                p.hear(now, share);
            }
        }
    }

    /// A referee command, `for_us` when its `targetTeam` is our team or both (docs/src/architecture/referee.md).
    pub fn referee(
        &mut self,
        now: Micros,
        command: dynpush_proto::refbox::Command,
        for_us: bool,
        robot: Option<RobotId>,
    ) {
        if command == dynpush_proto::refbox::Command::IsAlive
            && for_us
            && robot == Some(self.cfg.id)
        {
            self.signal_until_us = now + SIGNAL_US;
        }
        self.referee = self.referee.after(command, for_us, robot, self.cfg.id);
        self.cadence.wake();
        match command {
            dynpush_proto::refbox::Command::Start => {
                let ball = self.team_ball(now).map(|b| b.pos);
                if let Some(r) = &mut self.restart {
                    r.start(now, ball);
                }
            }
            c => {
                if let Some(kind) = SetPiece::from_command(c) {
                    self.restart = Some(Restart::given(kind, for_us));
                } else if matches!(
                    c,
                    dynpush_proto::refbox::Command::Stop
                        | dynpush_proto::refbox::Command::HalfTime
                        | dynpush_proto::refbox::Command::EndGame
                        | dynpush_proto::refbox::Command::Reset
                ) {
                    self.restart = None;
                }
            }
        }
    }

    /// Play is held by the referee.
    pub fn referee_stopped(&self) -> bool {
        self.referee != RefereeMode::Play
    }

    /// A teammate left the team (liveliness token gone): forget it and, when it was the push
    /// partner, abort the play at once (issue 4: within 300 ms of the partner vanishing).
    pub fn peer_vanished(&mut self, now: Micros, id: RobotId) {
        let Some(gone) = self.team.forget(id) else {
            return;
        };
        self.obstacle_cache.invalidate();
        self.cadence.wake();
        let Some(partner_tag) = self.partner_tag() else {
            return;
        };
        if gone.role != partner_tag {
            return;
        }
        if let Some(p) = &mut self.passer {
            p.hs.partner_vanished(now);
        }
        if let Some(p) = &mut self.pusher {
            p.hs.partner_vanished(now);
        }
    }

    /// A teammate's (or our own) kick as a prior for the ball filter: the kicker's command is
    /// known to a few per cent and a degree or two, far better than a ball seen end-on.
    fn take_kick(&mut self, k: &dynpush_proto::team::KickShare) {
        if self.kick_seen_us.is_some_and(|t| t >= k.t_us) {
            return;
        }
        self.kick_seen_us = Some(k.t_us);
        let vel = Vec2::new(k.vel[0], k.vel[1]);
        let speed = vel.norm();
        let sigma_v = self.cfg.kicker.speed_sigma_rel * speed + 0.05;
        self.fusion
            .ball
            .inject(k.t_us, Vec2::new(k.from[0], k.from[1]), vel, 0.03, sigma_v);
    }

    fn decide(&mut self, now: Micros) -> RobotCommand {
        if !self.fusion.self_pose.is_initialized() {
            // Not localised yet: do nothing rather than drive blind.
            self.goto.reset();
            return RobotCommand::HALT;
        }
        let team_mode = matches!(
            self.referee,
            RefereeMode::Play | RefereeMode::Stand | RefereeMode::KeepClear { .. }
        );
        if self.team_play.is_some() && team_mode {
            let obstacles = self.obstacles(now);
            let out = self.team_output(now, &obstacles);
            return self.drive(now, out, &obstacles);
        }
        if self.referee != RefereeMode::Play {
            return self.obey_referee(now);
        }
        let pose = self.fusion.pose(now);
        let vel = self.fusion.velocity();
        // Once per tick, and only for roles that drive to targets or play.
        let obstacles = if matches!(self.role, Role::Idle | Role::Drive { .. }) {
            Vec::new()
        } else {
            self.obstacles(now)
        };
        let out = match self.role.clone() {
            Role::Idle => PlayOutput::stop(false),
            Role::Goto { target } => PlayOutput::goto(target, self.cfg.robot.v_max_mps, false),
            Role::Drive { vel } => PlayOutput {
                motion: Motion::Velocity(vel),
                handler_on: false,
                kick_effort: 0.0,
            },
            Role::Kick { target, speed_mps } => {
                let ball = self.ball(now);
                let k = self.kick.tick(
                    now,
                    &self.cfg,
                    pose,
                    ball,
                    self.fusion.ball_held,
                    target,
                    speed_mps,
                );
                PlayOutput {
                    motion: k
                        .goal
                        .map_or(Motion::Stop, |(target, v_max_mps)| Motion::Goto {
                            target,
                            v_max_mps,
                        }),
                    handler_on: k.handler_on,
                    kick_effort: k.kick_effort,
                }
            }
            Role::AttackerMain | Role::AttackerAssist => self.play(now, pose, vel, &obstacles),
            Role::Team => PlayOutput::stop(false),
        };
        self.drive(now, out, &obstacles)
    }

    /// The play's output as a wheel command: the goto action around the obstacles, or the
    /// play's own velocity.
    fn drive(&mut self, now: Micros, out: PlayOutput, obstacles: &[Circle]) -> RobotCommand {
        let pose = self.fusion.pose(now);
        let vel = self.fusion.velocity();
        let v = match out.motion {
            Motion::Stop => {
                self.goto.reset();
                FieldVel::default()
            }
            Motion::Goto { target, v_max_mps } => self
                .goto
                .command(now, pose, vel, target, obstacles, v_max_mps),
            Motion::Velocity(v) => {
                self.goto.note(now, v);
                v
            }
        };
        let r = v.to_robot(pose.heading_rad);
        RobotCommand {
            vx_mps: r.v_mps.x,
            vy_mps: r.v_mps.y,
            omega_radps: r.omega_radps,
            kick_effort: out.kick_effort,
            handler_on: out.handler_on,
        }
    }

    /// Standing, keeping clear, parking or leaving, as the referee asks: the goto action around
    /// the obstacles, the handler off (a ball in the mouth is let go), no kick.
    fn obey_referee(&mut self, now: Micros) -> RobotCommand {
        let pose = self.fusion.pose(now);
        let ball = self.ball(now).map(|b| b.pos);
        let target = self
            .referee
            .target(&self.cfg.field, self.cfg.team, self.cfg.id, pose, ball);
        let Some(target) = target else {
            self.goto.reset();
            return RobotCommand::HALT;
        };
        let obstacles = self.obstacles(now);
        let vel = self.fusion.velocity();
        let v = self.goto.command(
            now,
            pose,
            vel,
            target,
            &obstacles,
            self.cfg.robot.v_max_mps * 0.6,
        );
        let r = v.to_robot(pose.heading_rad);
        RobotCommand {
            vx_mps: r.v_mps.x,
            vy_mps: r.v_mps.y,
            omega_radps: r.omega_radps,
            kick_effort: 0.0,
            handler_on: false,
        }
    }

    fn play(
        &mut self,
        now: Micros,
        pose: Pose2,
        vel: FieldVel,
        obstacles: &[Circle],
    ) -> PlayOutput {
        // A ball out of our own camera's range may be in a teammate's.
        let ball = self.ball(now).or_else(|| self.team_ball(now));
        let Some(partner_tag) = self.partner_tag() else {
            return PlayOutput::stop(false);
        };
        let as_passer = partner_tag == RoleTag::AttackerAssist;
        // The merge iterates by id: the lowest-numbered partner wins when two claim the role.
        let partner = self
            .team
            .fresh_mates(now)
            .find(|(_, s, _)| s.role == partner_tag)
            .map(|(_, s, heard)| (s, heard));
        let game = self.team_play.is_some();
        if game && !as_passer {
            // The pusher pushes where the passer's plan says.
            if let Some((s, _)) = partner {
                self.push_life.aim = Some(Vec2::new(s.push.push_target[0], s.push.push_target[1]));
            }
        }
        let push_target = self.push_target();
        let ctx = PlayContext {
            now,
            brain: &self.cfg,
            pose,
            vel,
            ball,
            ball_held: self.fusion.ball_held,
            obstacles,
            partner,
            push_target,
            aim_open_goal: game,
        };
        let out = match (as_passer, &mut self.passer, &mut self.pusher) {
            (true, Some(p), _) => {
                let was = p.declined;
                let out = p.tick(&ctx);
                if p.declined && !was {
                    self.push_declines += 1;
                }
                out
            }
            (false, _, Some(p)) => p.tick(&ctx),
            _ => PlayOutput::stop(false),
        };
        if let Some(k) = self
            .passer
            .as_ref()
            .filter(|_| as_passer)
            .and_then(|p| p.kick)
        {
            self.take_kick(&k);
        }
        out
    }

    /// This robot's own obstacle tracks, predicted to `now`.
    fn own_tracks(&self, now: Micros) -> Vec<TrackReport> {
        self.fusion
            .obstacles
            .at(now)
            .into_iter()
            .map(|t| TrackReport {
                source: self.cfg.id,
                pos: t.pos,
                vel: t.vel,
                pos_sigma_m: t.pos_sigma_m,
                radius_m: t.radius_m,
                t_us: now,
                seen_us: t.last_seen_us,
            })
            .collect()
    }

    /// The team's obstacles (docs/src/architecture/worldmodel.md): this robot's tracks merged with its teammates' shared
    /// ones, teammates and itself taken out. An opponent hidden from this robot behind another
    /// is still avoided and kept out of its pass lanes.
    pub fn obstacles(&self, now: Micros) -> Vec<Circle> {
        self.obstacle_cache.circles(now, || {
            self.team
                .obstacles(&self.own_tracks(now), Some(self.fusion.pose(now).pos), now)
        })
    }

    /// Our own tracks with the teammates taken out (docs/src/architecture/worldmodel.md), at `now`.
    fn own_tracks_without_mates(&self, now: Micros) -> Vec<TrackReport> {
        let mates: Vec<Vec2> = self.team.mate_positions(now).collect();
        self.own_tracks(now)
            .into_iter()
            .filter(|t| !is_a_robot(t.pos, &mates))
            .collect()
    }

    /// What this robot alone knows of the obstacles (its tracks predicted to now, teammates
    /// out): the lab's yardstick for the merge.
    pub fn own_obstacles(&self, now: Micros) -> Vec<Circle> {
        self.own_tracks_without_mates(now)
            .iter()
            .map(|t| Circle {
                centre: t.pos,
                radius_m: t.radius_m,
            })
            .collect()
    }

    /// The ball as this robot believes it is; a held ball sits in our own mouth.
    pub fn ball(&self, now: Micros) -> Option<BallEstimate> {
        if self.fusion.ball_held {
            let pose = self.fusion.pose(now);
            let mouth = self.cfg.robot.face_distance_m + self.cfg.ball_radius_m
                - self.cfg.robot.mouth_depth_m;
            return Some(BallEstimate {
                pos: pose.robot_to_field(Vec2::new(mouth, 0.0)),
                vel: self.fusion.velocity().v_mps,
                decel_mps2: self
                    .fusion
                    .ball(now)
                    .map_or(self.cfg.ball_filter.a_prior_mps2, |b| b.decel_mps2),
                pos_sigma_m: 0.01,
                vel_sigma_mps: 0.01,
                t_us: now,
            });
        }
        self.fusion.ball(now)
    }

    pub fn status(&self, now: Micros) -> BrainStatus {
        let hs = self.handshake();
        BrainStatus {
            role: self.role_now(),
            phase: match (&self.role, hs) {
                (Role::Kick { .. }, _) => self.kick.phase.name(),
                (_, Some(hs)) => hs.state.name(),
                _ => "-",
            },
            pose: self.fusion.pose(now).to_array(),
            ball: self.ball(now),
            ball_filter: self.fusion.ball.stats,
            ball_held: self.fusion.ball_held,
            obstacles: self.obstacles(now).len(),
            aborts: hs.map_or(0, |h| h.aborts),
            push_declines: self.push_declines,
            team: self.team_play.as_ref().map(TeamPlay::status),
            sensors: self.sensors.stats(),
            calibrated: self.calibration.is_some(),
        }
    }
}
