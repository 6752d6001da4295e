//! One axis, time-optimal from any start velocity to rest at a target, under |v| ≤ v_max and
//! |a| ≤ a_max: accelerate (or brake to v_max first), cruise, brake.
//!
//! Work in the frame of the direction `s` we must finally travel: s = sign(d − d_stop), where
//! d_stop = v0·|v0|/(2a) is where braking now would stop us. In that frame the start velocity v
//! may be negative (moving away, or overshooting); accelerating from v to a peak v_p and braking
//! to rest covers (2·v_p² − v²)/(2a), so v_p = √(a·D + v²/2), clipped at v_max with a cruise.

#[derive(Debug, Clone, Copy, PartialEq)]
struct Phase {
    duration_s: f64,
    accel: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BangBang1D {
    x0: f64,
    v0: f64,
    phases: [Phase; 3],
}

impl BangBang1D {
    pub fn plan(x0: f64, v0: f64, xf: f64, v_max: f64, a_max: f64) -> Self {
        let none = Phase {
            duration_s: 0.0,
            accel: 0.0,
        };
        if !(a_max > 0.0 && v_max > 0.0 && x0.is_finite() && v0.is_finite() && xf.is_finite()) {
            return BangBang1D {
                x0,
                v0,
                phases: [none; 3],
            };
        }
        let d = xf - x0;
        let d_stop = v0 * v0.abs() / (2.0 * a_max);
        let s = if d - d_stop >= 0.0 { 1.0 } else { -1.0 };
        let (dist, v) = (s * d, s * v0);
        let a = a_max;
        let phases = if v > v_max {
            // Too fast toward the target: brake to v_max, cruise, brake to rest.
            let t1 = (v - v_max) / a;
            let d1 = (v * v - v_max * v_max) / (2.0 * a);
            let d3 = v_max * v_max / (2.0 * a);
            let t2 = ((dist - d1 - d3) / v_max).max(0.0);
            [
                Phase {
                    duration_s: t1,
                    accel: -s * a,
                },
                Phase {
                    duration_s: t2,
                    accel: 0.0,
                },
                Phase {
                    duration_s: v_max / a,
                    accel: -s * a,
                },
            ]
        } else {
            let vp = (a * dist + v * v / 2.0).max(0.0).sqrt();
            if vp <= v_max {
                [
                    Phase {
                        duration_s: (vp - v) / a,
                        accel: s * a,
                    },
                    none,
                    Phase {
                        duration_s: vp / a,
                        accel: -s * a,
                    },
                ]
            } else {
                let d1 = (v_max * v_max - v * v) / (2.0 * a);
                let d3 = v_max * v_max / (2.0 * a);
                [
                    Phase {
                        duration_s: (v_max - v) / a,
                        accel: s * a,
                    },
                    Phase {
                        duration_s: ((dist - d1 - d3) / v_max).max(0.0),
                        accel: 0.0,
                    },
                    Phase {
                        duration_s: v_max / a,
                        accel: -s * a,
                    },
                ]
            }
        };
        BangBang1D {
            x0,
            v0,
            phases: phases.map(|p| Phase {
                duration_s: p.duration_s.max(0.0),
                ..p
            }),
        }
    }

    pub fn duration_s(&self) -> f64 {
        self.phases.iter().map(|p| p.duration_s).sum()
    }

    /// Position, velocity and acceleration at time `t` (held at rest after the end).
    pub fn sample(&self, t: f64) -> (f64, f64, f64) {
        let (mut x, mut v) = (self.x0, self.v0);
        let mut left = t.max(0.0);
        for p in &self.phases {
            let h = left.min(p.duration_s);
            if left <= p.duration_s {
                return (x + v * h + 0.5 * p.accel * h * h, v + p.accel * h, p.accel);
            }
            x += v * h + 0.5 * p.accel * h * h;
            v += p.accel * h;
            left -= h;
        }
        (x, v, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VM: f64 = 2.5;
    const AM: f64 = 3.0;

    fn end(t: &BangBang1D) -> (f64, f64) {
        let (x, v, _) = t.sample(t.duration_s());
        (x, v)
    }

    #[test]
    fn rest_to_rest_short_is_triangular() {
        // D < v²/a: T = 2·√(D/a).
        let t = BangBang1D::plan(0.0, 0.0, 1.0, VM, AM);
        assert!((t.duration_s() - 2.0 * (1.0f64 / AM).sqrt()).abs() < 1e-12);
        let (x, v) = end(&t);
        assert!((x - 1.0).abs() < 1e-9 && v.abs() < 1e-9);
    }

    #[test]
    fn rest_to_rest_long_cruises() {
        // T = D/v_max + v_max/a.
        let t = BangBang1D::plan(2.0, 0.0, -8.0, VM, AM);
        assert!((t.duration_s() - (10.0 / VM + VM / AM)).abs() < 1e-12);
        let (x, v) = end(&t);
        assert!((x + 8.0).abs() < 1e-9 && v.abs() < 1e-9);
    }

    #[test]
    fn start_velocity_toward() {
        // v0 = 1 toward a target 1 m away: v_p = √(3 + 0.5); T = (v_p − 1)/3 + v_p/3.
        let t = BangBang1D::plan(0.0, 1.0, 1.0, VM, AM);
        let vp = (AM * 1.0 + 0.5f64).sqrt();
        assert!((t.duration_s() - ((vp - 1.0) / AM + vp / AM)).abs() < 1e-12);
        assert!((end(&t).0 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn start_velocity_away() {
        // v0 = −2 away from a target 1 m ahead: v_p = √(3 + 2) = 2.236 < v_max.
        let t = BangBang1D::plan(0.0, -2.0, 1.0, VM, AM);
        let vp = (AM * 1.0 + 2.0f64).sqrt();
        assert!((t.duration_s() - ((vp + 2.0) / AM + vp / AM)).abs() < 1e-12);
        assert!((end(&t).0 - 1.0).abs() < 1e-9);
    }

    #[test]
    fn overshooting_turns_back() {
        // v0 = 3 toward a target 1 m ahead: braking needs 1.5 m, so it overshoots and returns.
        // In the reversed frame D = −1, v = −3: v_p = √(−3 + 4.5).
        let t = BangBang1D::plan(0.0, 3.0, 1.0, 10.0, AM);
        let vp = (-AM + 4.5f64).sqrt();
        assert!((t.duration_s() - ((vp + 3.0) / AM + vp / AM)).abs() < 1e-12);
        let (x, v) = end(&t);
        assert!((x - 1.0).abs() < 1e-9 && v.abs() < 1e-9);
    }

    #[test]
    fn faster_than_v_max_brakes_first() {
        let t = BangBang1D::plan(0.0, 4.0, 10.0, VM, AM);
        let (x, v) = end(&t);
        assert!((x - 10.0).abs() < 1e-9 && v.abs() < 1e-9);
        let (_, v_06, _) = t.sample(0.6);
        assert!(v_06 <= 4.0);
        let d1 = (16.0 - VM * VM) / (2.0 * AM);
        let d3 = VM * VM / (2.0 * AM);
        let expect = (4.0 - VM) / AM + (10.0 - d1 - d3) / VM + VM / AM;
        assert!((t.duration_s() - expect).abs() < 1e-12);
    }
}
