//! Two axes that finish together (Purwin & D'Andrea 2005): split the limits by an angle α,
//! a_x = a·cos α, a_y = a·sin α (and the same for v), and find by bisection the α at which
//! both 1-D trajectories take equal time. T_x grows with α and T_y shrinks, so the crossing is
//! unique.
//!
//! The search is confined to splits that give each axis at least its start speed
//! (|v0x| ≤ v_max·cos α, |v0y| ≤ v_max·sin α); that interval is never empty when |v0| ≤ v_max.
//! Inside it every 1-D profile stays within its share, so every sample honours the *vector*
//! limits: |v|² ≤ v_max²(cos²α + sin²α). A split outside it would let one axis brake from above
//! its share while the other speeds up, and |v| would pass v_max. When the equal-time α lies
//! outside the interval, the nearest end is taken: the slower axis sets the time and the other
//! arrives early (`synchronised` is then false).

use super::bang_bang_1d::BangBang1D;
use crate::geom::Vec2;

#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory2D {
    x: BangBang1D,
    y: BangBang1D,
    pub alpha_rad: f64,
    /// Both axes end at the same time.
    pub synchronised: bool,
}

const BISECTION_STEPS: usize = 40;
const EDGE: f64 = 1e-6;

impl Trajectory2D {
    pub fn plan(p0: Vec2, v0: Vec2, target: Vec2, v_max: f64, a_max: f64) -> Self {
        let axes = |alpha: f64| {
            let (s, c) = alpha.sin_cos();
            (
                BangBang1D::plan(p0.x, v0.x, target.x, v_max * c, a_max * c),
                BangBang1D::plan(p0.y, v0.y, target.y, v_max * s, a_max * s),
            )
        };
        let gap = |alpha: f64| {
            let (tx, ty) = axes(alpha);
            tx.duration_s() - ty.duration_s()
        };
        let full = (EDGE, std::f64::consts::FRAC_PI_2 - EDGE);
        let share = |v: f64| (v.abs() / v_max).min(1.0);
        let (mut lo, mut hi) = (
            share(v0.y).asin().max(full.0),
            share(v0.x).acos().min(full.1),
        );
        if lo > hi {
            // Already faster than v_max: no split keeps the limits; brake on the full range.
            (lo, hi) = full;
        }
        let (alpha, synchronised) = if gap(lo) >= 0.0 {
            (lo, gap(lo).abs() < 1e-9)
        } else if gap(hi) <= 0.0 {
            (hi, gap(hi).abs() < 1e-9)
        } else {
            for _ in 0..BISECTION_STEPS {
                let mid = 0.5 * (lo + hi);
                if gap(mid) > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            (0.5 * (lo + hi), true)
        };
        let (x, y) = axes(alpha);
        Trajectory2D {
            x,
            y,
            alpha_rad: alpha,
            synchronised,
        }
    }

    pub fn duration_s(&self) -> f64 {
        self.x.duration_s().max(self.y.duration_s())
    }

    /// How far apart the two axes finish (0 when synchronised, up to bisection precision).
    pub fn end_gap_s(&self) -> f64 {
        (self.x.duration_s() - self.y.duration_s()).abs()
    }

    /// Position, velocity and acceleration at time `t`.
    pub fn sample(&self, t: f64) -> (Vec2, Vec2, Vec2) {
        let (px, vx, ax) = self.x.sample(t);
        let (py, vy, ay) = self.y.sample(t);
        (Vec2::new(px, py), Vec2::new(vx, vy), Vec2::new(ax, ay))
    }
}
