//! How right the robots' pictures are, judged against the world's ground truth during trials:
//! each robot's own obstacle tracks and ball against the team's merged ones (issue 11). The
//! merge earns its keep when its error is lower than one robot's, and when it knows obstacles
//! one robot cannot see (recall).

use serde::Serialize;

use crate::brain::Brain;
use crate::geom::{Circle, Vec2};
use crate::world::World;

/// An estimate farther than this from every true obstacle is a false track, not an error.
const MATCH_M: f64 = 1.0;
/// A true obstacle is known when some estimate lies this close.
const RECALL_M: f64 = 0.5;

fn nearest(estimates: &[Circle], t: Vec2) -> f64 {
    estimates
        .iter()
        .map(|e| e.centre.distance(t))
        .fold(f64::INFINITY, f64::min)
}

/// Squared errors and counts of one kind of estimate; sums add across trials in index order.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct ErrorSum {
    pub sq_sum_m2: f64,
    pub matched: u64,
    pub false_tracks: u64,
    /// True obstacles with an estimate near them, of all the true obstacles sampled.
    pub known: u64,
    pub truths: u64,
}

impl ErrorSum {
    fn add(&mut self, o: &ErrorSum) {
        self.sq_sum_m2 += o.sq_sum_m2;
        self.matched += o.matched;
        self.false_tracks += o.false_tracks;
        self.known += o.known;
        self.truths += o.truths;
    }

    /// Per true obstacle, the error of the nearest estimate (within `MATCH_M`); estimates near
    /// no true obstacle are false tracks. `counts(i)` says whether truth `i` is to be judged
    /// (the paired comparison judges only truths both pictures know).
    fn obstacles(&mut self, estimates: &[Circle], truth: &[Vec2], counts: impl Fn(usize) -> bool) {
        self.false_tracks += estimates
            .iter()
            .filter(|e| truth.iter().all(|t| t.distance(e.centre) > MATCH_M))
            .count() as u64;
        for (i, t) in truth.iter().enumerate() {
            if !counts(i) {
                continue;
            }
            self.truths += 1;
            let d = nearest(estimates, *t);
            if d <= MATCH_M {
                self.sq_sum_m2 += d * d;
                self.matched += 1;
            }
            if d <= RECALL_M {
                self.known += 1;
            }
        }
    }

    fn point(&mut self, estimate: Option<Vec2>, truth: Vec2) {
        self.truths += 1;
        if let Some(e) = estimate {
            let d = e.distance(truth);
            self.sq_sum_m2 += d * d;
            self.matched += 1;
            self.known += 1;
        }
    }

    fn summary(&self) -> ErrorSummary {
        let ratio = |a: u64, b: u64| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        ErrorSummary {
            rms_m: if self.matched == 0 {
                0.0
            } else {
                (self.sq_sum_m2 / self.matched as f64).sqrt()
            },
            recall: ratio(self.known, self.truths),
            false_per_sample: ratio(self.false_tracks, self.truths),
            samples: self.matched,
        }
    }
}

/// Own versus merged, for obstacles and the ball.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct WorldmodelError {
    pub own_obstacles: ErrorSum,
    pub merged_obstacles: ErrorSum,
    /// Only the true obstacles the robot's own tracks know: like against like.
    pub own_paired: ErrorSum,
    pub merged_paired: ErrorSum,
    pub own_ball: ErrorSum,
    pub merged_ball: ErrorSum,
}

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct ErrorSummary {
    pub rms_m: f64,
    /// Share of true obstacles (ball: of samples) with an estimate near them.
    pub recall: f64,
    /// Estimates near no true obstacle, per true obstacle sampled.
    pub false_per_sample: f64,
    pub samples: u64,
}

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct WorldmodelSummary {
    pub own_obstacles: ErrorSummary,
    pub merged_obstacles: ErrorSummary,
    pub own_paired: ErrorSummary,
    pub merged_paired: ErrorSummary,
    pub own_ball: ErrorSummary,
    pub merged_ball: ErrorSummary,
}

impl WorldmodelError {
    pub fn add(&mut self, o: &WorldmodelError) {
        self.own_obstacles.add(&o.own_obstacles);
        self.merged_obstacles.add(&o.merged_obstacles);
        self.own_paired.add(&o.own_paired);
        self.merged_paired.add(&o.merged_paired);
        self.own_ball.add(&o.own_ball);
        self.merged_ball.add(&o.merged_ball);
    }

    /// One look at every localised brain's picture against the world.
    pub fn sample(&mut self, world: &World, brains: &[Brain]) {
        let now = world.now_us();
        for (i, brain) in brains.iter().enumerate() {
            if !brain.localised() {
                continue;
            }
            let team = world.robots[i].team;
            // The obstacles for this robot: the world's, and every robot of the other side.
            let truth: Vec<Vec2> = world
                .obstacles
                .iter()
                .map(|o| o.pos)
                .chain(
                    world
                        .robots
                        .iter()
                        .filter(|r| r.team != team)
                        .map(|r| r.pose.pos),
                )
                .collect();
            // One merge per look: the team view holds the very obstacles the brain plans with.
            let view = brain.team_view(now);
            let own = brain.own_obstacles(now);
            let merged: Vec<Circle> = view.obstacles.iter().map(|o| o.circle()).collect();
            self.own_obstacles.obstacles(&own, &truth, |_| true);
            self.merged_obstacles.obstacles(&merged, &truth, |_| true);
            let known = |i: usize| nearest(&own, truth[i]) <= MATCH_M;
            self.own_paired.obstacles(&own, &truth, known);
            self.merged_paired.obstacles(&merged, &truth, known);
            self.own_ball
                .point(brain.ball(now).map(|b| b.pos), world.ball.pos);
            self.merged_ball
                .point(view.ball.map(|b| b.pos), world.ball.pos);
        }
    }

    pub fn summary(&self) -> WorldmodelSummary {
        WorldmodelSummary {
            own_obstacles: self.own_obstacles.summary(),
            merged_obstacles: self.merged_obstacles.summary(),
            own_paired: self.own_paired.summary(),
            merged_paired: self.merged_paired.summary(),
            own_ball: self.own_ball.summary(),
            merged_ball: self.merged_ball.summary(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_recall_and_false_tracks_are_counted_apart() {
        let mut e = ErrorSum::default();
        let c = |x: f64, y: f64| Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.25,
        };
        // Two truths; one estimate 0.1 m off, one 3 m from everything.
        e.obstacles(
            &[c(0.1, 0.0), c(0.0, 5.0)],
            &[Vec2::new(0.0, 0.0), Vec2::new(0.0, 2.0)],
            |_| true,
        );
        let s = e.summary();
        assert!((s.rms_m - 0.1).abs() < 1e-12);
        assert_eq!(s.recall, 0.5);
        assert_eq!(e.false_tracks, 1);
        let mut b = ErrorSum::default();
        b.point(Some(Vec2::new(0.3, 0.4)), Vec2::ZERO);
        b.point(None, Vec2::ZERO);
        assert!((b.summary().rms_m - 0.5).abs() < 1e-12);
        assert_eq!(b.summary().recall, 0.5);
    }
}
