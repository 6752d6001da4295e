//! Ball filter: an extended Kalman filter over (x, y, vx, vy, a) in the field frame, with the
//! rolling deceleration `a` as a state so it is estimated online (docs/src/architecture/worldmodel.md; the report assumes
//! a fixed −0.089 in eq. 3.6, which is exactly what a world with an unknown factor punishes).
//!
//! The motion model is constant deceleration along the velocity. A bounce or kick shows up as
//! innovations that keep pointing one way: two large ones in a row, or a running bias of
//! moderate ones (a slow bounce hides in a steady lag of ~2σ per frame, under any per-frame
//! gate). The frames since are then replayed with the velocity freed — but only where the ball
//! can have met something: a rolling ball changes its velocity at a body (a robot, an obstacle,
//! a post), never in open floor. A single wild frame is dropped; a run of them restarts the
//! filter at the measurement.

use std::collections::VecDeque;

use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use crate::clock::{elapsed_s, Micros};
use crate::geom::{segment_distance, Circle, Vec2};

type V5 = SVector<f64, 5>;
type M5 = SMatrix<f64, 5, 5>;
type M2 = SMatrix<f64, 2, 2>;
type M25 = SMatrix<f64, 2, 5>;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BallFilterParams {
    /// Prior on the rolling deceleration and its 1-σ.
    pub a_prior_mps2: f64,
    pub a_prior_sigma: f64,
    /// White acceleration noise driving the velocity (spin, carpet bumps).
    pub accel_noise_mps2: f64,
    /// Random walk of the deceleration, per √s.
    pub a_walk: f64,
    /// χ² gate on the innovation (2 dof; 13.8 ≈ 99.9 %): a frame beyond it alone is dropped.
    pub gate_chi2: f64,
    /// Two frames in a row beyond this gate (9.2 ≈ 99 %) are a manoeuvre (bounce, kick) ...
    pub manoeuvre_chi2: f64,
    /// ... and so is a running innovation bias beyond this (χ², 2 dof; 18.4 ≈ 99.99 %).
    pub bias_chi2: f64,
    /// Velocity variance freed when two frames in a row fall outside the gate (a bounce).
    pub bounce_vel_var: f64,
    /// Out-of-gate frames in a row after which the filter restarts at the measurement.
    pub max_outliers: u32,
    /// The filter forgets a ball not seen for this long.
    pub expire_us: Micros,
}

impl Default for BallFilterParams {
    fn default() -> Self {
        BallFilterParams {
            a_prior_mps2: 0.6,
            a_prior_sigma: 0.2,
            accel_noise_mps2: 0.2,
            a_walk: 0.02,
            gate_chi2: 13.8,
            manoeuvre_chi2: 9.2,
            bias_chi2: 18.4,
            bounce_vel_var: 9.0,
            max_outliers: 4,
            expire_us: 2_000_000,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BallEstimate {
    pub pos: Vec2,
    pub vel: Vec2,
    pub decel_mps2: f64,
    /// 1-σ of position and of velocity (square roots of the traces' halves).
    pub pos_sigma_m: f64,
    pub vel_sigma_mps: f64,
    pub t_us: Micros,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct BallFilterStats {
    pub updates: u64,
    pub outliers: u64,
    pub resets: u64,
    pub manoeuvres: u64,
    /// Runs of innovations that looked like a manoeuvre with no body in the ball's reach: the
    /// camera's noise (its range is ±0.3 m a frame at 3 m), kept as ordinary frames.
    pub manoeuvres_out_of_reach: u64,
    pub injections: u64,
    pub out_of_order: u64,
}

/// A recent frame, the state before it and its innovation, kept to replay after a bounce.
#[derive(Debug, Clone)]
struct Recent {
    before: (Micros, V5, M5),
    frame: (Micros, Vec2, M2),
    innovation: nalgebra::Vector2<f64>,
}

const RECENT_FRAMES: usize = 8;
/// A manoeuvre is a bounce or a kick only when the ball's path came this near touching a body:
/// a robot can drive 0.3 m in the up to `RECENT_FRAMES` frames (≈ 120 ms) a bounce takes to
/// show, and the estimate has a few centimetres of error. In the drills a false manoeuvre freed
/// the velocity in mid-pass in about one pass in twelve (noise in the range, two 99 % frames in
/// a row or a biased run), and the pusher, re-timing on the wild estimate, missed 10–20 % of
/// those passes: every `pusher_late` of the two open family drills over 500 trials each.
const BOUNCE_REACH_M: f64 = 0.35;
/// Weight of the newest innovation in the running bias test.
const BIAS_LAMBDA: f64 = 0.3;

/// A frame's innovation against a predicted state.
struct Innovation {
    y: nalgebra::Vector2<f64>,
    s_inv: M2,
    d2: f64,
}

impl Innovation {
    fn h() -> M25 {
        let mut h = M25::zeros();
        h[(0, 0)] = 1.0;
        h[(1, 1)] = 1.0;
        h
    }

    fn of(x: &V5, p: &M5, z: Vec2, r: &M2) -> Option<Innovation> {
        let h = Self::h();
        let s_inv = (h * p * h.transpose() + r).try_inverse()?;
        let y = nalgebra::Vector2::new(z.x, z.y) - h * x;
        let d2 = (y.transpose() * s_inv * y)[0];
        d2.is_finite().then_some(Innovation { y, s_inv, d2 })
    }

    /// The innovation scaled so each component is N(0, 1) under the model (Cholesky of S⁻¹).
    fn whitened(&self) -> nalgebra::Vector2<f64> {
        match self.s_inv.cholesky() {
            Some(c) => c.l().transpose() * self.y,
            None => nalgebra::Vector2::zeros(),
        }
    }

    fn apply(&self, x: &V5, p: &M5, r: &M2) -> Option<(V5, M5)> {
        let h = Self::h();
        let k = p * h.transpose() * self.s_inv;
        let mut x = x + k * self.y;
        let i_kh = M5::identity() - k * h;
        // Joseph form: stays symmetric positive definite in floating point.
        let p = i_kh * p * i_kh.transpose() + k * r * k.transpose();
        x[4] = x[4].clamp(A_MIN, A_MAX);
        (x.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite())).then_some((x, p))
    }
}

#[derive(Debug, Clone)]
pub struct BallFilter {
    params: BallFilterParams,
    x: V5,
    p: M5,
    t_us: Micros,
    initialized: bool,
    outliers_in_row: u32,
    recent: VecDeque<Recent>,
    /// Running mean of the whitened innovations.
    bias: nalgebra::Vector2<f64>,
    last_d2: f64,
    pub stats: BallFilterStats,
    /// The prediction from the last update on, step by step, kept between questions: a brain
    /// asks for the ball every tick, and each answer was a prediction from the last frame in
    /// 5 ms covariance steps, up to hundreds of them while the ball is unseen (half the lab's
    /// time went there). Keyed on the state it starts from, so it is never stale, and the steps
    /// are the very ones `predict` takes, so every answer is the same to the last bit.
    chain: std::cell::RefCell<Chain>,
}

/// `states[j]`: the state after `j` full prediction steps from `start`.
#[derive(Debug, Clone, Default)]
struct Chain {
    start: Option<(Micros, V5, M5)>,
    states: Vec<(V5, M5)>,
    /// The last answer: a tick asks for the same instant several times (the play, the
    /// drive, the share), and the partial step's covariance product is most of a question.
    last: Option<BallEstimate>,
}

/// Below this speed the direction is undefined.
const MOVING_MPS: f64 = 0.05;
/// Below this speed the deceleration is not learnt: a slow ball is as often one carried or
/// nudged by a robot as one rolling freely, and tells little about the carpet anyway.
const LEARN_DECEL_MPS: f64 = 0.5;
const A_MIN: f64 = 0.05;
const A_MAX: f64 = 3.0;
const MAX_PREDICT_STEP_S: f64 = 0.005;

impl BallFilter {
    pub fn new(params: BallFilterParams) -> Self {
        BallFilter {
            params,
            x: V5::zeros(),
            p: M5::identity(),
            t_us: 0,
            initialized: false,
            outliers_in_row: 0,
            recent: VecDeque::new(),
            bias: nalgebra::Vector2::zeros(),
            last_d2: 0.0,
            chain: Default::default(),
            stats: BallFilterStats::default(),
        }
    }

    fn reset(&mut self, t_us: Micros, z: Vec2, r: &M2) {
        let a = if self.initialized {
            self.x[4]
        } else {
            self.params.a_prior_mps2
        };
        self.x = V5::new(z.x, z.y, 0.0, 0.0, a);
        self.p = M5::zeros();
        self.p.fixed_view_mut::<2, 2>(0, 0).copy_from(r);
        self.p[(2, 2)] = 4.0;
        self.p[(3, 3)] = 4.0;
        self.p[(4, 4)] = if self.initialized {
            self.p[(4, 4)].max(0.01)
        } else {
            self.params.a_prior_sigma.powi(2)
        };
        self.t_us = t_us;
        self.initialized = true;
        self.outliers_in_row = 0;
    }

    /// Constant-deceleration motion over `dt`, with its Jacobian.
    fn motion(x: &V5, dt: f64) -> (V5, M5) {
        let v = Vec2::new(x[2], x[3]);
        let speed = v.norm();
        let a = x[4];
        let mut f = M5::identity();
        f[(0, 2)] = dt;
        f[(1, 3)] = dt;
        let mut out = *x;
        if speed > MOVING_MPS {
            let u = v * (1.0 / speed);
            // Stops within the step: move only as far as the ball rolls.
            let t_stop = (speed / a.max(A_MIN)).min(dt);
            let travel = speed * t_stop - 0.5 * a * t_stop * t_stop;
            let v_new = (speed - a * t_stop).max(0.0);
            out[0] += u.x * travel;
            out[1] += u.y * travel;
            out[2] = u.x * v_new;
            out[3] = u.y * v_new;
            if speed > LEARN_DECEL_MPS {
                f[(0, 4)] = -0.5 * dt * dt * u.x;
                f[(1, 4)] = -0.5 * dt * dt * u.y;
                f[(2, 4)] = -dt * u.x;
                f[(3, 4)] = -dt * u.y;
            }
        } else {
            out[0] += v.x * dt;
            out[1] += v.y * dt;
        }
        (out, f)
    }

    fn predict(x: &mut V5, p: &mut M5, params: &BallFilterParams, mut dt: f64) {
        while dt > 0.0 {
            let h = dt.min(MAX_PREDICT_STEP_S);
            dt -= h;
            Self::step(x, p, params, h);
        }
    }

    /// One prediction step of `h` seconds.
    fn step(x: &mut V5, p: &mut M5, params: &BallFilterParams, h: f64) {
        {
            let (nx, f) = Self::motion(x, h);
            let q = params.accel_noise_mps2.powi(2);
            let mut qm = M5::zeros();
            for (pi, vi) in [(0, 2), (1, 3)] {
                qm[(pi, pi)] = q * h.powi(3) / 3.0;
                qm[(pi, vi)] = q * h.powi(2) / 2.0;
                qm[(vi, pi)] = q * h.powi(2) / 2.0;
                qm[(vi, vi)] = q * h;
            }
            qm[(4, 4)] = params.a_walk.powi(2) * h;
            *x = nx;
            *p = f * *p * f.transpose() + qm;
        }
    }

    /// A ball seen at `z` at `t_us`; `ray` is the unit viewing direction from the camera, with
    /// the camera's 1-σ along and across it. `bodies` are what the ball can bounce off now (the
    /// robots and obstacles in view, the observer itself, the posts), each radius grown by the
    /// ball's: the ball's centre touches one at that distance.
    pub fn update(
        &mut self,
        t_us: Micros,
        z: Vec2,
        ray: Vec2,
        sigma_along: f64,
        sigma_across: f64,
        bodies: &[Circle],
    ) {
        let across = ray.perp();
        let (sa, sc) = (sigma_along.powi(2), sigma_across.powi(2));
        let r = M2::new(
            sa * ray.x * ray.x + sc * across.x * across.x,
            sa * ray.x * ray.y + sc * across.x * across.y,
            sa * ray.x * ray.y + sc * across.x * across.y,
            sa * ray.y * ray.y + sc * across.y * across.y,
        );
        if !self.initialized || t_us.saturating_sub(self.t_us) > self.params.expire_us {
            self.reset(t_us, z, &r);
            self.stats.resets += 1;
            return;
        }
        if t_us < self.t_us {
            self.stats.out_of_order += 1;
            return;
        }
        let (mut x, mut p) = (self.x, self.p);
        Self::predict(&mut x, &mut p, &self.params, elapsed_s(t_us, self.t_us));
        let Some(inn) = Innovation::of(&x, &p, z, &r) else {
            self.reset(t_us, z, &r);
            self.stats.resets += 1;
            return;
        };
        // A bounce shows as innovations that keep pointing one way. Watch their running mean
        // (whitened, so each component is N(0, 1) while the model holds).
        let w = inn.whitened();
        self.bias = self.bias * (1.0 - BIAS_LAMBDA) + w * BIAS_LAMBDA;
        let bias_chi2 = self.bias.norm_squared() * (2.0 - BIAS_LAMBDA) / BIAS_LAMBDA;
        self.recent.push_back(Recent {
            before: (self.t_us, self.x, self.p),
            frame: (t_us, z, r),
            innovation: inn.y,
        });
        if self.recent.len() > RECENT_FRAMES {
            self.recent.pop_front();
        }
        let twice =
            inn.d2 > self.params.manoeuvre_chi2 && self.last_d2 > self.params.manoeuvre_chi2;
        self.last_d2 = inn.d2;
        if bias_chi2 > self.params.bias_chi2 || twice {
            if self.within_reach(t_us, z, bodies) {
                self.replay_manoeuvre();
                return;
            }
            self.stats.manoeuvres_out_of_reach += 1;
            self.bias = nalgebra::Vector2::zeros();
            self.last_d2 = 0.0;
        }
        if inn.d2 > self.params.gate_chi2 {
            self.stats.outliers += 1;
            self.outliers_in_row += 1;
            if self.outliers_in_row >= self.params.max_outliers {
                self.reset(t_us, z, &r);
                self.stats.resets += 1;
            }
            return;
        }
        match inn.apply(&x, &p, &r) {
            Some((x, p)) => self.accept(t_us, x, p),
            None => {
                self.reset(t_us, z, &r);
                self.stats.resets += 1;
            }
        }
    }

    /// Whether the ball can have met a body in the recent frames: the path the filter had it
    /// on before the oldest of them (one of which is the first after a bounce, if there was
    /// one), carried straight on to `t_us`, or where it is seen now, comes within
    /// `BOUNCE_REACH_M` of touching a body. A ball that bounced off a body was headed into it.
    fn within_reach(&self, t_us: Micros, z: Vec2, bodies: &[Circle]) -> bool {
        let Some(oldest) = self.recent.front() else {
            return true;
        };
        let (t0, x0, _) = oldest.before;
        let from = Vec2::new(x0[0], x0[1]);
        let to = from + Vec2::new(x0[2], x0[3]) * elapsed_s(t_us, t0);
        let reach = |b: &Circle| b.radius_m + BOUNCE_REACH_M;
        bodies.iter().any(|b| {
            segment_distance(b.centre, from, to) < reach(b) || b.centre.distance(z) < reach(b)
        })
    }

    /// The ball was bounced or kicked: the latest frames whose innovations all point the same
    /// way came after it. They are replayed from the state before the first of them with the
    /// velocity freed, so together they fix the new velocity.
    fn replay_manoeuvre(&mut self) {
        self.stats.manoeuvres += 1;
        let last = self
            .recent
            .back()
            .expect("a frame was just pushed")
            .innovation;
        let since = self
            .recent
            .iter()
            .rev()
            .take_while(|f| f.innovation.dot(&last) > 0.0)
            .count();
        let frames: Vec<Recent> = self
            .recent
            .drain(..)
            .rev()
            .take(since)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        self.bias = nalgebra::Vector2::zeros();
        self.last_d2 = 0.0;
        let (t0, mut x, mut p) = frames[0].before;
        p[(2, 2)] += self.params.bounce_vel_var;
        p[(3, 3)] += self.params.bounce_vel_var;
        // The deceleration is a property of the carpet, not of the bounce: keep it out.
        let (a, p_aa) = (x[4], p[(4, 4)]);
        let mut t = t0;
        for f in &frames {
            let (tf, z, r) = f.frame;
            Self::predict(&mut x, &mut p, &self.params, elapsed_s(tf, t));
            match Innovation::of(&x, &p, z, &r).and_then(|i| i.apply(&x, &p, &r)) {
                Some((nx, np)) => (x, p) = (nx, np),
                None => {
                    self.reset(tf, z, &r);
                    self.stats.resets += 1;
                    return;
                }
            }
            t = tf;
        }
        x[4] = a;
        for i in 0..4 {
            p[(4, i)] = 0.0;
            p[(i, 4)] = 0.0;
        }
        p[(4, 4)] = p_aa;
        self.accept(t, x, p);
    }

    fn accept(&mut self, t_us: Micros, x: V5, p: M5) {
        self.x = x;
        self.p = p;
        self.t_us = t_us;
        self.outliers_in_row = 0;
        self.stats.updates += 1;
    }

    /// Takes a state known from elsewhere (a teammate's kick) at `t_us`, keeping the learnt
    /// deceleration. Frames older than it are no longer used.
    pub fn inject(
        &mut self,
        t_us: Micros,
        pos: Vec2,
        vel: Vec2,
        pos_sigma_m: f64,
        vel_sigma_mps: f64,
    ) {
        let (a, p_aa) = if self.initialized {
            (self.x[4], self.p[(4, 4)])
        } else {
            (self.params.a_prior_mps2, self.params.a_prior_sigma.powi(2))
        };
        self.x = V5::new(pos.x, pos.y, vel.x, vel.y, a);
        self.p = M5::zeros();
        self.p[(0, 0)] = pos_sigma_m.powi(2);
        self.p[(1, 1)] = pos_sigma_m.powi(2);
        self.p[(2, 2)] = vel_sigma_mps.powi(2);
        self.p[(3, 3)] = vel_sigma_mps.powi(2);
        self.p[(4, 4)] = p_aa;
        self.t_us = t_us;
        self.initialized = true;
        self.outliers_in_row = 0;
        self.recent.clear();
        self.bias = nalgebra::Vector2::zeros();
        self.last_d2 = 0.0;
        self.stats.injections += 1;
    }

    /// The estimate predicted to `now`; `None` before the first sighting or once it expired.
    pub fn estimate_at(&self, now: Micros) -> Option<BallEstimate> {
        self.predict_to(now)
    }

    fn predict_to(&self, now: Micros) -> Option<BallEstimate> {
        if !self.initialized || now.saturating_sub(self.t_us) > self.params.expire_us {
            return None;
        }
        let mut dt = elapsed_s(now, self.t_us);
        let mut chain = self.chain.borrow_mut();
        let start = Some((self.t_us, self.x, self.p));
        if chain.start != start {
            chain.start = start;
            chain.states.clear();
            chain.states.push((self.x, self.p));
            chain.last = None;
        }
        if let Some(e) = chain.last.filter(|e| e.t_us == now) {
            return Some(e);
        }
        // `predict`'s loop, its full steps taken from the chain.
        let mut full = 0;
        while dt >= MAX_PREDICT_STEP_S {
            dt -= MAX_PREDICT_STEP_S;
            full += 1;
        }
        while chain.states.len() <= full {
            let (mut x, mut p) = chain.states[chain.states.len() - 1];
            Self::step(&mut x, &mut p, &self.params, MAX_PREDICT_STEP_S);
            chain.states.push((x, p));
        }
        let (mut x, mut p) = chain.states[full];
        if dt > 0.0 {
            Self::step(&mut x, &mut p, &self.params, dt);
        }
        let e = BallEstimate {
            pos: Vec2::new(x[0], x[1]),
            vel: Vec2::new(x[2], x[3]),
            decel_mps2: x[4],
            pos_sigma_m: ((p[(0, 0)] + p[(1, 1)]) / 2.0).max(0.0).sqrt(),
            vel_sigma_mps: ((p[(2, 2)] + p[(3, 3)]) / 2.0).max(0.0).sqrt(),
            t_us: now,
        };
        chain.last = Some(e);
        Some(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The prediction `estimate_at` gives from its kept chain of steps, against `predict` run
    /// from scratch: equal to the last bit, asked forward, backward, again, and after updates.
    #[test]
    fn the_kept_prediction_is_the_plain_one_bit_for_bit() {
        let mut f = BallFilter::new(BallFilterParams::default());
        let ray = Vec2::new(1.0, 0.0);
        f.update(1_000_000, Vec2::new(0.0, 0.0), ray, 0.02, 0.01, &[]);
        f.update(1_016_000, Vec2::new(0.05, 0.01), ray, 0.02, 0.01, &[]);
        f.update(1_032_000, Vec2::new(0.10, 0.02), ray, 0.02, 0.01, &[]);
        let plain = |f: &BallFilter, now: Micros| {
            let (mut x, mut p) = (f.x, f.p);
            BallFilter::predict(&mut x, &mut p, &f.params, elapsed_s(now, f.t_us));
            (x, p)
        };
        for now in [
            1_032_000, 1_040_000, 1_900_123, 1_037_001, 1_037_001, 1_500_000, 1_032_001,
        ] {
            let e = f.estimate_at(now).unwrap();
            let (x, p) = plain(&f, now);
            assert_eq!(e.pos.x.to_bits(), x[0].to_bits(), "{now}");
            assert_eq!(e.vel.y.to_bits(), x[3].to_bits(), "{now}");
            let sigma = ((p[(0, 0)] + p[(1, 1)]) / 2.0).max(0.0).sqrt();
            assert_eq!(e.pos_sigma_m.to_bits(), sigma.to_bits(), "{now}");
        }
        // A new frame starts a new chain.
        f.update(1_048_000, Vec2::new(0.16, 0.03), ray, 0.02, 0.01, &[]);
        let e = f.estimate_at(1_300_000).unwrap();
        assert_eq!(e.pos.y.to_bits(), plain(&f, 1_300_000).0[1].to_bits());
    }

    /// A ball rolling along +x at 2.5 m/s slowing at 0.6 m/s², seen exactly every 15 ms except
    /// three frames in a row 0.4 m short along the ray (8σ): the pattern of a bounce. `body` is
    /// what the ball could bounce off (none: open floor). The filter's velocity at the end, and
    /// its stats.
    fn run_with_a_wild_run(body: Option<Circle>) -> (Vec2, BallFilterStats) {
        let mut f = BallFilter::new(BallFilterParams::default());
        let ray = Vec2::new(1.0, 0.0);
        let bodies: Vec<Circle> = body.into_iter().collect();
        let truth = |t: f64| Vec2::new(2.5 * t - 0.3 * t * t, 0.0);
        for k in 0..60 {
            let t = k as f64 * 0.015;
            let short = if (30..33).contains(&k) { 0.4 } else { 0.0 };
            let z = truth(t) - ray * short;
            f.update(1_000_000 + k * 15_000, z, ray, 0.05, 0.02, &bodies);
        }
        (f.estimate_at(1_000_000 + 59 * 15_000).unwrap().vel, f.stats)
    }

    #[test]
    fn a_run_of_wild_frames_in_open_floor_is_noise_not_a_bounce() {
        // At 0.9 s the ball is at x ≈ 2.0 m, rolling at 2.0 m/s.
        let (v, stats) = run_with_a_wild_run(None);
        assert_eq!(stats.manoeuvres, 0, "{stats:?}");
        assert!(stats.manoeuvres_out_of_reach >= 1, "{stats:?}");
        assert!((v.x - (2.5 - 0.6 * 0.885)).abs() < 0.1, "{v:?}");
        // The same frames with a robot on the ball's path there: it can have bounced, and the
        // velocity is freed to follow the frames.
        let robot = Circle {
            centre: Vec2::new(1.6, 0.0),
            radius_m: 0.36,
        };
        let (_, stats) = run_with_a_wild_run(Some(robot));
        assert!(stats.manoeuvres >= 1, "{stats:?}");
        assert_eq!(stats.manoeuvres_out_of_reach, 0, "{stats:?}");
        // A robot 1.5 m beside the path is out of the ball's reach.
        let beside = Circle {
            centre: Vec2::new(1.6, 1.5),
            radius_m: 0.36,
        };
        let (_, stats) = run_with_a_wild_run(Some(beside));
        assert_eq!(stats.manoeuvres, 0, "{stats:?}");
    }
}
