//! The depth-pass mu-field (report §3.5, sub-fields 0–9) and the check after it (§3.5.1).
//!
//! Shapes and weights are this project's reading of Figure 3.7 (the report gives the list, not
//! the numbers); each sub-field is tagged with its number so plots and tests can look at it alone.

use serde::{Deserialize, Serialize};

use crate::field::Field;
use crate::geom::{segment_distance, Circle, Vec2};
use crate::mu::{MuField, MuGrid, Peak, Shape};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DepthPassParams {
    /// Weights of sub-fields 0–9.
    pub weights: [f64; 10],
    /// Half width of the long ellipse between pusher and target (field 0).
    pub lane_half_width_m: f64,
    /// No pass closer than this to the goal line (field 5).
    pub goal_clearance_m: f64,
    /// Depth: nothing behind the middle line plus this (field 7).
    pub depth_m: f64,
    /// No pass nearer the passer than about this (field 9).
    pub min_pass_m: f64,
    /// Grid resolution of the search.
    pub grid_m: f64,
}

impl Default for DepthPassParams {
    fn default() -> Self {
        DepthPassParams {
            weights: [1.0, -0.6, -1.0, -1.0, 0.2, -1.0, -0.7, -1.0, -1.0, -1.2],
            lane_half_width_m: 1.2,
            goal_clearance_m: 2.5,
            depth_m: 1.0,
            min_pass_m: 1.5,
            grid_m: 0.2,
        }
    }
}

/// What the passer knows when it looks for a depth pass.
#[derive(Debug, Clone)]
pub struct DepthPassInput<'a> {
    pub field: &'a Field,
    pub ball: Vec2,
    pub pusher: Vec2,
    pub target: Vec2,
    /// Teammates other than the passer (the pusher included: do not pass *at* it).
    pub teammates: &'a [Vec2],
    pub opponents: &'a [Vec2],
}

fn dir(a: Vec2, b: Vec2) -> Vec2 {
    (b - a).normalized().unwrap_or(Vec2::new(0.0, 1.0))
}

/// The total field: sub-fields 0–9 of Figure 3.7, plus a border term (10) keeping the pass on
/// the field.
pub fn depth_pass_field(inp: &DepthPassInput, p: &DepthPassParams) -> MuField {
    let w = p.weights;
    let mut f = MuField::default();
    let pt = dir(inp.pusher, inp.target);
    let mid_pt = inp.pusher + (inp.target - inp.pusher) * 0.5;
    let half_pt = inp.pusher.distance(inp.target) * 0.5;
    // 0: a long ellipse between the pusher and the target: the pass goes in here.
    f.add(
        0,
        w[0],
        Shape::Ellipse {
            centre: mid_pt,
            major_dir: pt,
            a_m: half_pt + 0.3,
            b_m: p.lane_half_width_m,
            edge_m: 0.4,
        },
    );
    // 1, 2: not at a robot.
    for &m in inp.teammates {
        f.add(
            1,
            w[1],
            Shape::Gauss {
                centre: m,
                sigma_m: 0.5,
            },
        );
    }
    for &o in inp.opponents {
        f.add(
            2,
            w[2],
            Shape::Gauss {
                centre: o,
                sigma_m: 0.7,
            },
        );
        // 3: not in an opponent's shadow as seen from the ball.
        let d = dir(inp.ball, o);
        f.add(
            3,
            w[3],
            Shape::Ellipse {
                centre: o + d * 1.5,
                major_dir: d,
                a_m: 1.5,
                b_m: 0.45,
                edge_m: 0.2,
            },
        );
    }
    // 4: a little blur around field 0.
    f.add(
        4,
        w[4],
        Shape::Ellipse {
            centre: mid_pt,
            major_dir: pt,
            a_m: half_pt + 1.8,
            b_m: p.lane_half_width_m + 1.5,
            edge_m: 1.0,
        },
    );
    // 5: not too close to the goal.
    let attack = Vec2::new(0.0, inp.target.y.signum());
    f.add(
        5,
        w[5],
        Shape::HalfPlane {
            point: inp.target - attack * p.goal_clearance_m,
            normal: attack,
            edge_m: 0.3,
        },
    );
    // 6: a large push angle: not on the line from the ball to the target.
    let bt = dir(inp.ball, inp.target);
    f.add(
        6,
        w[6],
        Shape::Ellipse {
            centre: inp.ball + (inp.target - inp.ball) * 0.5,
            major_dir: bt,
            a_m: inp.ball.distance(inp.target) * 0.5,
            b_m: 0.9,
            edge_m: 0.3,
        },
    );
    // 7: a depth pass: nothing behind the middle line plus a metre.
    f.add(
        7,
        w[7],
        Shape::HalfPlane {
            point: attack * p.depth_m,
            normal: -attack,
            edge_m: 0.3,
        },
    );
    // 8: not behind the pusher.
    f.add(
        8,
        w[8],
        Shape::HalfPlane {
            point: inp.pusher,
            normal: -pt,
            edge_m: 0.3,
        },
    );
    // 9: not right next to the passer.
    f.add(
        9,
        w[9],
        Shape::Gauss {
            centre: inp.ball,
            sigma_m: p.min_pass_m,
        },
    );
    // 10: stay a metre inside the lines.
    let (hx, hy) = (inp.field.half_width() - 1.0, inp.field.half_length() - 1.0);
    for (pt, n) in [
        (Vec2::new(hx, 0.0), Vec2::new(1.0, 0.0)),
        (Vec2::new(-hx, 0.0), Vec2::new(-1.0, 0.0)),
        (Vec2::new(0.0, hy), Vec2::new(0.0, 1.0)),
        (Vec2::new(0.0, -hy), Vec2::new(0.0, -1.0)),
    ] {
        f.add(
            10,
            -2.0,
            Shape::HalfPlane {
                point: pt,
                normal: n,
                edge_m: 0.2,
            },
        );
    }
    f
}

/// The search: the field on a grid over the attacked half, and its `k` best spots (the report
/// keeps five, §2.2.4).
pub fn best_spots(inp: &DepthPassInput, p: &DepthPassParams, k: usize) -> (Vec<Peak>, MuGrid) {
    best_spots_where(inp, p, k, |_| true)
}

/// `best_spots` among the spots `keep` admits.
pub fn best_spots_where(
    inp: &DepthPassInput,
    p: &DepthPassParams,
    k: usize,
    keep: impl Fn(Vec2) -> bool,
) -> (Vec<Peak>, MuGrid) {
    let (f, mut grid) = spot_grid(inp, p);
    grid.fill_rows(&f, grid.ny);
    (grid.top_where(k, SPOT_SEPARATION_M, keep), grid)
}

/// The search's field and its grid over the attacked half, no row evaluated yet.
pub fn spot_grid(inp: &DepthPassInput, p: &DepthPassParams) -> (MuField, MuGrid) {
    let f = depth_pass_field(inp, p);
    let (hx, hy) = (inp.field.half_width(), inp.field.half_length());
    let s = inp.target.y.signum();
    let (y0, y1) = if s >= 0.0 { (0.0, hy) } else { (-hy, 0.0) };
    let grid = MuGrid::empty(Vec2::new(-hx, y0), Vec2::new(hx, y1), p.grid_m);
    (f, grid)
}

/// Separation of the best spots kept (§2.2.4's top five are distinct spots, not one peak's
/// neighbouring cells).
pub const SPOT_SEPARATION_M: f64 = 0.6;

/// The angle the ball turns through at `intercept` on its way from `ball` to `target` (0: it
/// goes straight on).
pub fn deflection_rad(ball: Vec2, intercept: Vec2, target: Vec2) -> f64 {
    let a = (intercept - ball).angle();
    let b = (target - intercept).angle();
    crate::geom::wrap_angle(b - a).abs()
}

/// §3.5.1: no obstacle in the rectangle along the line from `from` to `to`, `half_width_m` each
/// side. Obstacles are (centre, radius).
pub fn lane_clear(from: Vec2, to: Vec2, obstacles: &[Circle], half_width_m: f64) -> bool {
    obstacles
        .iter()
        .all(|o| segment_distance(o.centre, from, to) >= half_width_m + o.radius_m)
}

/// A ball rolling a lane: from `from` to `to`, at `speed_mps` at `from` and slowing at
/// `decel_mps2`, passing `from` `t0_s` from now.
#[derive(Debug, Clone, Copy)]
pub struct RollingLane {
    pub from: Vec2,
    pub to: Vec2,
    pub speed_mps: f64,
    pub decel_mps2: f64,
    pub t0_s: f64,
}

/// Samples a lane every this far: a robot (0.25 m) cannot slip between two.
const LANE_STEP_M: f64 = 0.1;

/// §3.5.1 for opponents that move: every obstacle with a velocity, carried on at it, stays
/// `half_width_m` clear of where the ball is at each moment of the lane. An opponent stepping
/// across a 3 s pass at 0.4 m/s covers 1.2 m, and the static check sees only where it stands.
/// `vels[i]` is obstacle `i`'s; a missing one counts as standing.
pub fn moving_lane_clear(
    lane: &RollingLane,
    obstacles: &[Circle],
    vels: &[Vec2],
    half_width_m: f64,
) -> bool {
    let len = lane.from.distance(lane.to);
    let Some(dir) = (lane.to - lane.from).normalized() else {
        return true;
    };
    let steps = (len / LANE_STEP_M).ceil().max(1.0) as usize;
    obstacles.iter().zip(vels).all(|(o, &v)| {
        (0..=steps).all(|k| {
            let s = len * k as f64 / steps as f64;
            // A ball that stops short of here is no threat further on.
            let Some(t) = crate::push::arrival::arrival_time(lane.speed_mps, lane.decel_mps2, s)
            else {
                return true;
            };
            let at = o.centre + v * (lane.t0_s + t);
            at.distance(lane.from + dir * s) >= half_width_m + o.radius_m
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input<'a>(field: &'a Field, opponents: &'a [Vec2], mates: &'a [Vec2]) -> DepthPassInput<'a> {
        DepthPassInput {
            field,
            ball: Vec2::new(-3.0, 0.5),
            pusher: Vec2::new(2.5, 2.5),
            target: Vec2::new(0.0, 9.0),
            teammates: mates,
            opponents,
        }
    }

    #[test]
    fn the_best_spot_is_a_depth_pass_ahead_of_the_pusher() {
        let f = Field::MSL2014;
        let mates = [Vec2::new(2.5, 2.5)];
        let (top, _) = best_spots(&input(&f, &[], &mates), &DepthPassParams::default(), 5);
        assert_eq!(top.len(), 5);
        let best = top[0].pos;
        // Between the pusher and the goal, in front of the pusher, short of the goal.
        assert!(best.y > 2.5 + 0.5 && best.y < 9.0 - 2.0, "{best:?}");
        assert!(best.distance(Vec2::new(-3.0, 0.5)) > 2.0);
        let along = (best - Vec2::new(2.5, 2.5)).dot(
            (Vec2::new(0.0, 9.0) - Vec2::new(2.5, 2.5))
                .normalized()
                .unwrap(),
        );
        assert!(along > 0.5, "ahead of the pusher: {along}");
    }

    #[test]
    fn an_opponent_pushes_the_spot_away_and_shadows_behind_it() {
        let f = Field::MSL2014;
        let mates = [Vec2::new(2.5, 2.5)];
        let p = DepthPassParams::default();
        let (free, _) = best_spots(&input(&f, &[], &mates), &p, 5);
        let opp = [free[0].pos];
        let inp = input(&f, &opp, &mates);
        let (top, _) = best_spots(&inp, &p, 5);
        assert!(
            top[0].pos.distance(opp[0]) > 0.8,
            "{:?} vs {:?}",
            top[0],
            opp
        );
        let field = depth_pass_field(&inp, &p);
        let behind = opp[0] + (opp[0] - inp.ball).normalized().unwrap() * 1.2;
        assert!(field.sub_value(3, behind) < -0.5);
        assert!(
            field.sub_value(7, Vec2::new(0.0, -2.0)) < -0.9,
            "no pass behind the middle line"
        );
    }

    #[test]
    fn an_opponent_walking_into_the_lane_is_seen_before_it_gets_there() {
        // A 6 m pass up the y axis at 3 m/s, no deceleration: the ball is at y = 3 after 1 s.
        let lane = RollingLane {
            from: Vec2::new(0.0, 0.0),
            to: Vec2::new(0.0, 6.0),
            speed_mps: 3.0,
            decel_mps2: 0.0,
            t0_s: 0.0,
        };
        let o = [Circle {
            centre: Vec2::new(1.0, 3.0),
            radius_m: 0.25,
        }];
        // Standing a metre beside the lane: clear, both ways of looking.
        assert!(lane_clear(lane.from, lane.to, &o, 0.3));
        assert!(moving_lane_clear(&lane, &o, &[Vec2::ZERO], 0.3));
        // Walking at 1 m/s toward the lane, it is on it when the ball is: blocked.
        assert!(!moving_lane_clear(&lane, &o, &[Vec2::new(-1.0, 0.0)], 0.3));
        // Walking away, or arriving only after the ball has gone by: clear.
        assert!(moving_lane_clear(&lane, &o, &[Vec2::new(1.0, 0.0)], 0.3));
        let late = [Circle {
            centre: Vec2::new(1.0, 1.0),
            radius_m: 0.25,
        }];
        assert!(moving_lane_clear(
            &lane,
            &late,
            &[Vec2::new(-0.5, 0.0)],
            0.3
        ));
        // The same walker met by a pass that starts later (the push after it) blocks again.
        let later = RollingLane { t0_s: 1.6, ..lane };
        assert!(!moving_lane_clear(
            &later,
            &late,
            &[Vec2::new(-0.5, 0.0)],
            0.3
        ));
    }

    #[test]
    fn the_check_after_the_field_sees_an_obstacle_in_the_lane() {
        let from = Vec2::new(0.0, 0.0);
        let to = Vec2::new(0.0, 4.0);
        assert!(lane_clear(
            from,
            to,
            &[Circle {
                centre: Vec2::new(1.0, 2.0),
                radius_m: 0.25,
            }],
            0.3
        ));
        assert!(!lane_clear(
            from,
            to,
            &[Circle {
                centre: Vec2::new(0.4, 2.0),
                radius_m: 0.25,
            }],
            0.3
        ));
        // Beyond the ends of the lane it does not count.
        assert!(lane_clear(
            from,
            to,
            &[Circle {
                centre: Vec2::new(0.0, 5.0),
                radius_m: 0.25,
            }],
            0.3
        ));
    }
}
