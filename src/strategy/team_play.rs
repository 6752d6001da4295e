//! One robot's part in the team (DESIGN §11): assign the team's roles from this robot's picture,
//! then act its own — keeper, defenders and attacker assist by position (mu-fields), the ball
//! player by its skill selector — in open play and at every restart, for and against.
//!
//! The decision runs at three rates, each as often as its inputs change enough to matter: the
//! ball player and the keeper every tick (the ball moves), the role assignment every 20 ms,
//! the mu-field positions every 100 ms (a share period: the picture of the others changes at
//! that rate) or when the role changes.

use dynpush_proto::RobotId;
use serde::Serialize;

use super::ball_play::{BallContext, BallPlay};
use super::formation::{anchors, outside, Situation, RESTART_DISTANCE_M};
use super::keeper::keeper_target;
use super::positioning::{position_target, PositionField, PositionPlan};
use super::restart::{Restart, SetPiece};
use super::role_assignment::{Member, RoleAssigner};
use super::set_play::{is_set_play, SetPlay, SetPlaySearch, SET_PLAY_PERIOD_US};
use super::{TeamFrame, TeamRole};
use crate::clock::Micros;
use crate::config::BrainConfig;
use crate::field::GoalSide;
use crate::fusion::BallEstimate;
use crate::geom::{Circle, FieldVel, Pose2, Vec2};
use crate::motion::MotionLimits;
use crate::play::{
    PassRace, PlayOutput, PushState, SlicedSpots, SpotQuery, GAME_CHECKS_PER_TICK,
    GAME_ROWS_PER_TICK,
};

const ASSIGN_PERIOD_US: Micros = 20_000;
const POSITION_PERIOD_US: Micros = 100_000;
/// The ball player looks for a push's spot again this often while one may be chosen (its skill
/// selector chooses every 400 ms) ...
const CHANCE_PERIOD_US: Micros = 100_000;
/// ... and a spot found longer ago than this says nothing of now.
const CHANCE_STALE_US: Micros = 250_000;
/// An opponent this close to the ball (centre to ball edge) is on it.
const ON_BALL_M: f64 = 0.45;
/// The taker waits this far behind the ball until START (it may not touch it before).
const TAKER_BACK_M: f64 = 0.65;

/// A teammate as this robot hears it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MateInfo {
    pub id: RobotId,
    pub pos: Vec2,
    pub vel: Vec2,
    pub holds_ball: bool,
    pub role: Option<TeamRole>,
    pub push_state: Option<PushState>,
    pub push_attempt: u16,
}

/// Everything the team play sees in one tick.
#[derive(Debug, Clone)]
pub struct TeamPlayInput<'a> {
    pub now: Micros,
    pub cfg: &'a BrainConfig,
    pub pose: Pose2,
    pub vel: FieldVel,
    /// The ball as the team knows it (own sighting, else the teammates').
    pub ball: Option<BallEstimate>,
    pub held: bool,
    /// The merged obstacles: the opponents.
    pub obstacles: &'a [Circle],
    pub mates: &'a [MateInfo],
    /// The referee lets play go on (START); false while it stands the game (a stoppage,
    /// a restart being prepared).
    pub play_on: bool,
    pub restart: Option<Restart>,
    /// This robot's side of a push in progress, when it plays one.
    pub pushing: Option<TeamRole>,
}

/// What the brain should do this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TeamAction {
    Act(PlayOutput),
    /// Stand still (the referee stopped play, no restart to prepare).
    Halt,
    /// Begin (or go on with) the push as the passer.
    Passer,
    /// Join the push the ball player started, as the pusher, at its attempt.
    Pusher {
        attempt: u16,
    },
}

/// What a person (and the lab) sees of the team play.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TeamPlayStatus {
    pub role: &'static str,
    pub skill: &'static str,
    pub target: Option<[f64; 2]>,
}

#[derive(Debug, Clone, Default)]
pub struct TeamPlay {
    assigner: RoleAssigner,
    pub role: Option<TeamRole>,
    pub ball_play: BallPlay,
    next_assign_us: Micros,
    plan: Option<(TeamRole, Micros, PositionPlan)>,
    /// Our restart's push prepared (`set_play`): when searched, and the assist's waiting pose.
    set_play: Option<(Micros, Option<SetPlay>)>,
    /// The set play's search under way (it spans ticks).
    set_play_job: Option<SetPlaySearch>,
    /// The ball player's last look for a push's spot: when, and the best spot's value (none
    /// found: `None`).
    chance: Option<(Micros, Option<f64>)>,
    /// That look under way.
    chance_job: Option<SlicedSpots>,
    target: Option<Vec2>,
    /// After a push ends (done, declined, aborted) the ball player does not choose it again
    /// before this.
    no_push_until_us: Micros,
}

/// How long after a push the ball player does not try another.
const PUSH_COOLDOWN_US: Micros = 5_000_000;

impl TeamPlay {
    pub fn status(&self) -> TeamPlayStatus {
        TeamPlayStatus {
            role: self.role.map_or("-", TeamRole::name),
            skill: if self.role == Some(TeamRole::AttackerMain) {
                self.ball_play.skill_name()
            } else {
                "-"
            },
            target: self.target.map(Vec2::to_array),
        }
    }

    /// The coarse mu-field grid of the last position plan (for a heat map).
    pub fn position_plan(&self) -> Option<(TeamRole, &PositionPlan)> {
        self.plan.as_ref().map(|(r, _, p)| (*r, p))
    }

    /// The spot this robot (the assist at our restart) waits to push from, for its share.
    pub fn proposed_push_spot(&self) -> Option<Vec2> {
        self.set_play.and_then(|(_, sp)| sp).map(|sp| sp.spot)
    }

    /// The team's roles as this robot assigned them.
    pub fn assignment(&self) -> &[(RobotId, TeamRole)] {
        self.assigner.current()
    }

    /// This robot's side of a push ended.
    pub fn push_ended(&mut self, now: Micros) {
        self.no_push_until_us = now + PUSH_COOLDOWN_US;
        self.ball_play.reset();
    }

    pub fn tick(&mut self, c: &TeamPlayInput) -> TeamAction {
        let frame = TeamFrame::of(c.cfg.team);
        let field = c.cfg.field;
        let ball_pos = c.ball.map(|b| b.pos);
        let restart = c.restart.filter(|r| !r.taken(c.now, ball_pos));
        let our_set_play = restart.is_some_and(|r| r.ours && is_set_play(r.kind));
        let opponent_on_ball = c.ball.is_some_and(|b| {
            b.vel.norm() < 1.5
                && c.obstacles
                    .iter()
                    .any(|o| o.centre.distance(b.pos) < o.radius_m + ON_BALL_M)
        });
        let mate_holds = c.mates.iter().any(|m| m.holds_ball);
        let situation = match restart {
            Some(r) if r.ours => Situation::OurRestart(r.kind),
            Some(r) => Situation::TheirRestart(r.kind),
            None => {
                let in_their_half = ball_pos.is_some_and(|b| frame.to_team(b).y > 0.0);
                if c.held || mate_holds || (!opponent_on_ball && in_their_half) {
                    Situation::Attack
                } else {
                    Situation::Defend
                }
            }
        };
        let spots = anchors(frame, &field, situation, ball_pos.unwrap_or(Vec2::ZERO));

        if c.now >= self.next_assign_us || self.role.is_none() {
            self.next_assign_us = c.now + ASSIGN_PERIOD_US;
            let mut members: Vec<Member> = c
                .mates
                .iter()
                .map(|m| Member {
                    id: m.id,
                    pos: m.pos,
                    vel: m.vel,
                    holds_ball: m.holds_ball,
                    pushing_as: m
                        .push_state
                        .filter(|s| (PushState::Ready..=PushState::Push).contains(s))
                        .and(m.role)
                        .filter(|r| matches!(r, TeamRole::AttackerMain | TeamRole::AttackerAssist)),
                    claims: m.role,
                })
                .collect();
            members.push(Member {
                id: c.cfg.id,
                pos: c.pose.pos,
                vel: c.vel.v_mps,
                holds_ball: c.held,
                pushing_as: c.pushing,
                claims: self.role,
            });
            let lim = MotionLimits::from_robot(&c.cfg.robot);
            // A ball an opponent holds is pressed by the nearest robot: its path is its spot.
            self.assigner.assign(
                c.cfg.id,
                &members,
                c.cfg.play.team.keeper_id,
                c.ball.as_ref(),
                &spots,
                &lim,
            );
            let role = self.assigner.role_of(c.cfg.id);
            if role != self.role {
                if self.role == Some(TeamRole::AttackerMain) {
                    self.ball_play.reset();
                }
                self.role = role;
                self.plan = None;
                // A search begun in the old role answers nothing in the new one.
                (self.chance, self.chance_job) = (None, None);
                (self.set_play, self.set_play_job) = (None, None);
            }
        }
        let Some(role) = self.role else {
            return TeamAction::Halt;
        };
        if let Some(side) = c.pushing {
            if side == role {
                return match side {
                    TeamRole::AttackerMain => TeamAction::Passer,
                    _ => TeamAction::Pusher { attempt: 0 },
                };
            }
        }
        let stopped = !c.play_on;
        if stopped && restart.is_none_or(|r| r.started_us.is_some()) {
            // STOP, half time, the end: stand where we are.
            return TeamAction::Halt;
        }
        let ball_free_play = !stopped;
        let attack_goal = frame.attacked_goal();
        let own_goal = frame.to_field(Vec2::new(0.0, -field.half_length()));
        let keep_off = match situation {
            Situation::TheirRestart(SetPiece::DropBall)
            | Situation::OurRestart(SetPiece::DropBall)
                if stopped =>
            {
                1.0 + 0.3
            }
            Situation::TheirRestart(_) => RESTART_DISTANCE_M + 0.3,
            _ => 0.0,
        };
        let v_max = c.cfg.robot.v_max_mps;
        let face_ball = |pos: Vec2| {
            ball_pos
                .and_then(|b| (b - pos).normalized())
                .map_or(c.pose.heading_rad, Vec2::angle)
        };

        match role {
            TeamRole::Keeper => {
                let in_box = ball_pos.is_some_and(|b| {
                    let t = frame.to_team(b);
                    t.y < -field.half_length() + 2.0 && t.x.abs() < field.goal_width_m / 2.0 + 0.8
                });
                let slow = c.ball.is_some_and(|b| b.vel.norm() < 0.6);
                if ball_free_play && (c.held || (in_box && slow && !opponent_on_ball)) {
                    return TeamAction::Act(self.ball(
                        c,
                        attack_goal,
                        own_goal,
                        true,
                        false,
                        &|| 0.0,
                    ));
                }
                let t = keeper_target(frame, &field, c.ball.as_ref());
                self.target = Some(t.pos);
                TeamAction::Act(PlayOutput::goto(t, v_max, false))
            }
            TeamRole::AttackerMain => {
                if ball_free_play {
                    let must_pass = restart.is_some_and(|r| r.ours);
                    // Our restart is a depth pass's best chance: the opponents stand 3 m off
                    // the ball until it moves, where in open play they close the pass lane
                    // before the pusher is ready. The push is a pass (the pusher touches the
                    // ball before the goal), so the restart's rule holds.
                    let push_off = !c.cfg.play.team.push_skill || c.now < self.no_push_until_us;
                    let gate = (!push_off)
                        .then(|| push_gate(c, frame, our_set_play))
                        .flatten();
                    self.look_for_push(c, gate.as_ref().map(|(_, q)| q));
                    let found = self
                        .chance
                        .filter(|(t, _)| c.now <= t + CHANCE_STALE_US)
                        .and_then(|(_, v)| v);
                    let push_chance = || {
                        gate.as_ref()
                            .map_or(0.0, |(free, _)| chance_of(*free, found))
                    };
                    let out = self.ball(
                        c,
                        attack_goal,
                        own_goal,
                        must_pass,
                        opponent_on_ball,
                        &push_chance,
                    );
                    if self.ball_play.skill == Some(super::BallSkill::Push) {
                        return TeamAction::Passer;
                    }
                    return TeamAction::Act(out);
                }
                // Getting ready for the restart: ours, behind the ball facing the receiver;
                // theirs, goal side of the ball at the distance.
                let Some(b) = ball_pos else {
                    return TeamAction::Halt;
                };
                let pose = match situation {
                    Situation::OurRestart(_) => {
                        let receiver = c
                            .mates
                            .iter()
                            .find(|m| m.role == Some(TeamRole::AttackerAssist))
                            .map_or(spots[1], |m| m.pos);
                        let dir = (receiver - b).normalized().unwrap_or(Vec2::new(0.0, 1.0));
                        Pose2 {
                            pos: b - dir * (c.cfg.robot.face_distance_m + TAKER_BACK_M),
                            heading_rad: dir.angle(),
                        }
                    }
                    _ => {
                        let away = (own_goal - b).normalized().unwrap_or(Vec2::new(0.0, -1.0));
                        let pos = b + away * keep_off.max(1.3);
                        Pose2 {
                            pos,
                            heading_rad: face_ball(pos),
                        }
                    }
                };
                self.target = Some(pose.pos);
                TeamAction::Act(PlayOutput::goto(pose, v_max * 0.8, false))
            }
            TeamRole::AttackerAssist
                if ball_free_play && c.cfg.play.team.push_skill && c.pushing.is_none() =>
            {
                // The ball player started a push: join it.
                if let Some(m) = c.mates.iter().find(|m| {
                    m.role == Some(TeamRole::AttackerMain)
                        && m.push_state.is_some_and(|s| {
                            (PushState::Ready..=PushState::WaitForPass).contains(&s)
                        })
                }) {
                    return TeamAction::Pusher {
                        attempt: m.push_attempt,
                    };
                }
                TeamAction::Act(self.assist(c, frame, our_set_play, &spots, keep_off, face_ball))
            }
            TeamRole::AttackerAssist => {
                TeamAction::Act(self.assist(c, frame, our_set_play, &spots, keep_off, face_ball))
            }
            _ => TeamAction::Act(self.position(c, frame, role, &spots, keep_off, face_ball)),
        }
    }

    /// The ball player's look for a push's spot, a share of it each tick (`SlicedSpots`): a
    /// new look every `CHANCE_PERIOD_US` while `query` (the gate of `push_gate`) is open; none,
    /// and nothing kept, while it is shut.
    fn look_for_push(&mut self, c: &TeamPlayInput, query: Option<&SpotQuery>) {
        let Some(q) = query else {
            self.chance = None;
            self.chance_job = None;
            return;
        };
        if self.chance_job.is_none()
            && self
                .chance
                .is_none_or(|(t, _)| c.now >= t + CHANCE_PERIOD_US)
        {
            self.chance_job = Some(SlicedSpots::start(q, 1, true));
        }
        if let Some(job) = &mut self.chance_job {
            let (field, params) = (&c.cfg.field, &c.cfg.play.depth_pass);
            if let Some(found) = job.step(field, params, GAME_ROWS_PER_TICK, GAME_CHECKS_PER_TICK) {
                self.chance = Some((c.now, found.first().map(|p| p.value)));
                self.chance_job = None;
            }
        }
    }

    fn ball(
        &mut self,
        c: &TeamPlayInput,
        attack_goal: GoalSide,
        own_goal: Vec2,
        must_pass: bool,
        opponent_on_ball: bool,
        push_chance: &dyn Fn() -> f64,
    ) -> PlayOutput {
        let keeper = c.cfg.play.team.keeper_id;
        let receivers: Vec<(u8, Vec2)> = c
            .mates
            .iter()
            .filter(|m| Some(m.id) != keeper)
            .map(|m| (m.id, m.pos))
            .collect();
        let bc = BallContext {
            now: c.now,
            cfg: c.cfg,
            params: &c.cfg.play.team,
            pose: c.pose,
            vel: c.vel,
            ball: c.ball,
            held: c.held,
            obstacles: c.obstacles,
            receivers: &receivers,
            attack_goal,
            own_goal,
            opponent_on_ball,
            push_chance,
            must_pass,
        };
        let d = self.ball_play.tick(&bc);
        self.target = Some(match d.out.motion {
            crate::play::Motion::Goto { target, .. } => target.pos,
            _ => c.pose.pos,
        });
        d.out
    }

    /// The attacker assist: at our restart (prepared or not yet taken) it waits where the
    /// restart's push would go (`set_play`), else it takes its field's spot.
    fn assist(
        &mut self,
        c: &TeamPlayInput,
        frame: TeamFrame,
        our_set_play: bool,
        spots: &[Vec2; 3],
        keep_off: f64,
        face_ball: impl Fn(Vec2) -> f64,
    ) -> PlayOutput {
        let prepare = our_set_play && c.cfg.play.team.push_skill && c.now >= self.no_push_until_us;
        if !prepare {
            self.set_play = None;
            self.set_play_job = None;
        } else if let Some(b) = &c.ball {
            // The search spans ticks; till it ends the assist keeps to the last one's pose.
            if self.set_play_job.is_none()
                && self
                    .set_play
                    .is_none_or(|(t, _)| c.now >= t + SET_PLAY_PERIOD_US)
            {
                let (anchor, goal) = (spots[1], frame.attacked_goal());
                self.set_play_job = Some(SetPlaySearch::start(c.cfg, b, anchor, goal, c.obstacles));
            }
            let done = self.set_play_job.as_mut().and_then(|job| {
                job.step(c.cfg, b, c.pose, GAME_ROWS_PER_TICK, GAME_CHECKS_PER_TICK)
            });
            if let Some(sp) = done {
                self.set_play = Some((c.now, sp));
                self.set_play_job = None;
            }
            if let Some((_, Some(sp))) = self.set_play {
                self.target = Some(sp.wait.pos);
                return PlayOutput::goto(sp.wait, c.cfg.robot.v_max_mps, false);
            }
        }
        let role = TeamRole::AttackerAssist;
        self.position(c, frame, role, spots, keep_off, face_ball)
    }

    #[allow(clippy::too_many_arguments)]
    fn position(
        &mut self,
        c: &TeamPlayInput,
        frame: TeamFrame,
        role: TeamRole,
        spots: &[Vec2; 3],
        keep_off: f64,
        face_ball: impl Fn(Vec2) -> f64,
    ) -> PlayOutput {
        let slot = TeamRole::FIELD_ORDER
            .iter()
            .position(|r| *r == role)
            .unwrap_or(0);
        let due = self
            .plan
            .as_ref()
            .is_none_or(|(r, t, _)| *r != role || c.now >= t + POSITION_PERIOD_US);
        if due {
            let ball = c.ball.map_or(Vec2::ZERO, |b| b.pos);
            let mates: Vec<Vec2> = c.mates.iter().map(|m| m.pos).collect();
            let pf = PositionField {
                role,
                frame,
                field: c.cfg.field,
                ball,
                anchor: if keep_off > 0.0 {
                    outside(spots[slot], ball, keep_off)
                } else {
                    spots[slot]
                },
                opponents: c.obstacles,
                mates: &mates,
                ball_radius_m: c.cfg.ball_radius_m,
                keep_off_ball_m: keep_off,
            };
            self.plan = Some((role, c.now, position_target(&pf)));
        }
        let target = self.plan.as_ref().map_or(spots[slot], |(_, _, p)| p.target);
        self.target = Some(target);
        PlayOutput::goto(
            Pose2 {
                pos: target,
                heading_rad: face_ball(target),
            },
            c.cfg.robot.v_max_mps,
            false,
        )
    }
}

/// Whether a depth pass + dynamic push may work from here (the lab's drill family: 97–98 % of
/// the pushes tried with the passer in its own half or midfield, the pusher ahead, up to three
/// defenders about): the ball in the passer's region, the assist in or near the attacking half
/// and not marked. Gives how free the assist is (0–1) and the query of the spot search that
/// must also find a spot the passer's own search would take (`push_spots`: a lane past the
/// opponents standing now, a turn the push can make, an open part of the goal from it; run
/// beside the ticks by `TeamPlay::look_for_push`). The chance is then
/// 0.9 · free · (0.6 + 0.4 · the spot's value). Without such a spot the passer declines after
/// its budget and the ball has waited for nothing: in games the ball player is pressed, and of
/// the pushes chosen on lanes to the assist alone 18 of 19 were declined.
fn chance_of(free: f64, best_spot_value: Option<f64>) -> f64 {
    best_spot_value.map_or(0.0, |v| 0.9 * free * (0.6 + 0.4 * v.clamp(0.0, 1.0)))
}

fn push_gate<'a>(
    c: &TeamPlayInput<'a>,
    frame: TeamFrame,
    restart: bool,
) -> Option<(f64, SpotQuery<'a>)> {
    let b = c.ball?;
    let field = &c.cfg.field;
    let hl = field.half_length();
    let bt = frame.to_team(b.pos);
    // A throw-in is taken on the side line; in open play a ball that near the line is pressed
    // against it.
    let line_m = if restart { 0.0 } else { 1.0 };
    let far_y = if restart { hl } else { hl * 0.25 };
    if !(-hl * 0.7..=far_y).contains(&bt.y) || bt.x.abs() > field.half_width() - line_m {
        return None;
    }
    let assist = c
        .mates
        .iter()
        .find(|m| m.role == Some(TeamRole::AttackerAssist))?;
    // The passer plans a spot the pusher reaches in time: it need not be there yet, only on its
    // way up (the family's pushers start anywhere in the attacking half, level with the ball).
    let at = frame.to_team(assist.pos);
    if !restart && (at.y < -1.0 || at.y - bt.y < 1.0) {
        return None;
    }
    let marked = c
        .obstacles
        .iter()
        .map(|o| o.centre.distance(assist.pos) - o.radius_m)
        .fold(f64::INFINITY, f64::min);
    let free = ((marked - 0.4) / 1.0).clamp(0.0, 1.0);
    if free == 0.0 {
        return None;
    }
    let q = SpotQuery {
        field,
        params: &c.cfg.play.depth_pass,
        ball: b.pos,
        pusher: assist.pos,
        push_target: field.goal_centre(frame.attacked_goal()),
        aim_open_goal: true,
        obstacles: c.obstacles,
        ball_radius_m: c.cfg.ball_radius_m,
        race: Some(PassRace::of(c.cfg)),
    };
    Some((free, q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::WorldParams;
    use crate::play::{push_spots, PlayParams};
    use dynpush_proto::Team;

    fn cfg() -> BrainConfig {
        BrainConfig::on_hardware(
            Team::A,
            4,
            crate::field::Field::MSL2014,
            &WorldParams::default(),
            PlayParams::default(),
        )
    }

    fn chance(obstacles: &[Circle], assist: Vec2) -> f64 {
        chance_at(Vec2::new(-2.0, -2.0), obstacles, assist, false)
    }

    fn chance_at(ball: Vec2, obstacles: &[Circle], assist: Vec2, set_play: bool) -> f64 {
        let cfg = cfg();
        let mates = [MateInfo {
            id: 5,
            pos: assist,
            vel: Vec2::ZERO,
            holds_ball: false,
            role: Some(TeamRole::AttackerAssist),
            push_state: None,
            push_attempt: 0,
        }];
        let input = TeamPlayInput {
            now: 0,
            cfg: &cfg,
            pose: Pose2 {
                pos: ball - Vec2::new(0.0, 0.3),
                heading_rad: std::f64::consts::FRAC_PI_2,
            },
            vel: FieldVel::default(),
            ball: Some(BallEstimate {
                pos: ball,
                vel: Vec2::ZERO,
                decel_mps2: 0.6,
                pos_sigma_m: 0.02,
                vel_sigma_mps: 0.02,
                t_us: 0,
            }),
            held: true,
            obstacles,
            mates: &mates,
            play_on: true,
            restart: None,
            pushing: None,
        };
        let frame = TeamFrame::of(Team::A);
        let one_go = push_gate(&input, frame, set_play).map_or(0.0, |(free, q)| {
            chance_of(free, push_spots(&q, 1).0.first().map(|p| p.value))
        });
        // The team play's own look, a share a tick, finds the same.
        let mut tp = TeamPlay::default();
        let gate = push_gate(&input, frame, set_play);
        let mut ticks = 0;
        while tp.chance.is_none() && ticks < 10_000 {
            tp.look_for_push(&input, gate.as_ref().map(|(_, q)| q));
            ticks += 1;
        }
        let sliced = gate.map_or(0.0, |(free, _)| {
            assert!(ticks > 1, "a look in one tick");
            chance_of(free, tp.chance.and_then(|(_, v)| v))
        });
        assert_eq!(sliced, one_go);
        one_go
    }

    fn robot(x: f64, y: f64) -> Circle {
        Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.26,
        }
    }

    #[test]
    fn the_push_is_a_chance_only_where_the_passer_would_find_a_spot() {
        let keeper = [robot(0.0, 8.3)];
        let open = chance(&keeper, Vec2::new(2.5, 3.0));
        assert!(open > 0.5, "free ball player, assist ahead: {open}");
        // The assist marked: no push.
        assert_eq!(
            chance(&[keeper[0], robot(2.8, 3.3)], Vec2::new(2.5, 3.0)),
            0.0
        );
        // The assist behind the ball: no push.
        assert_eq!(chance(&keeper, Vec2::new(2.5, -4.0)), 0.0);
        // Opponents ringing the ball's front 0.8 m off: every lane into their half shut, so
        // no spot, so no push (the passer would only decline after its budget).
        let mut wall: Vec<Circle> = (0..=4)
            .map(|k| {
                let a = k as f64 * std::f64::consts::FRAC_PI_4;
                robot(-2.0 + 0.8 * a.cos(), -2.0 + 0.8 * a.sin())
            })
            .collect();
        wall.push(keeper[0]);
        assert_eq!(chance(&wall, Vec2::new(2.5, 3.0)), 0.0);
    }

    #[test]
    fn a_throw_in_on_the_line_is_a_push_chance_where_open_play_there_is_none() {
        let keeper = [robot(0.0, 8.7)];
        let on_line = Vec2::new(5.75, 3.0);
        let assist = Vec2::new(3.75, 4.2);
        assert_eq!(chance_at(on_line, &keeper, assist, false), 0.0);
        let set_play = chance_at(on_line, &keeper, assist, true);
        assert!(set_play > 0.3, "our throw-in, the assist free: {set_play}");
    }
}
