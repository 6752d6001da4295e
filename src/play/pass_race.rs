//! Who reaches a depth pass first: the pusher at its spot, or an opponent somewhere on the
//! ball's way there. In games the depth pass was touched first by an opponent in 40 of 66 (the
//! defender marking the assist stands between its waiting pose and the goal, which is where the
//! intercept is; README, *Five against five*, step 10): a lane clear of the opponents *standing
//! now* says nothing about one that starts moving as the ball rolls. A spot is worth a pass
//! only when every opponent, starting when it sees the ball roll and running straight at full
//! acceleration up to its top speed (it need not stop where it meets the ball), reaches the
//! ball's path later than the ball at every point of it.

use crate::config::BrainConfig;
use crate::geom::{Circle, Vec2};
use crate::push::arrival::{arrival_time, start_speed_for};

/// How late an opponent starts for the pass after the kick. Seeing the ball roll is 0.2 s (the
/// camera's 10–20 ms, the ball filter's first velocity); the rest is the other team handing its
/// ball player's role to the robot that can reach the ball now (ours hands it over only to one
/// 0.5 s sooner, and the claimer keeps it until it hears the new claim or is 1 s later:
/// `role_assignment`). Measured over 20 games against `nopush` (README, step 13): starting
/// 0.6 s late let 2 pushes be tried, 0.8 s 5, 1.0 s 10, which is kept.
const REACTION_S: f64 = 1.0;

/// Points of the ball's path checked, this far apart (a robot's reach changes little over it).
const PATH_STEP_M: f64 = 0.25;
/// The first half metre of the pass is the passer's own: an opponent there blocks the lane, which
/// the lane check sees.
const PATH_START_M: f64 = 0.5;

/// The pass as the plans kick it and the opponents as fast as our own robots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassRace {
    /// The depth pass arrives at its spot this fast (the plan's arrival speed).
    pub arrival_mps: f64,
    pub decel_mps2: f64,
    pub opponent_v_max_mps: f64,
    pub opponent_a_max_mps2: f64,
    /// How late an opponent starts running for the pass after the kick.
    pub reaction_s: f64,
}

impl PassRace {
    /// A game's depth pass as `cfg`'s plans kick it, against opponents built like this robot.
    pub fn of(cfg: &BrainConfig) -> Self {
        PassRace {
            arrival_mps: cfg.play.dynpush_arrival_mps,
            decel_mps2: cfg.ball_filter.a_prior_mps2,
            opponent_v_max_mps: cfg.robot.v_max_mps,
            opponent_a_max_mps2: cfg.robot.a_max_mps2,
            reaction_s: REACTION_S,
        }
    }

    /// True when some opponent gets to the ball's path from `from` to `to` no later than the
    /// ball at some point of it.
    pub fn opponent_first<'o>(
        &self,
        from: Vec2,
        to: Vec2,
        opponents: impl Iterator<Item = &'o Circle> + Clone,
        ball_radius_m: f64,
    ) -> bool {
        let len = from.distance(to);
        let Some(dir) = (to - from).normalized() else {
            return false;
        };
        let v0 = start_speed_for(self.arrival_mps, self.decel_mps2, len);
        let steps = ((len - PATH_START_M) / PATH_STEP_M).ceil().max(0.0) as usize;
        (0..=steps).any(|k| {
            let s = (PATH_START_M + k as f64 * PATH_STEP_M).min(len);
            let Some(t_ball) = arrival_time(v0, self.decel_mps2, s) else {
                return false;
            };
            let p = from + dir * s;
            opponents.clone().any(|o| {
                let gap = (o.centre.distance(p) - o.radius_m - ball_radius_m).max(0.0);
                self.reaction_s + self.run_time(gap) <= t_ball
            })
        })
    }

    /// From rest, `gap_m` at full acceleration then top speed.
    fn run_time(&self, gap_m: f64) -> f64 {
        let (v, a) = (self.opponent_v_max_mps, self.opponent_a_max_mps2);
        let accel_m = v * v / (2.0 * a);
        if gap_m <= accel_m {
            (2.0 * gap_m / a).sqrt()
        } else {
            v / a + (gap_m - accel_m) / v
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RACE: PassRace = PassRace {
        arrival_mps: 2.5,
        decel_mps2: 0.6,
        opponent_v_max_mps: 2.5,
        opponent_a_max_mps2: 3.0,
        reaction_s: 0.2,
    };

    fn robot(x: f64, y: f64) -> Circle {
        Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.26,
        }
    }

    #[test]
    fn a_marker_beside_the_spot_gets_there_first_one_far_off_does_not() {
        let (from, to) = (Vec2::new(0.0, 0.0), Vec2::new(0.0, 7.0));
        // 1 m beside the spot: the ball takes ≈ 2.2 s over 7 m, the marker ≈ 0.8 s for 0.6 m.
        let first = |o: &[Circle]| RACE.opponent_first(from, to, o.iter(), 0.11);
        assert!(first(&[robot(1.0, 7.0)]));
        // 5 m off the path: no point of it is within its reach in time.
        assert!(!first(&[robot(5.0, 4.0)]));
        // Behind the passer it is out of the race even when near.
        assert!(!first(&[robot(0.0, -1.5)]));
        assert!(!first(&[]));
    }

    #[test]
    fn a_faster_or_quicker_opponent_takes_more_passes() {
        let (from, to) = (Vec2::new(0.0, 0.0), Vec2::new(0.0, 7.0));
        // 4 m beside the path's last third: ≈ 0.1 s behind the ball at its nearest points.
        let o = [robot(4.0, 5.0)];
        assert!(!RACE.opponent_first(from, to, o.iter(), 0.11));
        let fast = PassRace {
            opponent_v_max_mps: 4.0,
            ..RACE
        };
        let quick = PassRace {
            reaction_s: -0.8,
            ..RACE
        };
        assert!(fast.opponent_first(from, to, o.iter(), 0.11));
        assert!(quick.opponent_first(from, to, o.iter(), 0.11));
        // The game's opponents start 1 s late: a marker 1 m beside a 7 m pass's spot still
        // gets there first, one 4 m off does not.
        let game = PassRace {
            reaction_s: REACTION_S,
            ..RACE
        };
        assert!(game.opponent_first(from, to, [robot(1.0, 7.0)].iter(), 0.11));
        assert!(!game.opponent_first(from, to, o.iter(), 0.11));
    }
}
