//! The ball player (`attacker_main`): get the ball, then the skill selector of report §2.2.2.1
//! over shoot, pass, dribble and depth pass + dynamic push (chance × tunable weight, the running
//! skill favoured against switching). Without the ball: meet it on its path, or, when an
//! opponent holds it, block its way to our goal. Every skill has a budget and ends or is
//! chosen again when it runs out: nothing waits forever.

use serde::Serialize;

use super::role_assignment::intercept;
use crate::clock::Micros;
use crate::config::{BrainConfig, TeamPlayParams};
use crate::field::GoalSide;
use crate::fusion::BallEstimate;
use crate::geom::{Circle, FieldVel, Pose2, Vec2};
use crate::lanes::{best_pass, lane_clearance, shot_aim_past_keeper};
use crate::motion::MotionLimits;
use crate::play::{fetch_ball, select, KickPhase, KickSkill, PlayOutput};
use crate::push::arrival::start_speed_for;

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, strum::IntoStaticStr, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum BallSkill {
    Fetch,
    Block,
    Shoot,
    Pass,
    Dribble,
    /// Depth pass + dynamic push: the push play runs (the passer's state machine).
    Push,
}

impl BallSkill {
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// A shot or a pass is aimed and kicked within this long, else chosen again.
const KICK_BUDGET_US: Micros = 2_500_000;
/// Dribbles: at most this far from where the ball was taken (MSL limits dribbling to 3 m; the
/// automatic referee whistles beyond that) and this long.
pub const DRIBBLE_LIMIT_M: f64 = 2.5;
const DRIBBLE_BUDGET_US: Micros = 3_000_000;
const DRIBBLE_STEP_M: f64 = 1.5;
const DRIBBLE_MPS: f64 = 1.2;
/// The selection is looked at again this often while a skill runs.
const RESELECT_US: Micros = 400_000;
/// A ball faster than this is met on its path instead of driven at.
const ROLLING_MPS: f64 = 0.6;
/// Passes arrive at about this speed (the receiver's handler takes up to its capture speed).
const PASS_ARRIVAL_MPS: f64 = 1.6;

/// What the team play tells the ball player about the rest of the team this tick.
#[derive(Clone)]
pub struct BallContext<'a> {
    pub now: Micros,
    pub cfg: &'a BrainConfig,
    pub params: &'a TeamPlayParams,
    pub pose: Pose2,
    pub vel: FieldVel,
    pub ball: Option<BallEstimate>,
    pub held: bool,
    pub obstacles: &'a [Circle],
    /// Teammates a pass can go to (keeper left out), field frame.
    pub receivers: &'a [(u8, Vec2)],
    pub attack_goal: GoalSide,
    pub own_goal: Vec2,
    /// An opponent holds (or is on) the ball.
    pub opponent_on_ball: bool,
    /// The chance of a depth pass + push from here (0 when the push is off or not feasible),
    /// asked for only when the skills are weighed (every 400 ms, not every tick: it looks at
    /// lanes to the goal).
    pub push_chance: &'a dyn Fn() -> f64,
    /// Our restart is being taken: the taker must pass (MSL: no direct goal from a restart).
    pub must_pass: bool,
}

/// One tick's decision of the ball player.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallDecision {
    pub out: PlayOutput,
    /// Start the push play (the team play hands the tick to the passer).
    pub start_push: bool,
}

#[derive(Debug, Clone, Default)]
pub struct BallPlay {
    pub skill: Option<BallSkill>,
    since_us: Micros,
    next_select_us: Micros,
    target: Vec2,
    speed_mps: f64,
    /// The receiver of the running pass.
    pub pass_to: Option<u8>,
    took_ball_at: Option<Vec2>,
    kick: KickSkill,
    /// Kicks asked for, by what they were (the lab and the status count them).
    pub last_kick: Option<(BallSkill, Micros)>,
}

impl BallPlay {
    pub fn skill_name(&self) -> &'static str {
        self.skill.map_or("-", BallSkill::name)
    }

    /// Leaves the ball (another robot is the ball player now).
    pub fn reset(&mut self) {
        *self = BallPlay {
            last_kick: self.last_kick,
            ..BallPlay::default()
        };
    }

    pub fn tick(&mut self, c: &BallContext) -> BallDecision {
        if !c.held {
            return BallDecision {
                out: self.without_ball(c),
                start_push: false,
            };
        }
        let took = *self.took_ball_at.get_or_insert(c.pose.pos);
        let dribbled = c.pose.pos.distance(took);
        let expired = match self.skill {
            Some(BallSkill::Shoot | BallSkill::Pass) => c.now >= self.since_us + KICK_BUDGET_US,
            Some(BallSkill::Dribble) => {
                c.now >= self.since_us + DRIBBLE_BUDGET_US
                    || c.pose.pos.distance(self.target) < 0.15
                    || dribbled >= DRIBBLE_LIMIT_M
            }
            Some(BallSkill::Push) => true,
            _ => true,
        };
        if expired || c.now >= self.next_select_us {
            self.next_select_us = c.now + RESELECT_US;
            if self.select(c, dribbled, expired) == BallSkill::Push {
                return BallDecision {
                    out: PlayOutput::stop(true),
                    start_push: true,
                };
            }
        }
        BallDecision {
            out: self.run_skill(c),
            start_push: false,
        }
    }

    /// Without the ball: block an opponent's way to our goal, else fetch it.
    fn without_ball(&mut self, c: &BallContext) -> PlayOutput {
        self.took_ball_at = None;
        // A kick just asked for: wait for the ball to leave before fetching it again.
        if matches!(self.skill, Some(BallSkill::Shoot | BallSkill::Pass))
            && self.kick.phase == KickPhase::Kicked
        {
            self.skill = None;
        }
        let Some(b) = c.ball else {
            return PlayOutput::stop(true);
        };
        if c.opponent_on_ball {
            self.set(c.now, BallSkill::Block);
            let away = (c.own_goal - b.pos)
                .normalized()
                .unwrap_or(Vec2::new(0.0, -1.0));
            let pos = b.pos + away * 0.8;
            return PlayOutput::goto(
                Pose2 {
                    pos,
                    heading_rad: (b.pos - pos).angle(),
                },
                c.cfg.robot.v_max_mps,
                true,
            );
        }
        self.set(c.now, BallSkill::Fetch);
        self.fetch(c, &b)
    }

    /// One tick of the skill chosen with the ball: aim and kick, or dribble.
    fn run_skill(&mut self, c: &BallContext) -> PlayOutput {
        match self.skill {
            Some(BallSkill::Shoot | BallSkill::Pass) => {
                let k = self.kick.tick(
                    c.now,
                    c.cfg,
                    c.pose,
                    c.ball,
                    true,
                    self.target,
                    self.speed_mps,
                );
                if k.kick_effort > 0.0 {
                    self.last_kick = Some((self.skill.unwrap_or(BallSkill::Shoot), c.now));
                }
                PlayOutput {
                    motion: k
                        .goal
                        .map_or(crate::play::Motion::Stop, |(target, v_max_mps)| {
                            crate::play::Motion::Goto { target, v_max_mps }
                        }),
                    handler_on: k.handler_on,
                    kick_effort: k.kick_effort,
                }
            }
            Some(BallSkill::Dribble) => {
                let heading = (self.target - c.pose.pos).angle();
                PlayOutput::goto(
                    Pose2 {
                        pos: self.target,
                        heading_rad: heading,
                    },
                    DRIBBLE_MPS,
                    true,
                )
            }
            _ => PlayOutput::stop(true),
        }
    }

    fn set(&mut self, now: Micros, s: BallSkill) {
        if self.skill != Some(s) {
            self.skill = Some(s);
            self.since_us = now;
            self.kick = KickSkill::default();
            self.pass_to = None;
        }
    }

    /// Meets a rolling ball on its path, mouth toward it; drives onto a still one.
    fn fetch(&self, c: &BallContext, b: &BallEstimate) -> PlayOutput {
        if b.vel.norm() < ROLLING_MPS {
            let (target, v) = fetch_ball(c.cfg, c.pose, b.pos);
            return PlayOutput::goto(target, v, true);
        }
        let lim = MotionLimits::from_robot(&c.cfg.robot);
        let i = intercept(c.pose.pos, c.vel.v_mps, b, &lim);
        let facing = (-b.vel).normalized().unwrap_or(c.pose.forward());
        let mouth = c.cfg.robot.face_distance_m + c.cfg.ball_radius_m - c.cfg.robot.mouth_depth_m;
        PlayOutput::goto(
            Pose2 {
                pos: i.point - facing * mouth,
                heading_rad: facing.angle(),
            },
            c.cfg.robot.v_max_mps,
            true,
        )
    }

    /// Weighs the skills with the ball and starts the winner.
    fn select(&mut self, c: &BallContext, dribbled: f64, expired: bool) -> BallSkill {
        let w = &c.params.weights;
        let br = c.cfg.ball_radius_m;
        let from = c.ball.map_or(c.pose.pos, |b| b.pos);
        let attack_dir = (c.cfg.field.goal_centre(c.attack_goal) - from)
            .normalized()
            .unwrap_or(Vec2::new(0.0, 1.0));
        let shot = (!c.must_pass)
            .then(|| shot_aim_past_keeper(&c.cfg.field, c.attack_goal, from, c.obstacles, br))
            .flatten();
        let pass = best_pass(from, c.receivers, c.obstacles, br, attack_dir);
        let dribble = (dribbled < DRIBBLE_LIMIT_M - 0.8 && !c.must_pass)
            .then(|| dribble_spot(c, from, attack_dir))
            .flatten();
        let options = [
            (BallSkill::Shoot, shot.map_or(0.0, |s| s.chance) * w.shoot),
            (BallSkill::Pass, pass.map_or(0.0, |p| p.chance) * w.pass),
            (BallSkill::Dribble, dribble.map_or(0.0, |d| d.1) * w.dribble),
            (BallSkill::Push, (c.push_chance)() * w.push),
        ];
        let running = if expired { None } else { self.skill };
        let (mut best, best_v) = select(&options, running, c.params.skill_hysteresis)
            .unwrap_or((BallSkill::Shoot, f64::NEG_INFINITY));
        if best_v <= 0.0 {
            // Nothing promising: a pass anywhere open beats losing the ball; else a shot.
            best = if pass.is_some() {
                BallSkill::Pass
            } else {
                BallSkill::Shoot
            };
        }
        if !expired && Some(best) == self.skill {
            return best;
        }
        self.set(c.now, best);
        let decel = c
            .ball
            .map_or(c.cfg.ball_filter.a_prior_mps2, |b| b.decel_mps2);
        match best {
            BallSkill::Shoot => {
                self.target = shot.map_or(c.cfg.field.goal_centre(c.attack_goal), |s| s.aim);
                self.speed_mps = c.cfg.kicker.max_speed_mps;
            }
            BallSkill::Pass => {
                let p = pass
                    .map(|p| (p.target, Some(p.to_id)))
                    .unwrap_or((from + attack_dir * 4.0, None));
                self.target = p.0;
                self.pass_to = p.1;
                self.speed_mps =
                    start_speed_for(PASS_ARRIVAL_MPS, decel, from.distance(p.0)).clamp(2.0, 6.5);
            }
            BallSkill::Dribble => {
                self.target = dribble.map_or(c.pose.pos, |d| d.0);
            }
            _ => {}
        }
        best
    }
}

/// Where to carry the ball: 1.5 m along the most open of seven headings around the attack
/// direction, with its chance.
fn dribble_spot(c: &BallContext, from: Vec2, attack_dir: Vec2) -> Option<(Vec2, f64)> {
    let f = &c.cfg.field;
    (-3..=3)
        .filter_map(|k| {
            let dir = attack_dir.rotated(k as f64 * 0.35);
            let to = from + dir * DRIBBLE_STEP_M;
            if to.x.abs() > f.half_width() - 0.7 || to.y.abs() > f.half_length() - 0.7 {
                return None;
            }
            let clear = lane_clearance(from, to + dir * 0.6, c.obstacles, 0.3);
            (clear > 0.0).then(|| {
                let gain = dir.dot(attack_dir);
                (to, (0.25 + 0.25 * gain) * (clear / 0.8).min(1.0))
            })
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
}
