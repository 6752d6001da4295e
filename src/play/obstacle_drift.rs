//! How the opponents drift over a pass's few seconds, for the lane checks. The obstacle tracks'
//! own velocities follow a manoeuvring-target model (fit to gate the team merge, not to
//! predict): on opponents standing still they read 0.23 m/s at the median and 0.46 m/s at the
//! 90th percentile (measured on the pusher-path drill), which carried over a 3 s pass moves
//! a standing robot a metre. The slope of the same obstacle's positions over a second and a
//! half is a far steadier velocity.

use std::collections::VecDeque;

use crate::clock::{elapsed_s, Micros};
use crate::geom::{Circle, Vec2};

/// The displacement is taken over about this long ...
const BASELINE_US: Micros = 1_500_000;
/// ... and at least this long (earlier, nothing is known to move).
const MIN_BASELINE_US: Micros = 500_000;
/// An obstacle then and now are the same one when this close, plus what it can drive in the
/// time between (an MSL robot's top speed).
const SAME_M: f64 = 0.3;
const TOP_SPEED_MPS: f64 = 2.5;

/// Snapshots of where the obstacles were, newest last, and the drift of those last seen.
#[derive(Debug, Clone, Default)]
pub struct ObstacleDrift {
    seen: VecDeque<(Micros, Vec<Vec2>)>,
    /// The velocities of the obstacles of the last `observe`, same order.
    latest: Vec<Vec2>,
}

impl ObstacleDrift {
    /// Where the obstacles are now (call a few times a second); their drift is then
    /// `velocities()`, worked out once for every lane checked until the next call.
    pub fn observe(&mut self, now: Micros, obstacles: &[Circle]) {
        self.seen
            .push_back((now, obstacles.iter().map(|o| o.centre).collect()));
        // Keep the newest snapshot at least a baseline old, drop the ones before it.
        while self.seen.len() > 1
            && self
                .seen
                .get(1)
                .is_some_and(|(t, _)| now.saturating_sub(*t) >= BASELINE_US)
        {
            self.seen.pop_front();
        }
        self.latest = self.fit(now, obstacles);
    }

    /// The velocities again for `obstacles` as they are now, from the snapshots kept (no new
    /// snapshot): a search that finishes a few ticks after its check lines the velocities up
    /// with the obstacles it checks lanes against.
    pub fn refit(&mut self, now: Micros, obstacles: &[Circle]) {
        self.latest = self.fit(now, obstacles);
    }

    /// The obstacles of the last `observe` (or `refit`): each one's velocity.
    pub fn velocities(&self) -> &[Vec2] {
        &self.latest
    }

    /// Each obstacle's velocity over the baseline (same order as `obstacles`): the least-squares
    /// slope through where it was in every snapshot (nearest neighbour, within what it can
    /// drive), a third of the two-point difference's noise over a second and a half of
    /// snapshots; zero where it is new or nothing is old enough.
    fn fit(&self, now: Micros, obstacles: &[Circle]) -> Vec<Vec2> {
        obstacles
            .iter()
            .map(|o| {
                let (mut n, mut st, mut stt) = (0.0, 0.0, 0.0);
                let (mut sp, mut stp) = (Vec2::ZERO, Vec2::ZERO);
                let mut oldest = 0.0f64;
                for (t, old) in &self.seen {
                    let dt = elapsed_s(now, *t);
                    let nearest = old
                        .iter()
                        .min_by(|a, b| a.distance(o.centre).total_cmp(&b.distance(o.centre)));
                    let Some(&p) =
                        nearest.filter(|p| p.distance(o.centre) < SAME_M + TOP_SPEED_MPS * dt)
                    else {
                        continue;
                    };
                    // Time measured backwards from now: the slope comes out negated.
                    n += 1.0;
                    st += dt;
                    stt += dt * dt;
                    sp += p;
                    stp += p * dt;
                    oldest = oldest.max(dt);
                }
                let var_t = n * stt - st * st;
                if oldest * 1e6 < MIN_BASELINE_US as f64 || var_t <= 1e-12 {
                    return Vec2::ZERO;
                }
                (stp * n - sp * st) * (-1.0 / var_t)
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, y: f64) -> Circle {
        Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.25,
        }
    }

    #[test]
    fn a_walker_reads_its_pace_a_stander_none() {
        let mut d = ObstacleDrift::default();
        for k in 0..=20 {
            let t = k * 100_000;
            let s = crate::clock::micros_to_s(t);
            // One walks along x at 0.4 m/s, one stands (2 cm of noise, alternating).
            let noise = if k % 2 == 0 { 0.02 } else { -0.02 };
            d.observe(t, &[at(1.0 + 0.4 * s, 2.0), at(-2.0 + noise, 3.0)]);
        }
        // The last of those was at 2 s: the walker at (1.8, 2.0), the stander at (-1.98, 3.0).
        let v = d.velocities();
        assert!((v[0].x - 0.4).abs() < 0.03 && v[0].y.abs() < 1e-9, "{v:?}");
        assert!(v[1].norm() < 0.05, "{v:?}");
        // Too early to say: standing.
        let mut fresh = ObstacleDrift::default();
        fresh.observe(0, &[at(1.0, 2.0)]);
        fresh.observe(300_000, &[at(1.1, 2.0)]);
        assert_eq!(fresh.velocities(), &[Vec2::ZERO]);
    }
}
