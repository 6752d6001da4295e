//! The passer (`attacker_main`): get the ball, agree with the pusher, find a depth pass with the
//! mu-field and its check, wait until the pusher is in place, aim and kick.

use dynpush_proto::team::{KickShare, PushShare, TeamShare};

use super::ball_search::BallSearch;
use super::fetch_ball;
use super::handshake::{Handshake, PushState};
use super::kick_skill::KickSkill;
use super::obstacle_drift::ObstacleDrift;
use super::pass_race::PassRace;
use super::push_plan::{dynpush_plan, PlanGeometry, PushPlan, PASS_RUN_UP};
use super::push_spots::{SpotQuery, SpotSearch, LANE_MARGIN_M, SEARCH_ROWS_PER_TICK};
use super::skill_selector::{Skill, SkillSelector};
use super::{Planner, PlayContext, PlayOutput, SAME_INTERCEPT_M};
use crate::clock::Micros;
use crate::geom::{segment_distance, wrap_angle, Circle, Pose2, Vec2};
use crate::lanes::shot_aim;
use crate::motion::BangBang1D;
use crate::mu::{MuGrid, Peak};
use crate::push::arrival::{arrival_time, speed_after, start_speed_for};
use crate::push::depth_pass::{lane_clear, moving_lane_clear, RollingLane};
use crate::push::kick_effort::kick_effort;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PassPlan {
    pub intercept: Vec2,
    /// Planned ball speed at the intercept.
    pub arrival_mps: f64,
    pub value: f64,
    /// For `dynpush`, the pusher's plan the passer checked the lanes of.
    pub pusher_plan: Option<PushPlan>,
    /// Where the push sends the ball.
    pub push_target: Vec2,
}

/// Heading error within which the passer kicks ...
const AIM_RAD: f64 = 0.01;
/// ... for this many ticks in a row.
const AIM_TICKS: u32 = 20;
const CHECK_PERIOD_US: Micros = 100_000;
const MAX_REPOSITIONS: u32 = 3;
/// Opponents drifting slower than this stand, for the lane checks (the static check has them).
/// 0.1 m/s read standing opponents as walking often enough to cost the five-opponent drill
/// (86.3 % against 87.0 % over 300 trials; 0.3 m/s let walkers through on the family).
const WALKING_MPS: f64 = 0.2;
/// In a game, the ranking's candidate checks a tick (each a lane and a view of the goal past
/// nine robots, 2–4 µs; a whole ranking was up to 2 ms in one tick, `dynpush bench`). More than
/// the team play's background searches take (`GAME_CHECKS_PER_TICK`): no pass is kicked while
/// this search runs, and at 12 a tick it ran 60–80 ms (ten games against itself: 18 pushes
/// tried and 56 declined, against 20 and 42 before it was sliced, and 26 and 52 at 48).
const GAME_RANK_CHECKS_PER_TICK: usize = 48;
/// How many of the mu-field's best spots `dynpush` tries: the report keeps the top five;
/// `dynpush` also checks the run-up and the pushed lane, which rules more spots out, so it looks
/// further down the list.
const DYNPUSH_CANDIDATES: usize = 12;
/// In a game, the time a pusher still driving to its spot must have in hand when the pass goes:
/// it turns to the face's heading and runs up on the way.
const PUSHER_SPARE_S: f64 = 0.5;
/// A passer holding the ball that has looked this long (its repositions included) without a
/// depth pass whose lanes are clear declines the push rather than wait on and fail: the push is
/// not feasible from here (issue 14). Drills give the lanes time to open (opponents drift):
/// measured on the five-opponent drill over 500 trials, 5 s declined 55 and scored 86.0 %, 7 s
/// 41 and 87.4 %, 9 s 24 and 89.2 % (89.0 % before declines existed). In a game the team play
/// declines after 3 s (`brain::PUSH_DECLINE_US`): the ball cannot wait there.
pub const DECLINE_AFTER_US: Micros = 9_000_000;

#[derive(Debug, Clone)]
pub struct Passer {
    pub hs: Handshake,
    pub plan: Option<PassPlan>,
    pusher_ref: Option<Vec2>,
    next_check_us: Micros,
    aligned_ticks: u32,
    /// The kick as commanded, once given.
    pub kick: Option<KickShare>,
    repositions: u32,
    reposition_to: Option<Vec2>,
    selector: SkillSelector,
    /// The mu-field of the last search and its top five (for plots and status).
    pub last_search: Option<(MuGrid, Vec<Peak>)>,
    /// Gave the push up (`DECLINE_AFTER_US`); from then on the other skill runs.
    pub declined: bool,
    /// When this play first looked for a pass with the ball held.
    searching_since_us: Option<Micros>,
    /// How the opponents drift, for the lanes (`dynpush`).
    drift: ObstacleDrift,
    /// Where to look for a ball no one sees.
    search: BallSearch,
    /// After declining: a shot at the open part of the goal if there is one, else hold on.
    fallback: KickSkill,
    /// The spot search under way, if one is (it spans a few ticks).
    job: Option<SpotSearch>,
    /// The spot the pusher proposed before the push began (our restart's set play: it waits
    /// there already), tried before the mu-field's spots.
    pub proposal: Option<Vec2>,
}

impl Passer {
    pub fn new(hs: Handshake) -> Self {
        Passer {
            hs,
            plan: None,
            pusher_ref: None,
            next_check_us: 0,
            aligned_ticks: 0,
            kick: None,
            repositions: 0,
            reposition_to: None,
            selector: SkillSelector::default(),
            last_search: None,
            declined: false,
            searching_since_us: None,
            fallback: KickSkill::default(),
            search: BallSearch::default(),
            drift: ObstacleDrift::default(),
            proposal: None,
            job: None,
        }
    }

    pub fn hear(&mut self, now: Micros, share: &TeamShare) {
        self.hs.hear(now, share.push.state, share.push.attempt);
    }

    pub fn share(&self, target: Vec2) -> PushShare {
        PushShare {
            intercept: self.plan.as_ref().map(|p| p.intercept.to_array()),
            arrival_speed_mps: self.plan.as_ref().map_or(0.0, |p| p.arrival_mps),
            kick: self.kick,
            ..PushShare::new(
                self.hs.state as u8,
                self.hs.attempt,
                self.plan
                    .as_ref()
                    .map_or(target, |p| p.push_target)
                    .to_array(),
            )
        }
    }

    pub fn tick(&mut self, ctx: &PlayContext) -> PlayOutput {
        let now = ctx.now;
        if self.declined {
            return self.other_skill(ctx);
        }
        self.hs.step(now);
        match self.hs.state {
            PushState::GoToStart => {
                if ctx.ball_held {
                    self.hs.set(now, PushState::Ready);
                    return PlayOutput::stop(true);
                }
                match ctx.ball {
                    Some(b) => {
                        self.search.reset();
                        let (target, v) = fetch_ball(ctx.brain, ctx.pose, b.pos);
                        PlayOutput::goto(target, v, true)
                    }
                    None => PlayOutput::goto(
                        self.search.goal(&ctx.brain.field, ctx.pose),
                        ctx.brain.robot.v_max_mps,
                        true,
                    ),
                }
            }
            PushState::Ready => {
                self.reset_attempt();
                if !ctx.ball_held {
                    self.hs.set(now, PushState::GoToStart);
                }
                PlayOutput::stop(true)
            }
            PushState::DriveToPosition | PushState::WaitForPass => self.position_and_pass(ctx),
            PushState::Pass => {
                if self.kick.is_some_and(|k| now > k.t_us + 3_000_000) {
                    self.hs.set(now, PushState::Done);
                }
                PlayOutput::stop(false)
            }
            PushState::Done => PlayOutput::stop(false),
            PushState::Abort | PushState::PreOriented | PushState::Push => {
                self.reset_attempt();
                PlayOutput::stop(ctx.ball_held)
            }
        }
    }

    fn reset_attempt(&mut self) {
        self.plan = None;
        self.pusher_ref = None;
        self.aligned_ticks = 0;
        self.reposition_to = None;
    }

    fn position_and_pass(&mut self, ctx: &PlayContext) -> PlayOutput {
        let now = ctx.now;
        if !ctx.ball_held {
            self.hs.abort(now, "lost the ball");
            return PlayOutput::stop(true);
        }
        let Some((partner, _)) = ctx.partner else {
            return PlayOutput::stop(true);
        };
        let partner_pos = Vec2::new(partner.pose[0], partner.pose[1]);
        let pusher_ref = *self.pusher_ref.get_or_insert(partner_pos);

        if let Some(to) = self.reposition_to {
            if ctx.pose.pos.distance(to) < 0.05 && ctx.vel.v_mps.norm() < 0.05 {
                self.reposition_to = None;
                self.next_check_us = now;
            } else {
                return PlayOutput::goto(
                    Pose2 {
                        pos: to,
                        heading_rad: ctx.pose.heading_rad,
                    },
                    1.0,
                    true,
                );
            }
        }

        if now >= self.next_check_us && self.job.is_none() {
            self.next_check_us = now + CHECK_PERIOD_US;
            if !ctx.aim_open_goal {
                self.drift.observe(now, ctx.obstacles);
            }
            let still_clear = self.plan.as_ref().is_some_and(|p| self.lanes_clear(ctx, p));
            if !still_clear {
                self.job = Some(SpotSearch::start(&Self::query(ctx, pusher_ref)));
            }
        }
        // The search runs a few grid rows a tick (`SEARCH_ROWS_PER_TICK`); once the grid is
        // whole the ranking takes its spots (in a game a share a tick,
        // `GAME_RANK_CHECKS_PER_TICK`), and the tick it ends plans them.
        let (k, filtered) = if ctx.brain.play.planner == Planner::Dynpush {
            (DYNPUSH_CANDIDATES, true)
        } else {
            (5, false)
        };
        let checks = if ctx.aim_open_goal {
            GAME_RANK_CHECKS_PER_TICK
        } else {
            usize::MAX
        };
        let searched = match &mut self.job {
            Some(job) if job.is_done() => {
                match job.rank(&Self::query(ctx, pusher_ref), k, filtered, checks) {
                    Some(top) => self.job.take().map(|job| (top, job)),
                    None => None,
                }
            }
            Some(job) => {
                job.advance(SEARCH_ROWS_PER_TICK);
                None
            }
            None => None,
        };
        if let Some((top, job)) = searched {
            if !ctx.aim_open_goal {
                self.drift.refit(now, ctx.obstacles);
            }
            let candidate = self.search(ctx, pusher_ref, top, job.into_grid());
            let push_chance = candidate
                .as_ref()
                .map_or(0.0, |c| 0.6 + 0.4 * c.value.clamp(0.0, 1.0));
            let repos_chance = if self.repositions < MAX_REPOSITIONS {
                0.5
            } else {
                0.0
            };
            match self.selector.choose([push_chance, repos_chance, 0.3]) {
                Skill::DepthPassPush => {
                    self.plan = candidate;
                    self.aligned_ticks = 0;
                    self.hs.set(now, PushState::WaitForPass);
                }
                Skill::Reposition => {
                    self.repositions += 1;
                    self.plan = None;
                    self.reposition_to = Some(self.reposition_spot(ctx, pusher_ref));
                    self.hs.set(now, PushState::DriveToPosition);
                }
                Skill::Wait => {
                    self.plan = None;
                    self.hs.set(now, PushState::DriveToPosition);
                }
            }
        }

        let Some(plan) = self.plan.clone() else {
            // The decline's clock starts when a search has found nothing, not while the first
            // one is still running.
            let since = if self.job.is_some() {
                self.searching_since_us
            } else {
                Some(*self.searching_since_us.get_or_insert(now))
            };
            let waited = since.map_or(0, |t| now.saturating_sub(t));
            if self.reposition_to.is_none() && waited > DECLINE_AFTER_US {
                self.declined = true;
                self.hs.set(now, PushState::Done);
                return self.other_skill(ctx);
            }
            return PlayOutput::stop(true);
        };
        let want = (plan.intercept - ctx.pose.pos).angle();
        let err = wrap_angle(want - ctx.pose.heading_rad);
        self.aligned_ticks = if err.abs() < AIM_RAD {
            self.aligned_ticks + 1
        } else {
            0
        };
        let partner_state = PushState::from_u8(partner.push.state);
        let same_intercept = partner
            .push
            .intercept
            .is_some_and(|i| Vec2::new(i[0], i[1]).distance(plan.intercept) < SAME_INTERCEPT_M);
        let partner_ready = partner_state == Some(PushState::PreOriented) && same_intercept;
        // In a game the pass cannot wait for the pusher to stand still at its spot (opponents
        // close the lane within a second: 157 of 164 plans lost it before then, 8 games): the
        // pass goes once the pusher, driving to that spot for the same intercept, can be there
        // before the ball, and it meets the rolling ball from where it is (`Pusher`).
        let partner_on_way = ctx.aim_open_goal
            && partner_state == Some(PushState::DriveToPosition)
            && same_intercept
            && plan
                .pusher_plan
                .as_ref()
                .is_some_and(|pp| self.pusher_in_time(ctx, &plan, pp.wait_pose.pos, partner_pos));
        // Not while a search runs: the lanes of this plan were found closed.
        if (partner_ready || partner_on_way)
            && self.aligned_ticks >= AIM_TICKS
            && self.job.is_none()
        {
            let effort = self.effort(ctx, &plan, partner_pos);
            let from = ctx.ball.map_or(ctx.pose.pos, |b| b.pos);
            let speed = ctx.brain.kicker.speed_for_effort(effort);
            self.kick = Some(KickShare {
                // The kicker fires when the command reaches it.
                t_us: now + (ctx.brain.robot.actuation_delay_ms * 1000.0) as Micros,
                from: from.to_array(),
                vel: (ctx.pose.forward() * speed + ctx.vel.v_mps).to_array(),
            });
            self.hs.set(now, PushState::Pass);
            return PlayOutput {
                motion: super::Motion::Stop,
                handler_on: true,
                kick_effort: effort.max(1e-3),
            };
        }
        PlayOutput::goto(
            Pose2 {
                pos: ctx.pose.pos,
                heading_rad: want,
            },
            0.5,
            true,
        )
    }

    /// What the passer does once it declined the push: shoot at the widest open part of the
    /// attacked goal when one is open from the ball, else keep the ball.
    fn other_skill(&mut self, ctx: &PlayContext) -> PlayOutput {
        let side = ctx.attacked_side();
        let from = ctx.ball.map_or(ctx.pose.pos, |b| b.pos);
        let aim = shot_aim(
            &ctx.brain.field,
            side,
            from,
            ctx.obstacles,
            ctx.brain.ball_radius_m,
        );
        let Some(aim) = aim else {
            return PlayOutput::stop(ctx.ball_held);
        };
        let k = self.fallback.tick(
            ctx.now,
            ctx.brain,
            ctx.pose,
            ctx.ball,
            ctx.ball_held,
            aim.aim,
            ctx.brain.kicker.max_speed_mps,
        );
        match k.goal {
            Some((pose, v)) => PlayOutput {
                kick_effort: k.kick_effort,
                ..PlayOutput::goto(pose, v, k.handler_on)
            },
            None => PlayOutput {
                kick_effort: k.kick_effort,
                ..PlayOutput::stop(k.handler_on)
            },
        }
    }

    /// Whether a pusher at `pusher` reaches its waiting spot `wait` (rest to rest, the robot's
    /// limits) with `PUSHER_SPARE_S` to spare before the pass would reach the intercept.
    fn pusher_in_time(&self, ctx: &PlayContext, plan: &PassPlan, wait: Vec2, pusher: Vec2) -> bool {
        let robot = &ctx.brain.robot;
        let ball = ctx.ball.map_or(ctx.pose.pos, |b| b.pos);
        let decel = Self::plan_geometry(ctx).decel_mps2;
        let d_pass = ball.distance(plan.intercept);
        let speed = start_speed_for(plan.arrival_mps, decel, d_pass);
        let Some(t_ball) = arrival_time(speed, decel, d_pass) else {
            return false;
        };
        let t_pusher = BangBang1D::plan(
            0.0,
            0.0,
            pusher.distance(wait),
            robot.v_max_mps,
            robot.a_max_mps2,
        )
        .duration_s();
        t_pusher + PUSHER_SPARE_S < t_ball
    }

    fn effort(&self, ctx: &PlayContext, plan: &PassPlan, pusher: Vec2) -> f64 {
        let ball = ctx.ball.map_or(ctx.pose.pos, |b| b.pos);
        let d_bi = ball.distance(plan.intercept);
        match ctx.brain.play.planner {
            Planner::Report2013 | Planner::Report2014 | Planner::Report2014Fixed => {
                let toward = ctx
                    .vel
                    .v_mps
                    .dot((plan.intercept - ball).normalized().unwrap_or(Vec2::ZERO));
                kick_effort(
                    &ctx.brain.play.kick_effort,
                    d_bi,
                    toward,
                    pusher.distance(plan.intercept),
                )
            }
            Planner::Dynpush => {
                let decel = ctx
                    .ball
                    .map_or(ctx.brain.ball_filter.a_prior_mps2, |b| b.decel_mps2);
                ctx.brain
                    .kicker
                    .effort_for_speed(start_speed_for(plan.arrival_mps, decel, d_bi))
            }
        }
    }

    pub fn plan_geometry(ctx: &PlayContext) -> PlanGeometry {
        let decel = ctx
            .ball
            .map_or(ctx.brain.ball_filter.a_prior_mps2, |e| e.decel_mps2);
        PlanGeometry::of(ctx.brain, decel, ctx.aim_open_goal)
    }

    /// The report's check (§3.5.1) for every planner; `dynpush` also checks the pusher's run-up,
    /// its waiting spot and the pushed ball's way to the goal.
    fn lanes_clear(&self, ctx: &PlayContext, plan: &PassPlan) -> bool {
        let ball = ctx.ball.map_or(ctx.pose.pos, |b| b.pos);
        let r = ctx.brain.ball_radius_m;
        if !lane_clear(ball, plan.intercept, ctx.obstacles, r + LANE_MARGIN_M) {
            return false;
        }
        let Some(pp) = &plan.pusher_plan else {
            return ctx.brain.play.planner != Planner::Dynpush;
        };
        if !self.moving_lanes_clear(ctx, plan, ball) {
            return false;
        }
        let body = ctx.brain.robot.body_radius_m();
        let impact = plan.intercept - pp.normal * (ctx.brain.robot.face_distance_m + r);
        let spot_free = ctx.obstacles.iter().all(|o| {
            segment_distance(o.centre, pp.wait_pose.pos, impact) > body + o.radius_m + 0.1
        });
        spot_free && lane_clear(plan.intercept, plan.push_target, ctx.obstacles, r + 0.1)
    }

    /// `dynpush`: the pass and the pushed ball's way clear of the opponents that walk, each
    /// carried on at its drift (`ObstacleDrift`; slower than `WALKING_MPS` it stands and the
    /// static check has it). The pass leaves now; the pushed ball leaves when the pass arrives,
    /// at the slowest speed the plan allows (1 m/s left at the goal line), the latest it passes.
    fn moving_lanes_clear(&self, ctx: &PlayContext, plan: &PassPlan, ball: Vec2) -> bool {
        // In a game every opponent walks (it positions all the time, and turns), so carrying
        // its drift on for the seconds of a pass and a push shut every lane (645 candidates in
        // 8 games): games keep the static check only (and fit no drift, `position_and_pass`).
        if ctx.aim_open_goal {
            return true;
        }
        // Observed (or refitted) this tick, before any lane of it is looked at: the same
        // obstacles; one the fit has not seen stands.
        let all = self.drift.velocities();
        let vel = |i: usize| all.get(i).copied().unwrap_or(Vec2::ZERO);
        let walking: Vec<usize> = (0..ctx.obstacles.len())
            .filter(|&i| vel(i).norm() > WALKING_MPS)
            .collect();
        if walking.is_empty() {
            return true;
        }
        let obstacles: Vec<Circle> = walking.iter().map(|&i| ctx.obstacles[i]).collect();
        let vels: Vec<Vec2> = walking.iter().map(|&i| vel(i)).collect();
        let g = Self::plan_geometry(ctx);
        let d_pass = ball.distance(plan.intercept);
        let pass = RollingLane {
            from: ball,
            to: plan.intercept,
            speed_mps: start_speed_for(plan.arrival_mps, g.decel_mps2, d_pass),
            decel_mps2: g.decel_mps2,
            t0_s: 0.0,
        };
        let r = ctx.brain.ball_radius_m;
        if !moving_lane_clear(&pass, &obstacles, &vels, r + LANE_MARGIN_M) {
            return false;
        }
        let d_push = plan.intercept.distance(plan.push_target);
        let push = RollingLane {
            from: plan.intercept,
            to: plan.push_target,
            speed_mps: start_speed_for(1.0, g.decel_mps2, d_push),
            decel_mps2: g.decel_mps2,
            t0_s: arrival_time(pass.speed_mps, g.decel_mps2, d_pass).unwrap_or(0.0),
        };
        moving_lane_clear(&push, &obstacles, &vels, r + 0.1)
    }

    fn query<'a>(ctx: &'a PlayContext, pusher: Vec2) -> SpotQuery<'a> {
        SpotQuery {
            field: &ctx.brain.field,
            params: &ctx.brain.play.depth_pass,
            ball: ctx.ball.map_or(ctx.pose.pos, |b| b.pos),
            pusher,
            push_target: ctx.push_target,
            aim_open_goal: ctx.aim_open_goal,
            obstacles: ctx.obstacles,
            ball_radius_m: ctx.brain.ball_radius_m,
            race: ctx.aim_open_goal.then(|| PassRace::of(ctx.brain)),
        }
    }

    /// The finished search's spots `top` (from `grid`), planned: the first whose lanes are
    /// clear now.
    fn search(
        &mut self,
        ctx: &PlayContext,
        pusher: Vec2,
        top: Vec<Peak>,
        grid: MuGrid,
    ) -> Option<PassPlan> {
        let q = Self::query(ctx, pusher);
        let ball = q.ball;
        let geometry = Self::plan_geometry(ctx);
        let mut found = None;
        let proposed = self.proposal.map(|pos| Peak {
            pos,
            value: top.first().map_or(0.5, |p| p.value),
        });
        for peak in proposed.iter().chain(&top) {
            let Some(target) = q.aim_from(peak.pos) else {
                continue;
            };
            let arrival = match ctx.brain.play.planner {
                Planner::Dynpush => ctx.brain.play.dynpush_arrival_mps,
                _ => {
                    let d_bi = ball.distance(peak.pos);
                    let effort = kick_effort(
                        &ctx.brain.play.kick_effort,
                        d_bi,
                        0.0,
                        pusher.distance(peak.pos),
                    );
                    speed_after(
                        ctx.brain.kicker.speed_for_effort(effort),
                        geometry.decel_mps2,
                        d_bi,
                    )
                }
            };
            let pusher_plan = match ctx.brain.play.planner {
                Planner::Dynpush => {
                    let heading = ctx.partner.map_or(0.0, |(p, _)| p.pose[2]);
                    match dynpush_plan(
                        &geometry,
                        ball,
                        peak.pos,
                        arrival,
                        target,
                        heading,
                        PASS_RUN_UP,
                    ) {
                        Some(p) => Some(p),
                        None => continue,
                    }
                }
                _ => None,
            };
            let plan = PassPlan {
                intercept: peak.pos,
                arrival_mps: arrival,
                value: peak.value,
                pusher_plan,
                push_target: target,
            };
            if self.lanes_clear(ctx, &plan) {
                found = Some(plan);
                break;
            }
        }
        self.last_search = Some((grid, top));
        found
    }

    /// A metre sideways from the line to the pusher, on the side away from the nearest
    /// opponent, kept a metre and a half inside the lines.
    fn reposition_spot(&self, ctx: &PlayContext, pusher: Vec2) -> Vec2 {
        let p = ctx.pose.pos;
        let side = (pusher - p)
            .normalized()
            .unwrap_or(Vec2::new(0.0, 1.0))
            .perp();
        let nearest = ctx
            .obstacles
            .iter()
            .min_by(|a, b| a.centre.distance(p).total_cmp(&b.centre.distance(p)));
        let sign = match nearest {
            Some(o) if (o.centre - p).dot(side) > 0.0 => -1.0,
            _ => 1.0,
        };
        let to = p + side * sign;
        let f = &ctx.brain.field;
        Vec2::new(
            to.x.clamp(-f.half_width() + 1.5, f.half_width() - 1.5),
            to.y.clamp(-f.half_length() + 1.5, f.half_length() - 1.5),
        )
    }
}
