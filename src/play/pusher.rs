//! The pusher (`attacker_assist`): agree with the passer, wait pre-oriented where the plan says,
//! and when the ball comes, drive onto it with a push face (report §3.1–3.3, §3.7).

use dynpush_proto::team::{PushShare, TeamShare};

use super::handshake::{Handshake, PushState};
use super::passer::Passer;
use super::push_plan::{dynpush_plan, report_plan, PushPlan, PASS_RUN_UP, SOLO_RUN_UP};
use super::{Motion, Planner, PlayContext, PlayOutput, SAME_INTERCEPT_M};
use crate::clock::{elapsed_s, Micros};
use crate::fusion::BallEstimate;
use crate::geom::{wrap_angle, FieldVel, Pose2, Vec2};
use crate::motion::{BangBang1D, RunUp};
use crate::push::arrival::{arrival_time, pusher_speed, speed_after};
use crate::push::bounce_model::{physics_model, report_model};
use crate::push::push_angle::dynamic_push_normal;

/// In place: within this of the waiting pose ...
const IN_PLACE_M: f64 = 0.03;
const IN_PLACE_RAD: f64 = 0.025;
/// ... and this slow, for this many ticks.
const IN_PLACE_MPS: f64 = 0.08;
const IN_PLACE_TICKS: u32 = 10;
/// A ball this fast, heading for the intercept, means the pass is on.
const BALL_MOVING_MPS: f64 = 0.8;
/// A solo push is planned once the ball's velocity is known this well.
const SOLO_START_SIGMA_MPS: f64 = 0.6;
/// A solo push wants the ball to arrive at least this fast.
const SOLO_MIN_ARRIVAL_MPS: f64 = 0.45;
/// How much faster than planned the run-up may go to catch up.
const MAX_OVERSPEED_MPS: f64 = 0.15;
/// A push whose pass the passer does not confirm within this long was a false start.
const FALSE_START_US: Micros = 1_000_000;
/// The last part of the run-up, in which speed wins over timing.
const FINAL_S: f64 = 0.25;
/// Fastest the run-up may back away to make room.
const MAX_BACK_MPS: f64 = 1.0;
/// The run-up reaches the push speed this far before the contact point.
const SETTLE_M: f64 = 0.05;
/// A solo pusher steps sideways when the ball would meet the face further than this off its
/// centre (the flat part is ±0.17 m), at most this fast.
const SIDESTEP_DEADBAND_M: f64 = 0.05;
const SIDESTEP_MPS: f64 = 1.0;
/// A solo intercept lies at least this far inside the lines.
const FIELD_MARGIN_M: f64 = 0.3;
/// Freeze the face angle this close to impact: the last frames are too noisy to steer by.
const FREEZE_S: f64 = 0.08;
/// How often a solo pusher re-plans its intercept before its run-up begins.
const SOLO_REPLAN_US: Micros = 100_000;
/// After the ball has passed the face: carry on through it this long, then stop.
const FOLLOW_THROUGH_US: Micros = 200_000;
/// Our last command stands for our velocity while it is this fresh and this close to what
/// odometry measures (the command is exact, the measurement noisy and late).
const LAST_CMD_FRESH_US: Micros = 50_000;
const LAST_CMD_AGREES_MPS: f64 = 0.4;
/// The ball estimate steers the run-up once the ball rolls this fast, its speed is known this
/// well, and (a pass) it rolls within acos(0.9) ≈ 26° of the planned direction.
const USABLE_BALL_MPS: f64 = 0.4;
const USABLE_SIGMA_MPS: f64 = 0.35;
const USABLE_DIR_COS: f64 = 0.9;
/// The ball's path must cross the run-up line at more than asin(0.2) ≈ 12°: nearer parallel,
/// the crossing point is noise.
const MIN_CROSSING_SIN: f64 = 0.2;
/// Slower than this at the crossing, the ball stops before it: nothing to push.
const BALL_STOPS_MPS: f64 = 0.05;
/// The face turns at most this fast: one noisy frame must not spin us.
const MAX_FACE_TURN_RADPS: f64 = std::f64::consts::FRAC_PI_2;
/// The face's normal is solved again this often during a run-up.
const FACE_SOLVE_US: Micros = 5_000;
/// The report variants' least commanded speed and drive-to distance.
const REPORT_MIN_MPS: f64 = 0.05;

/// Where the ball's path crosses a plan's intercept line, and how it gets there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PathCrossing {
    point: Vec2,
    /// The ball's direction of travel.
    dir: Vec2,
    /// The ball's speed there.
    speed_mps: f64,
    /// When, from now.
    t_s: f64,
}

/// What the ball estimate tells a `dynpush` run-up this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RunUpView {
    /// The face normal to push with.
    normal: Vec2,
    /// The face's position along its run-up line, relative to the contact point (m, < 0 before).
    x_m: f64,
    /// Time until the ball reaches the contact point (∞: unknown).
    t_go_s: f64,
    /// The ball's speed along the face at the crossing.
    ball_along_face_mps: f64,
    /// The ball has gone past the face.
    passed: bool,
}

#[derive(Debug, Clone)]
pub struct Pusher {
    pub hs: Handshake,
    pub plan: Option<PushPlan>,
    start: Option<Vec2>,
    in_place_ticks: u32,
    push_started_us: Option<Micros>,
    pushed_seen_us: Option<Micros>,
    last_cmd: Option<(Micros, FieldVel)>,
    /// Turtle velocity the report variants feed back into their angle search (§3.2.2).
    last_vt: Vec2,
    normal_now: Option<Vec2>,
    /// The face normal the bounce law last asked for, and when it was solved.
    face_goal: Option<(Micros, Vec2)>,
    /// Direction of the pass when the push began.
    pass_dir: Option<Vec2>,
    pub solo: bool,
    /// A solo push has left its approach and is running up.
    running: bool,
    next_solo_plan_us: Micros,
}

impl Pusher {
    pub fn new(hs: Handshake) -> Self {
        Pusher {
            hs,
            plan: None,
            start: None,
            in_place_ticks: 0,
            push_started_us: None,
            pushed_seen_us: None,
            last_cmd: None,
            last_vt: Vec2::ZERO,
            normal_now: None,
            face_goal: None,
            pass_dir: None,
            solo: false,
            running: false,
            next_solo_plan_us: 0,
        }
    }

    pub fn hear(&mut self, now: Micros, share: &TeamShare) {
        self.hs.hear(now, share.push.state, share.push.attempt);
    }

    pub fn share(&self, target: Vec2) -> PushShare {
        PushShare {
            intercept: self.plan.as_ref().map(|p| p.intercept.to_array()),
            ..PushShare::new(self.hs.state as u8, self.hs.attempt, target.to_array())
        }
    }

    pub fn tick(&mut self, ctx: &PlayContext) -> PlayOutput {
        let now = ctx.now;
        self.hs.step(now);
        match self.hs.state {
            PushState::GoToStart => {
                self.start = Some(ctx.pose.pos);
                self.hs.set(now, PushState::Ready);
                PlayOutput::stop(false)
            }
            PushState::Ready => {
                if let Some(out) = self.maybe_solo(ctx) {
                    return out;
                }
                self.plan = None;
                PlayOutput::stop(false)
            }
            PushState::DriveToPosition | PushState::PreOriented => self.position(ctx),
            PushState::Push => self.push(ctx),
            PushState::Done => PlayOutput::stop(false),
            PushState::Abort | PushState::WaitForPass | PushState::Pass => {
                self.plan = None;
                PlayOutput::stop(false)
            }
        }
    }

    /// No passer in the play, and a ball rolls by: push it on our own (the slow-ball runs of
    /// §3.3, where the ball is set rolling in the simulator).
    fn maybe_solo(&mut self, ctx: &PlayContext) -> Option<PlayOutput> {
        if ctx.partner.is_some() {
            return None;
        }
        let b = ctx.ball?;
        // Seen end-on, a ball's speed stays uncertain for long; waiting for a tight estimate
        // (0.3 m/s) left too little time (59 % of slow balls scored, 81 % with this).
        if b.vel.norm() < 0.3 || b.vel_sigma_mps > SOLO_START_SIGMA_MPS {
            return None;
        }
        let plan = self.solo_plan(ctx, &b)?;
        self.solo = true;
        self.plan = Some(plan);
        self.push_started_us = Some(ctx.now);
        self.hs.set(ctx.now, PushState::Push);
        Some(self.push(ctx))
    }

    /// A point on the ball's path we can reach in time, scored by the time to spare if the ball
    /// is a standard deviation faster than estimated, and which it still reaches if it is one
    /// slower: seen end-on, the speed is the uncertain part of the estimate, and a plan chosen
    /// on its central value chases the estimate's errors.
    fn solo_plan(&self, ctx: &PlayContext, b: &BallEstimate) -> Option<PushPlan> {
        let speed = b.vel.norm();
        let d = b.vel.normalized()?;
        let decel = b.decel_mps2.max(0.05);
        let stop = speed * speed / (2.0 * decel);
        let (slow, fast) = ((speed - b.vel_sigma_mps).max(0.0), speed + b.vel_sigma_mps);
        (1..=17)
            .filter_map(|k| {
                let along = stop * k as f64 * 0.05;
                let intercept = b.pos + d * along;
                arrival_time(slow, decel, along)?;
                let t_ball = arrival_time(fast, decel, along)?;
                let plan =
                    self.make_plan(ctx, b.pos, intercept, speed_after(speed, decel, along))?;
                // A ball leaving the field is no push; nor is a waiting pose off the floor (an
                // early, too-fast estimate puts the intercept there).
                let field = &ctx.brain.field;
                let inside = intercept.x.abs() < field.half_width() - FIELD_MARGIN_M
                    && intercept.y.abs() < field.half_length() - FIELD_MARGIN_M
                    && field.on_floor(plan.wait_pose.pos);
                let slack = t_ball - Self::time_to_impact(ctx, &plan) - 0.2;

                (inside && slack > 0.0).then_some((plan, slack))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(p, _)| p)
    }

    /// How soon a solo push could meet the ball at its plan's impact pose from where we stand:
    /// along the normal, a run-up to the push speed (backing up first if there is not room
    /// for one); across it, the sideways move, rest to rest; the turn to the face's heading.
    /// The three run together, so the slowest sets the time. (Going to the waiting pose and
    /// running up from rest, as a pass does, took too long: 6 of 100 slow balls found no plan.)
    fn time_to_impact(ctx: &PlayContext, plan: &PushPlan) -> f64 {
        let robot = &ctx.brain.robot;
        let (n, s) = (plan.normal, plan.push_speed_mps.max(0.1));
        let a = SOLO_RUN_UP * robot.a_max_mps2;
        let impact = plan.wait_pose.pos + n * plan.run_up_m;
        let rel = impact - ctx.pose.pos;
        let (along, across) = (rel.dot(n), rel.dot(n.perp()).abs());
        let need = s * s / (2.0 * a);
        let rest_to_rest =
            |d: f64| BangBang1D::plan(0.0, 0.0, d, robot.v_max_mps, robot.a_max_mps2).duration_s();
        let t_along = if along >= need {
            s / a + (along - need) / s
        } else {
            rest_to_rest(need - along) + s / a
        };
        let turn = wrap_angle(plan.wait_pose.heading_rad - ctx.pose.heading_rad);
        let t_turn = BangBang1D::plan(
            0.0,
            0.0,
            turn,
            robot.omega_max_radps,
            robot.alpha_max_radps2,
        )
        .duration_s();
        t_along.max(rest_to_rest(across)).max(t_turn)
    }

    fn make_plan(
        &self,
        ctx: &PlayContext,
        ball: Vec2,
        intercept: Vec2,
        arrival: f64,
    ) -> Option<PushPlan> {
        match ctx.brain.play.planner {
            Planner::Dynpush => {
                let frac = if self.solo || ctx.partner.is_none() {
                    SOLO_RUN_UP
                } else {
                    PASS_RUN_UP
                };
                dynpush_plan(
                    &Passer::plan_geometry(ctx),
                    ball,
                    intercept,
                    arrival,
                    ctx.push_target,
                    ctx.pose.heading_rad,
                    frac,
                )
            }
            Planner::Report2013 | Planner::Report2014 | Planner::Report2014Fixed => report_plan(
                ball,
                intercept,
                ctx.push_target,
                self.start.unwrap_or(ctx.pose.pos),
                ctx.brain.play.report_standoff_m,
                ctx.pose.heading_rad,
            ),
        }
    }

    fn position(&mut self, ctx: &PlayContext) -> PlayOutput {
        let now = ctx.now;
        let Some((partner, _)) = ctx.partner else {
            return PlayOutput::stop(false);
        };
        let Some(i) = partner.push.intercept.map(|i| Vec2::new(i[0], i[1])) else {
            self.plan = None;
            return PlayOutput::stop(false);
        };
        let replan = self
            .plan
            .as_ref()
            .is_none_or(|p| p.intercept.distance(i) > SAME_INTERCEPT_M);
        if replan {
            let ball = partner
                .ball
                .map_or(Vec2::new(partner.pose[0], partner.pose[1]), |b| {
                    Vec2::new(b.pos[0], b.pos[1])
                });
            self.plan = self.make_plan(ctx, ball, i, partner.push.arrival_speed_mps);
            self.in_place_ticks = 0;
            self.hs.set(now, PushState::DriveToPosition);
        }
        let Some(plan) = self.plan else {
            return PlayOutput::stop(false);
        };
        // The pass is on: the passer says so, or we see the ball coming.
        let passed = PushState::from_u8(partner.push.state) == Some(PushState::Pass);
        // A ball the passer still holds moves when the passer turns: not a pass.
        let held = partner.ball.is_some_and(|b| b.held);
        let coming = !held
            && ctx.ball.is_some_and(|b| {
                b.vel.norm() > BALL_MOVING_MPS && b.vel.dot(plan.intercept - b.pos) > 0.0
            });
        if self.hs.state == PushState::PreOriented && (passed || coming) {
            self.push_started_us = Some(now);
            self.hs.set(now, PushState::Push);
            return self.push(ctx);
        }
        // In a game the passer passes while we are still on the way (`Passer`): meet the
        // rolling ball as a solo push does, re-planned on its path from where we are.
        if ctx.aim_open_goal && self.hs.state == PushState::DriveToPosition && passed {
            self.solo = true;
            self.running = false;
            self.next_solo_plan_us = now;
            self.push_started_us = Some(now);
            self.hs.set(now, PushState::Push);
            return self.push(ctx);
        }
        let w = plan.wait_pose;
        let here = ctx.pose.pos.distance(w.pos) < IN_PLACE_M
            && wrap_angle(ctx.pose.heading_rad - w.heading_rad).abs() < IN_PLACE_RAD
            && ctx.vel.v_mps.norm() < IN_PLACE_MPS;
        self.in_place_ticks = if here { self.in_place_ticks + 1 } else { 0 };
        if self.in_place_ticks >= IN_PLACE_TICKS {
            self.hs.set(now, PushState::PreOriented);
        }
        PlayOutput::goto(w, ctx.brain.robot.v_max_mps, false)
    }

    fn push(&mut self, ctx: &PlayContext) -> PlayOutput {
        let now = ctx.now;
        let Some(plan) = self.plan else {
            self.hs.set(now, PushState::Done);
            return PlayOutput::stop(false);
        };
        let started = self.push_started_us.unwrap_or(now);
        let plan = if self.solo {
            self.plan.unwrap_or(plan)
        } else {
            plan
        };
        if let Some(b) = ctx.ball {
            // The ball is on the face side and leaving it: the push is made.
            let rel = b.pos - ctx.pose.pos;
            let n = self.normal_now.unwrap_or(plan.normal);
            if self.pushed_seen_us.is_none()
                && now > started + 150_000
                && rel.dot(n) > 0.0
                && (b.vel - ctx.vel.v_mps).dot(n) > 0.5
                && rel.norm() < 1.5
            {
                self.pushed_seen_us = Some(now);
            }
        }
        if self.pushed_seen_us.is_some_and(|t| now > t + 300_000) || now > started + 5_000_000 {
            self.hs.set(now, PushState::Done);
            self.last_cmd = None;
            return PlayOutput::stop(false);
        }
        // A false start (no kick from the passer, no ball on its way): back to waiting.
        // The passer says `Pass` for 3 s after its kick, then `Done`: a long pass is still
        // rolling then (a 12 m pass takes 3.5 s), and its kick stays in its share.
        let partner_passed =
            ctx.partner
                .is_some_and(|(p, _)| match PushState::from_u8(p.push.state) {
                    Some(PushState::Pass) => true,
                    Some(PushState::Done) => p.push.kick.is_some(),
                    _ => false,
                });
        if !self.solo
            && !partner_passed
            && self.pushed_seen_us.is_none()
            && now > started + FALSE_START_US
        {
            self.push_started_us = None;
            self.pass_dir = None;
            self.normal_now = None;
            self.face_goal = None;
            self.last_cmd = None;
            self.hs.set(now, PushState::PreOriented);
            return PlayOutput::goto(plan.wait_pose, ctx.brain.robot.v_max_mps, false);
        }
        let Some(ball) = ctx.ball else {
            return PlayOutput::stop(false);
        };
        if self.solo && !self.running && ctx.brain.play.planner == Planner::Dynpush {
            if now >= self.next_solo_plan_us {
                self.next_solo_plan_us = now + SOLO_REPLAN_US;
                // Keep the intercept we are driving to while it still works: a plan hopping
                // between candidates would never be reached.
                let kept = Self::intercept_on_path(&plan, &ball, ball.decel_mps2)
                    .filter(|c| c.speed_mps >= SOLO_MIN_ARRIVAL_MPS * 0.8)
                    .and_then(|c| self.make_plan(ctx, ball.pos, c.point, c.speed_mps));
                if let Some(p) = kept.or_else(|| self.solo_plan(ctx, &ball)) {
                    self.plan = Some(PushPlan {
                        face: plan.face,
                        ..p
                    });
                }
            }
            let plan = self.plan.unwrap_or(plan);
            let w = plan.wait_pose;
            let in_place = ctx.pose.pos.distance(w.pos) < IN_PLACE_M * 2.0
                && wrap_angle(ctx.pose.heading_rad - w.heading_rad).abs() < IN_PLACE_RAD * 2.0;
            let t_ball =
                Self::intercept_on_path(&plan, &ball, ball.decel_mps2).map_or(0.0, |c| c.t_s);
            if in_place || t_ball < Self::time_to_impact(ctx, &plan) + 0.1 {
                self.running = true;
            } else {
                return PlayOutput::goto(w, ctx.brain.robot.v_max_mps, false);
            }
        }
        match ctx.brain.play.planner {
            Planner::Dynpush => self.dynpush_push(ctx, &plan, &ball),
            Planner::Report2013 | Planner::Report2014 | Planner::Report2014Fixed => {
                self.report_push(ctx, &plan, &ball)
            }
        }
    }

    /// Where the ball will cross the plan's intercept, projected onto its estimated path, and
    /// when; falls back to a point short of where it stops.
    fn intercept_on_path(plan: &PushPlan, ball: &BallEstimate, decel: f64) -> Option<PathCrossing> {
        let speed = ball.vel.norm();
        let d = ball.vel.normalized()?;
        let stop = speed * speed / (2.0 * decel.max(0.05));
        let along = (plan.intercept - ball.pos).dot(d).clamp(0.0, stop * 0.9);
        Some(PathCrossing {
            point: ball.pos + d * along,
            dir: d,
            speed_mps: speed_after(speed, decel, along),
            t_s: arrival_time(speed, decel, along)?,
        })
    }

    /// `dynpush`: run up along the face normal so the face meets the ball at the planned speed
    /// at the moment the ball gets there; re-solved every tick from the ball filter (with its
    /// online deceleration), the face angle by the real bounce law. The impact point is where
    /// the ball's path crosses the robot's own run-up line, so a ball kicked a little off line
    /// changes *when* the face meets it, not *whether*.
    fn dynpush_push(
        &mut self,
        ctx: &PlayContext,
        plan: &PushPlan,
        ball: &BallEstimate,
    ) -> PlayOutput {
        let now = ctx.now;
        let r = ctx.brain;
        let s = plan.push_speed_mps;
        let (dt, base) = self.last_velocity(ctx);
        let a_max = r.robot.a_max_mps2;
        let run_up = RunUp {
            push_speed_mps: s,
            a_run_mps2: if self.solo { SOLO_RUN_UP } else { PASS_RUN_UP } * a_max,
            a_max_mps2: a_max,
            back_max_mps: MAX_BACK_MPS,
            overspeed_mps: MAX_OVERSPEED_MPS,
            settle_m: SETTLE_M,
        };
        let view = self.view_run_up(ctx, plan, ball, &run_up, base, dt);
        let RunUpView {
            normal: n,
            x_m: x,
            t_go_s: t_go,
            ball_along_face_mps: ball_along_face,
            passed,
        } = view;
        self.normal_now = Some(n);
        if passed && self.pushed_seen_us.is_none() {
            self.pushed_seen_us = Some(now);
        }
        let vn = base.v_mps.dot(n);
        // A solo pusher's run-up law, solved once for its acceleration and its timing error.
        let solo_law =
            (self.solo && !passed && t_go.is_finite()).then(|| run_up.solve(-x, vn, t_go));
        let vn_cmd = self.speed_along_normal(now, &run_up, solo_law, &view, vn, dt, a_max);
        // Sideways motion is not wanted: the run-up line is the robot's own. Except for a solo
        // pusher that will be early or late by more than the face can absorb: the ball would
        // meet a corner, so step along the face to where the ball will be.
        let t = n.perp();
        let vt = base.v_mps.dot(t);
        let mut vt_want = 0.0;
        if let Some(law) = solo_law {
            let offset = ball_along_face * law.timing_error_s;
            if offset.abs() > SIDESTEP_DEADBAND_M {
                vt_want = (offset / t_go.max(0.15)).clamp(-SIDESTEP_MPS, SIDESTEP_MPS);
            }
        }
        let vt_cmd = vt + (vt_want - vt).clamp(-a_max * dt, a_max * dt);
        let v = (n * vn_cmd + t * vt_cmd).clamp_norm(r.robot.v_max_mps);
        let heading = plan.face.heading_for_normal(n);
        let dh = wrap_angle(heading - ctx.pose.heading_rad);
        let (_, omega, _) = BangBang1D::plan(
            0.0,
            base.omega_radps,
            dh,
            r.robot.omega_max_radps,
            r.robot.alpha_max_radps2,
        )
        .sample(dt);
        let cmd = FieldVel {
            v_mps: v,
            omega_radps: omega,
        };
        self.last_cmd = Some((now, cmd));
        PlayOutput {
            motion: Motion::Velocity(cmd),
            handler_on: false,
            kick_effort: 0.0,
        }
    }

    /// The time since our last command (1–20 ms) and the velocity to build on: that command
    /// while it is fresh and odometry agrees with it, else what odometry says.
    fn last_velocity(&self, ctx: &PlayContext) -> (f64, FieldVel) {
        let now = ctx.now;
        let dt = self
            .last_cmd
            .map_or(1e-3, |(t, _)| elapsed_s(now, t).clamp(1e-3, 0.02));
        let base = match self.last_cmd {
            Some((t, v))
                if now.saturating_sub(t) < LAST_CMD_FRESH_US
                    && (v.v_mps - ctx.vel.v_mps).norm() < LAST_CMD_AGREES_MPS =>
            {
                v
            }
            _ => ctx.vel,
        };
        (dt, base)
    }

    /// Where the ball's path crosses our run-up line, when it gets there and with which face
    /// normal to meet it; the normal turned toward the real bounce law's answer at most
    /// `MAX_FACE_TURN_RADPS`.
    fn view_run_up(
        &mut self,
        ctx: &PlayContext,
        plan: &PushPlan,
        ball: &BallEstimate,
        run_up: &RunUp,
        base: FieldVel,
        dt: f64,
    ) -> RunUpView {
        let r = ctx.brain;
        let contact = r.robot.face_distance_m + r.ball_radius_m;
        let mut n = self.normal_now.unwrap_or(plan.normal);
        let speed = ball.vel.norm();
        let d = ball.vel.normalized();
        // Trust the estimate only once it has settled on a ball rolling roughly the planned way
        // (the direction of the pass, fixed when the push began).
        let planned = *self.pass_dir.get_or_insert_with(|| {
            (plan.intercept - ball.pos)
                .normalized()
                .unwrap_or(plan.normal)
        });
        let usable = d.filter(|d| {
            speed > USABLE_BALL_MPS
                && ball.vel_sigma_mps < USABLE_SIGMA_MPS
                && (self.solo || d.dot(planned) > USABLE_DIR_COS)
        });
        let mut view = RunUpView {
            normal: n,
            x_m: -plan.run_up_m,
            t_go_s: f64::INFINITY,
            ball_along_face_mps: 0.0,
            passed: self.pushed_seen_us.is_some(),
        };
        let (Some(d), false) = (usable, view.passed) else {
            return view;
        };
        // Where the path crosses the run-up line pos + n·μ (two lines, solved by crosses).
        let w = ball.pos - ctx.pose.pos;
        let nd = n.cross(d);
        if nd.abs() <= MIN_CROSSING_SIN {
            return view;
        }
        let mu = w.cross(d) / nd;
        let lambda = w.cross(n) / nd;
        let v_i = speed_after(speed, ball.decel_mps2, lambda.max(0.0));
        if lambda <= 0.0 || v_i <= BALL_STOPS_MPS {
            view.passed = lambda <= 0.0;
            return view;
        }
        let i = ball.pos + d * lambda;
        let t_b = arrival_time(speed, ball.decel_mps2, lambda).unwrap_or(f64::INFINITY);
        if t_b > FREEZE_S {
            let v_in = d * v_i;
            let out_dir = (ctx.push_target - i).normalized().unwrap_or(n);
            // The angle for the speed the face will have, which a run-up begun late may not
            // bring up to the push speed.
            let s_hit = run_up.speed_at_contact(mu - contact, base.v_mps.dot(n));
            let model = |m: Vec2| physics_model(v_in, m, m * s_hit, r.restitution, r.friction_mu);
            // The face turns toward the answer at most `MAX_FACE_TURN_RADPS` (0.45° in
            // 5 ms): solving again every tick bought nothing and was a third of the lab's time.
            let due = self
                .face_goal
                .is_none_or(|(t, _)| ctx.now.saturating_sub(t) >= FACE_SOLVE_US);
            if due {
                let best = dynamic_push_normal(v_in, out_dir, model, 1f64.to_radians());
                self.face_goal = best.map(|b| (ctx.now, b.normal));
            }
            if let Some((_, goal)) = self.face_goal {
                let max_turn = MAX_FACE_TURN_RADPS * dt;
                let turn = wrap_angle(goal.angle() - n.angle()).clamp(-max_turn, max_turn);
                n = Vec2::from_angle(n.angle() + turn);
            }
        }
        RunUpView {
            normal: n,
            x_m: contact - mu,
            t_go_s: t_b - r.robot.actuation_delay_ms * 1e-3,
            ball_along_face_mps: (d * v_i).dot(n.perp()),
            passed: false,
        }
    }

    /// The commanded speed along the face normal this tick.
    #[allow(clippy::too_many_arguments)]
    fn speed_along_normal(
        &self,
        now: Micros,
        run_up: &RunUp,
        solo_law: Option<crate::motion::RunUpSolution>,
        view: &RunUpView,
        vn: f64,
        dt: f64,
        a_max: f64,
    ) -> f64 {
        let (s, t_go, x) = (run_up.push_speed_mps, view.t_go_s, view.x_m);
        if view.passed {
            // Through the ball, then stop.
            if self
                .pushed_seen_us
                .is_some_and(|p| now > p + FOLLOW_THROUGH_US)
            {
                (vn - a_max * dt).max(0.0)
            } else {
                vn.max(s.min(vn + a_max * dt))
            }
        } else if t_go.is_finite() && t_go > 0.01 {
            // A pass is met from a standing start at the planned pose: minimum effort. A solo
            // pusher reaches its pose late and moving: cruise, then accelerate (`RunUp` says
            // why). Measured: the cruise law for both lost passes (100 → 94.5 % of 200 without
            // obstacles); the cruise law took slow balls from 82 to 89 of 100.
            let a = match solo_law {
                Some(law) => law.accel_mps2,
                None => run_up.minimum_effort_accel(-x, vn, t_go),
            };
            // Off time is better than off speed: early or late moves the contact along the flat
            // face, the wrong speed turns the ball. So no sprinting to catch up, and no braking
            // below the push speed in the last moments to avoid being early.
            let v = (vn + a * dt).clamp(-MAX_BACK_MPS, s + MAX_OVERSPEED_MPS);
            if t_go < FINAL_S {
                v.max(vn.min(s))
            } else {
                v
            }
        } else if t_go.is_finite() {
            (vn + a_max * dt).min(s)
        } else {
            // No usable estimate yet: hold still, or keep going once running.
            (vn - a_max * dt).max(0.0)
        }
    }

    /// The report variants (§3.2.2, §3.3, §3.7): speed from eq. 3.7 with the fixed
    /// deceleration of eq. 3.6, the face angle by brute force over the report's bounce model, and
    /// the trajectory target moved past the intercept, with the offset applied at the moved
    /// target as the report's implementation does.
    fn report_push(
        &mut self,
        ctx: &PlayContext,
        plan: &PushPlan,
        ball: &BallEstimate,
    ) -> PlayOutput {
        let r = ctx.brain;
        let decel = r.ball_filter.a_prior_mps2;
        let Some(PathCrossing {
            point: i,
            dir: d,
            speed_mps: v_i,
            t_s: t_b,
        }) = Self::intercept_on_path(plan, ball, decel)
        else {
            return PlayOutput::goto(
                Pose2 {
                    pos: ctx.pose.pos,
                    heading_rad: ctx.pose.heading_rad,
                },
                0.5,
                false,
            );
        };
        let v_in = d * v_i.max(REPORT_MIN_MPS);
        let out_dir = (ctx.push_target - i).normalized().unwrap_or(plan.normal);
        let vt = self.last_vt;
        let n = if t_b < FREEZE_S {
            self.normal_now.unwrap_or(plan.normal)
        } else {
            let model = |n: Vec2| report_model(v_in, n, vt, r.restitution);
            dynamic_push_normal(v_in, out_dir, model, 1f64.to_radians())
                .map_or(plan.normal, |best| best.normal)
        };
        self.normal_now = Some(n);
        // §3.3: the ball-radius correction was always there; 2014 adds the baseplate radius, so
        // the distance is the face's, not the centre's.
        let offset = match r.play.planner {
            Planner::Report2013 => n * r.ball_radius_m,
            _ => n * (r.ball_radius_m + r.robot.face_distance_m),
        };
        let target = i - offset;
        let s_n = target.distance(ctx.pose.pos);
        let speed = pusher_speed(s_n, t_b).min(r.robot.v_max_mps);
        let dir_t = (target - ctx.pose.pos).normalized().unwrap_or(n);
        self.last_vt = dir_t * speed;
        // §3.2.2: the vector to the intercept is set to the length |v_t| so the planner does not
        // brake on arrival; §3.7: the offset is then applied at that moved point.
        let to_i = (i - ctx.pose.pos).normalized().unwrap_or(n);
        let moved = match r.play.planner {
            // The report's future work (§5.1): the offset at the intercept point.
            Planner::Report2014Fixed => ctx.pose.pos + dir_t * speed.max(REPORT_MIN_MPS),
            _ => ctx.pose.pos + to_i * speed.max(REPORT_MIN_MPS) - offset,
        };
        let heading = plan.face.heading_for_normal(n);
        PlayOutput::goto(
            Pose2 {
                pos: moved,
                heading_rad: heading,
            },
            speed.max(REPORT_MIN_MPS),
            false,
        )
    }
}
