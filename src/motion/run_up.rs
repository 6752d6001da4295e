//! The push run-up along the face normal: reach the push speed a little before the contact
//! point, at the moment the ball gets there.
//!
//! The profile is "cruise, then accelerate": cruise at v_c (which may be negative, backing up to
//! make room), then accelerate at `a_run` to the push speed s, reached `settle_m` before the
//! contact point, and hold s through the ball. Re-solved every tick from the remaining distance
//! and the ball's time to go, so it is a feedback law.
//!
//! The other law here is minimum effort (acceleration linear in time to x = 0, v = s at t_go).
//! From a standing start at the planned waiting pose (a pass) it is smooth and scores. But when
//! the run-up has more time than room, as when a solo pusher arrives at its pose late and
//! moving, its acceleration starts low and ends above a_max: the robot creeps, saturates and
//! meets the ball short of speed. A face short of speed sends the ball off its line and short of
//! the goal (seen in the slow-ball runs: faces at 1.0–1.1 m/s of a planned 1.3, pushed balls
//! dying 0.2 m before the line). Cruise-then-accelerate spends the spare time first and keeps
//! `a_max − a_run` in hand for the end.

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunUp {
    /// Face speed along the normal at the contact (m/s).
    pub push_speed_mps: f64,
    /// Acceleration the final segment is planned with (m/s²), below `a_max_mps2`.
    pub a_run_mps2: f64,
    pub a_max_mps2: f64,
    /// Fastest the cruise may back away (m/s) and go beyond the push speed to catch up.
    pub back_max_mps: f64,
    pub overspeed_mps: f64,
    /// The push speed is reached this far before the contact point (m).
    pub settle_m: f64,
}

/// How quickly a cruise speed is taken up (s): a few control periods.
const TAKE_UP_S: f64 = 0.05;
/// Slower than the final segment's start by this much is behind it.
const LAG_MPS: f64 = 0.05;

impl RunUp {
    /// Minimum effort instead: the acceleration (linear in time) that reaches the contact point
    /// at the push speed exactly at t_go, clamped to ±a_max.
    pub fn minimum_effort_accel(&self, dist_m: f64, v_mps: f64, t_go_s: f64) -> f64 {
        let (s, t) = (self.push_speed_mps, t_go_s.max(1e-3));
        (6.0 * (dist_m - v_mps * t) / (t * t) - 2.0 * (s - v_mps) / t)
            .clamp(-self.a_max_mps2, self.a_max_mps2)
    }

    /// The face speed this run-up will have at the contact, `dist_m` away at `v_mps`: the push
    /// speed, unless a_max cannot reach it in the room left.
    pub fn speed_at_contact(&self, dist_m: f64, v_mps: f64) -> f64 {
        let s = self.push_speed_mps;
        if v_mps >= s {
            return v_mps.min(s + self.overspeed_mps);
        }
        let reach = (v_mps * v_mps.abs() + 2.0 * self.a_max_mps2 * dist_m.max(0.0)).max(0.0);
        reach.sqrt().min(s)
    }

    /// The law this tick, `dist_m` before the contact point, moving at `v_mps` along the
    /// normal, the ball due there in `t_go_s`: the acceleration to command and the timing error
    /// it will leave, solved once for both.
    pub fn solve(&self, dist_m: f64, v_mps: f64, t_go_s: f64) -> RunUpSolution {
        let step = self.step(dist_m, v_mps, t_go_s);
        RunUpSolution {
            accel_mps2: self.accel_of(&step, v_mps),
            timing_error_s: self.timing_error_of(&step, dist_m, v_mps, t_go_s),
        }
    }

    /// Always within ±`a_max_mps2`.
    fn accel_of(&self, step: &Step, v_mps: f64) -> f64 {
        let a_max = self.a_max_mps2;
        let towards = |v: f64| ((v - v_mps) / TAKE_UP_S).clamp(-a_max, a_max);
        match *step {
            Step::Hold => towards(v_mps.clamp(0.0, self.push_speed_mps.max(0.0))),
            Step::Settle => towards(self.push_speed_mps),
            Step::Cruise(v_c) => towards(v_c),
            Step::Final(a) | Step::Early { accel: a, .. } => a,
            Step::Late => towards(self.push_speed_mps + self.overspeed_mps),
        }
    }

    /// When the face will reach the contact point under this law, less when the ball gets
    /// there (s): 0 on schedule, > 0 late, < 0 early.
    fn timing_error_of(&self, step: &Step, dist_m: f64, v_mps: f64, t_go_s: f64) -> f64 {
        match *step {
            Step::Hold | Step::Settle | Step::Cruise(_) | Step::Final(_) => 0.0,
            Step::Early { arrival_s, .. } => arrival_s - t_go_s,
            Step::Late => {
                // Earliest arrival: a_max up to the push speed, then the push speed.
                let (s, a) = (self.push_speed_mps, self.a_max_mps2);
                let v = v_mps.min(s);
                let d_acc = (s * s - v * v) / (2.0 * a);
                let t = if d_acc >= dist_m {
                    ((v * v + 2.0 * a * dist_m).max(0.0).sqrt() - v) / a
                } else {
                    (s - v) / a + (dist_m - d_acc) / s
                };
                (t - t_go_s).max(0.0)
            }
        }
    }

    fn step(&self, dist_m: f64, v_mps: f64, t_go_s: f64) -> Step {
        let s = self.push_speed_mps;
        let a_max = self.a_max_mps2;
        if !(dist_m.is_finite() && v_mps.is_finite() && t_go_s.is_finite()) || s <= 0.0 {
            return Step::Hold;
        }
        let d = dist_m - self.settle_m;
        let t = t_go_s - self.settle_m / s;
        if d <= 0.0 {
            // Inside the settle distance: at the push speed, whatever the clock says.
            return Step::Settle;
        }
        let required = ((s * s - v_mps * v_mps) / (2.0 * d)).clamp(-a_max, a_max);
        // Cruise speed v_c with v_c·t1 + (s² − v_c²)/(2a) = d and t1 + (s − v_c)/a = t, i.e.
        // v_c² + 2·v_c·(a·t − s) + s² − 2·a·d = 0, the root with t1 = √disc / a ≥ 0. If the
        // planned final acceleration cannot fit the time and room, a_max may.
        for a in [self.a_run_mps2.clamp(1e-3, a_max), a_max] {
            let b = a * t - s;
            let disc = b * b - s * s + 2.0 * a * d;
            if t <= 0.0 || disc < 0.0 {
                continue;
            }
            let v_c = -b + disc.sqrt();
            if v_c > s {
                // Only a cruise faster than the push speed would be in time: late.
                return Step::Late;
            }
            if disc.sqrt() / a > TAKE_UP_S {
                return Step::Cruise(v_c.max(-self.back_max_mps));
            }
            // The final segment is now: exactly to the push speed at the settle point, unless
            // we are behind it.
            return if v_mps < v_c - LAG_MPS {
                Step::Late
            } else {
                Step::Final(required)
            };
        }
        let t_commit = if v_mps + s > 0.0 {
            2.0 * d / (v_mps + s)
        } else {
            f64::INFINITY
        };
        if t_commit >= t {
            // Late even accelerating now: speed first, timing as it comes.
            Step::Late
        } else {
            // Early with no time left to spend: still meet the ball at speed.
            Step::Early {
                accel: required,
                arrival_s: t_commit + self.settle_m / s,
            }
        }
    }
}

/// What the law asks for this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunUpSolution {
    /// Acceleration along the normal to command (m/s²).
    pub accel_mps2: f64,
    /// When the face will reach the contact point less when the ball gets there (s): 0 on
    /// schedule, > 0 late, < 0 early.
    pub timing_error_s: f64,
}

/// What the run-up law does this tick.
enum Step {
    /// No usable input: hold the speed (within 0 … s).
    Hold,
    Settle,
    Cruise(f64),
    Final(f64),
    Early {
        accel: f64,
        arrival_s: f64,
    },
    Late,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_up() -> RunUp {
        RunUp {
            push_speed_mps: 1.3,
            a_run_mps2: 2.0,
            a_max_mps2: 3.0,
            back_max_mps: 1.0,
            overspeed_mps: 0.15,
            settle_m: 0.05,
        }
    }

    /// Integrate the law at 1 kHz with velocity commands (the robot's own a_max applies) until
    /// the contact point; returns (time, speed) there.
    fn fly(r: &RunUp, dist: f64, v0: f64, t_ball: f64) -> (f64, f64) {
        let dt = 1e-3;
        let (mut x, mut v, mut t) = (0.0, v0, 0.0);
        while x < dist && t < 10.0 {
            let a = r.solve(dist - x, v, t_ball - t).accel_mps2;
            assert!(a.abs() <= r.a_max_mps2 + 1e-9, "{a}");
            v += a * dt;
            x += v * dt;
            t += dt;
        }
        (t, v)
    }

    #[test]
    fn spare_time_is_spent_first_and_the_face_arrives_at_speed_on_time() {
        let r = run_up();
        // 0.5 m of room and a second: 1.3 m/s needs 0.42 m at 2 m/s²; the rest is cruise.
        for (dist, v0, t_ball) in [
            (0.5, 0.0, 1.0),
            (0.6, 0.0, 1.5),
            (0.45, 0.2, 0.8),
            (0.3, 0.0, 1.2),
        ] {
            let (t, v) = fly(&r, dist, v0, t_ball);
            assert!((t - t_ball).abs() < 0.05, "{dist} {v0} {t_ball}: at {t:.3}");
            assert!((v - 1.3).abs() < 0.03, "{dist} {v0} {t_ball}: {v:.3} m/s");
        }
    }

    #[test]
    fn too_little_room_backs_up_first() {
        let r = run_up();
        // 0.2 m of room cannot hold a 2 m/s² run-up to 1.3 m/s: the law backs away first.
        assert!(r.solve(0.2, 0.0, 1.5).accel_mps2 < 0.0);
        let (t, v) = fly(&r, 0.2, 0.0, 1.5);
        assert!((t - 1.5).abs() < 0.05, "{t}");
        assert!((v - 1.3).abs() < 0.05, "{v}");
    }

    #[test]
    fn late_means_full_speed_not_a_slow_face() {
        let r = run_up();
        // The ball is due before the robot could get there: it goes for speed at once ...
        assert_eq!(r.solve(0.6, 0.0, 0.3).accel_mps2, r.a_max_mps2);
        let (t, v) = fly(&r, 0.6, 0.0, 0.3);
        assert!(t > 0.3);
        // ... and meets the ball at the push speed (a little over), never short of it.
        assert!((1.3 - 1e-6..=1.3 + 0.15 + 1e-6).contains(&v), "{v}");
    }

    #[test]
    fn the_minimum_effort_trap_does_not_leave_it_short() {
        // Room for an average of 0.28 m/s over 0.9 s: minimum effort creeps, ends saturated at
        // a_max and meets the ball short of speed; the cruise law backs up first and does not.
        let r = run_up();
        let fly_with = |law: &dyn Fn(f64, f64, f64) -> f64| {
            let dt = 1e-3;
            let (mut x, mut v, mut t, mut peak) = (0.0, 0.0, 0.0, 0.0f64);
            while x < 0.25 && t < 2.0 {
                let a = law(0.25 - x, v, 0.9 - t);
                peak = peak.max(a);
                v += a * dt;
                x += v * dt;
                t += dt;
            }
            (peak, v)
        };
        let (peak, v) = fly_with(&|d, v, t| r.minimum_effort_accel(d, v, t));
        assert!(
            peak >= r.a_max_mps2 - 1e-9 && v < 1.25,
            "minimum effort: {peak}, {v}"
        );
        let (_, v) = fly_with(&|d, v, t| r.solve(d, v, t).accel_mps2);
        assert!((v - 1.3).abs() < 0.03, "cruise law: {v}");
    }

    #[test]
    fn speed_at_contact_is_the_push_speed_unless_out_of_room() {
        let r = run_up();
        assert_eq!(r.speed_at_contact(1.0, 0.0), 1.3);
        // 0.1 m at 0.5 m/s: √(0.25 + 0.6) = 0.92 m/s at most.
        assert!((r.speed_at_contact(0.1, 0.5) - 0.85f64.sqrt()).abs() < 1e-12);
        assert_eq!(r.speed_at_contact(0.1, 2.0), 1.45);
    }

    #[test]
    fn the_timing_error_says_early_or_late_when_the_schedule_cannot_be_kept() {
        let r = run_up();
        assert_eq!(r.solve(0.5, 0.0, 1.0).timing_error_s, 0.0);
        // 0.6 m from rest: at least 0.43 s to 1.3 m/s, then 0.6 − 0.28 m at 1.3: 0.68 s.
        let late = r.solve(0.6, 0.0, 0.3).timing_error_s;
        assert!(
            (late - (1.3 / 3.0 + (0.6 - 1.69 / 6.0) / 1.3 - 0.3)).abs() < 1e-9,
            "{late}"
        );
        // 0.15 m at 0.7 m/s with 0.44 s to go: no cruise fits, it must accelerate now and
        // arrives at 2·0.1/(0.7 + 1.3) + 0.05/1.3 s, 0.3 s early.
        let early = r.solve(0.15, 0.7, 0.44).timing_error_s;
        assert!((early - (0.1 + 0.05 / 1.3 - 0.44)).abs() < 1e-9, "{early}");
    }

    #[test]
    fn nonsense_input_holds_still_or_keeps_the_speed_within_limits() {
        let r = run_up();
        for a in [
            r.solve(f64::NAN, 0.5, 1.0).accel_mps2,
            r.solve(0.5, 0.5, f64::INFINITY).accel_mps2,
            r.solve(-1.0, 0.0, 1.0).accel_mps2,
        ] {
            assert!(a.is_finite() && a.abs() <= r.a_max_mps2);
        }
    }
}
