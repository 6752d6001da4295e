//! Two axes that finish together (Purwin & D'Andrea 2005): split the limits by an angle α,
//! a_x = a·cos α, a_y = a·sin α (and the same for v), and find the α at which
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
//!
//! The crossing is found by the Illinois variant of regula falsi, not by bisection, and in
//! u = ln tan α on the relative gap (T_x − T_y)/(T_x + T_y): each axis's time goes roughly as a
//! power of its share of the limits, so in u the relative gap is nearly a straight line and the
//! secant through the bracket lands close; halving the stale end's value keeps it from creeping.
//! In u the shares need no sine: cos α = 1/√(1 + e^2u), sin α = e^u·cos α. The end times meet to
//! 1e-9 of their sum in 6–9 evaluations where bisection spent 42 (the goto re-plans every 1 ms
//! tick for every robot: this was a third of the lab's time under callgrind).

use super::bang_bang_1d::BangBang1D;
use crate::geom::Vec2;

#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory2D {
    x: BangBang1D,
    y: BangBang1D,
    pub alpha_rad: f64,
    /// Both axes end at the same time.
    pub synchronised: bool,
    /// The equal-time split found by the search, as u = ln tan α (`None`: an end of the
    /// interval was taken): the next tick's plan starts its search here.
    pub split_u: Option<f64>,
}

/// A warm start brackets the last split by this much in u either side. Re-planned from the
/// state the last plan predicted, the equal-time split is the last one (the rest of a
/// synchronised plan is synchronised); the estimate's noise moves it by far less.
const NEAR_U: f64 = 1e-3;

/// Most evaluations of the root finder; it stops far sooner on the tolerances below.
const MAX_STEPS: usize = 60;
/// The axes' end times agree to this share of their sum (1 ns on a 1 s move): far below the
/// 1 ms a plan is followed for.
const REL_GAP_TOL: f64 = 1e-9;
/// The bracket on u = ln tan α this narrow ends the search.
const U_TOL: f64 = 1e-12;
const EDGE: f64 = 1e-6;

impl Trajectory2D {
    pub fn plan(p0: Vec2, v0: Vec2, target: Vec2, v_max: f64, a_max: f64) -> Self {
        Self::plan_near(p0, v0, target, v_max, a_max, None)
    }

    /// `plan`, its search started near `near_u` (the last tick's `split_u`): when the split
    /// still lies within `NEAR_U` of it, two evaluations bracket it and the ends of the interval
    /// are never evaluated.
    pub fn plan_near(
        p0: Vec2,
        v0: Vec2,
        target: Vec2,
        v_max: f64,
        a_max: f64,
        near_u: Option<f64>,
    ) -> Self {
        // Both axes for the split cos α = c, sin α = s.
        let axes = |c: f64, s: f64| {
            (
                BangBang1D::plan(p0.x, v0.x, target.x, v_max * c, a_max * c),
                BangBang1D::plan(p0.y, v0.y, target.y, v_max * s, a_max * s),
            )
        };
        let at_tan = |t: f64| {
            let c = 1.0 / (1.0 + t * t).sqrt();
            axes(c, t * c)
        };
        let rel_gap = |(tx, ty): (BangBang1D, BangBang1D)| {
            let (tx, ty) = (tx.duration_s(), ty.duration_s());
            (tx - ty) / (tx + ty)
        };
        // The split's ends as (cos α, sin α), each axis given at least its start speed; no
        // angle is needed until the end.
        let share = |v: f64| (v.abs() / v_max).min(1.0);
        let other = |a: f64| (1.0 - a * a).max(0.0).sqrt();
        let edge = EDGE.sin();
        let (s_lo, c_hi) = (share(v0.y).max(edge), share(v0.x).max(edge));
        let (mut lo, mut hi) = ((other(s_lo), s_lo), (c_hi, other(c_hi)));
        if lo.1 > hi.1 {
            // Already faster than v_max: no split keeps the limits; brake on the full range.
            (lo, hi) = ((other(edge), edge), (edge, other(edge)));
        }
        let to_u = |(c, s): (f64, f64)| (s / c).ln();
        let (u_lo, u_hi) = (to_u(lo), to_u(hi));
        let near = near_u
            .filter(|u| u - NEAR_U > u_lo && u + NEAR_U < u_hi)
            .map(|u| {
                let (a, b) = (u - NEAR_U, u + NEAR_U);
                ((a, rel_gap(at_tan(a.exp()))), (b, rel_gap(at_tan(b.exp()))))
            })
            .filter(|((_, fa), (_, fb))| *fa < 0.0 && *fb > 0.0);
        if let Some((a, b)) = near {
            let u = crossing(|u| rel_gap(at_tan(u.exp())), a, b);
            return Self::at_split(u, at_tan);
        }
        let (ends_lo, ends_hi) = (axes(lo.0, lo.1), axes(hi.0, hi.1));
        let gap = |(x, y): &(BangBang1D, BangBang1D)| x.duration_s() - y.duration_s();
        let (g_lo, g_hi) = (gap(&ends_lo), gap(&ends_hi));
        let ((c, s), synchronised, (x, y)) = if g_lo >= 0.0 {
            (lo, g_lo.abs() < 1e-9, ends_lo)
        } else if g_hi <= 0.0 {
            (hi, g_hi.abs() < 1e-9, ends_hi)
        } else {
            let u = crossing(
                |u| rel_gap(at_tan(u.exp())),
                (u_lo, rel_gap(ends_lo)),
                (u_hi, rel_gap(ends_hi)),
            );
            return Self::at_split(u, at_tan);
        };
        Trajectory2D {
            x,
            y,
            alpha_rad: s.atan2(c),
            synchronised,
            split_u: None,
        }
    }

    /// The synchronised plan at the split u = ln tan α the search found.
    fn at_split(u: f64, at_tan: impl Fn(f64) -> (BangBang1D, BangBang1D)) -> Self {
        let t = u.exp();
        let (x, y) = at_tan(t);
        Trajectory2D {
            x,
            y,
            alpha_rad: t.atan(),
            synchronised: true,
            split_u: Some(u),
        }
    }

    pub fn duration_s(&self) -> f64 {
        self.x.duration_s().max(self.y.duration_s())
    }

    /// How far apart the two axes finish (0 when synchronised, up to the search's tolerance).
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

/// The u in (lo, hi) where the increasing `gap` crosses zero, given gap(lo) < 0 < gap(hi):
/// regula falsi with the Illinois halving of the end that stayed put, a bisection step when
/// the secant leaves the bracket.
fn crossing(gap: impl Fn(f64) -> f64, lo: (f64, f64), hi: (f64, f64)) -> f64 {
    let ((mut a, mut fa), (mut b, mut fb)) = (lo, hi);
    // Which end moved last: -1 the low one, 1 the high one.
    let mut moved = 0;
    for _ in 0..MAX_STEPS {
        let mut m = (a * fb - b * fa) / (fb - fa);
        if !(m > a && m < b) {
            m = 0.5 * (a + b);
        }
        let fm = gap(m);
        if fm.abs() < REL_GAP_TOL {
            return m;
        }
        if fm > 0.0 {
            (b, fb) = (m, fm);
            if moved == 1 {
                fa *= 0.5;
            }
            moved = 1;
        } else {
            (a, fa) = (m, fm);
            if moved == -1 {
                fb *= 0.5;
            }
            moved = -1;
        }
        if b - a < U_TOL {
            break;
        }
    }
    if fa.abs() < fb.abs() {
        a
    } else {
        b
    }
}
