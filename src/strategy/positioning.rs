//! Positioning by mu-fields (report §2.3, Fig. 2.6) for every robot without the ball: a field
//! per role, valued over the floor, and its best spot found coarse to fine (0.5 m, then 0.1 m,
//! then 0.05 m around the best), not on one fine grid: 169 + 121 + 25 values a plan instead of
//! 14 400 for a 6 × 6 m box at 5 cm.
//!
//! - attacker assist: near the anchor ahead of the ball, a free line to the ball and to the
//!   goal, away from opponents and teammates;
//! - defender main: on the line from the ball to our goal, near its anchor;
//! - defender assist: goal side of the most dangerous free opponent (nearest our goal, not the
//!   one at the ball), else its anchor.

use super::formation::LINE_MARGIN_M;
use super::{TeamFrame, TeamRole};
use crate::field::Field;
use crate::geom::{segment_distance, Circle, Vec2};
use crate::lanes::lane_clearance;
use crate::mu::{MuField, MuGrid, Shape};

const COARSE_HALF_M: f64 = 3.0;
const COARSE_STEP_M: f64 = 0.5;
const FINE_STEP_M: f64 = 0.1;
const FINEST_STEP_M: f64 = 0.05;
/// A spot nearer the ball than this (the other team's restart) is forbidden.
const FORBIDDEN: f64 = -10.0;

/// Everything a role's mu-field is made from, field frame.
#[derive(Debug, Clone)]
pub struct PositionField<'a> {
    pub role: TeamRole,
    pub frame: TeamFrame,
    pub field: Field,
    pub ball: Vec2,
    pub anchor: Vec2,
    pub opponents: &'a [Circle],
    pub mates: &'a [Vec2],
    pub ball_radius_m: f64,
    /// Keep this far from the ball (their restart), or 0.
    pub keep_off_ball_m: f64,
}

impl PositionField<'_> {
    fn their_goal(&self) -> Vec2 {
        self.frame
            .to_field(Vec2::new(0.0, self.field.half_length()))
    }

    fn own_goal(&self) -> Vec2 {
        self.frame
            .to_field(Vec2::new(0.0, -self.field.half_length()))
    }

    /// The report-style primitives of this role's field (Gaussians on the anchor, the
    /// opponents, the teammates).
    fn static_terms(&self) -> MuField {
        let mut f = MuField::default();
        let (anchor_w, anchor_s) = match self.role {
            TeamRole::AttackerAssist => (1.0, 2.0),
            TeamRole::DefenderMain => (1.0, 1.2),
            _ => (0.6, 1.5),
        };
        f.add(
            0,
            anchor_w,
            Shape::Gauss {
                centre: self.anchor,
                sigma_m: anchor_s,
            },
        );
        let opp_w = if self.role == TeamRole::AttackerAssist {
            -0.7
        } else {
            -0.25
        };
        for o in self.opponents {
            f.add(
                1,
                opp_w,
                Shape::Gauss {
                    centre: o.centre,
                    sigma_m: 0.8,
                },
            );
        }
        for m in self.mates {
            f.add(
                2,
                -0.5,
                Shape::Gauss {
                    centre: *m,
                    sigma_m: 1.2,
                },
            );
        }
        if self.role == TeamRole::DefenderAssist {
            if let Some(mark) = self.mark_spot() {
                f.add(
                    3,
                    1.0,
                    Shape::Gauss {
                        centre: mark,
                        sigma_m: 0.6,
                    },
                );
            }
        }
        f
    }

    /// Goal side of the most dangerous opponent not at the ball.
    fn mark_spot(&self) -> Option<Vec2> {
        let goal = self.own_goal();
        let o = self
            .opponents
            .iter()
            .filter(|o| o.centre.distance(self.ball) > 1.5)
            .min_by(|a, b| a.centre.distance(goal).total_cmp(&b.centre.distance(goal)))?;
        Some(o.centre + (goal - o.centre).normalized()? * 1.0)
    }

    /// The terms that are not primitives: lanes and the ball–goal line.
    fn value_with(&self, f: &MuField, p: Vec2) -> f64 {
        let hw = self.field.half_width() - LINE_MARGIN_M;
        let hl = self.field.half_length() - LINE_MARGIN_M;
        if p.x.abs() > hw || p.y.abs() > hl {
            return FORBIDDEN;
        }
        if self.keep_off_ball_m > 0.0 && p.distance(self.ball) < self.keep_off_ball_m {
            return FORBIDDEN;
        }
        let mut v = f.value(p);
        match self.role {
            TeamRole::AttackerAssist => {
                let to_ball = lane_clearance(self.ball, p, self.opponents, self.ball_radius_m);
                v += 0.5 * (to_ball / 0.5).clamp(-1.0, 1.0);
                let to_goal =
                    lane_clearance(p, self.their_goal(), self.opponents, self.ball_radius_m);
                v += 0.3 * (to_goal / 0.5).clamp(-1.0, 1.0);
                let d = p.distance(self.ball);
                if !(2.0..=8.0).contains(&d) {
                    v -= 0.5;
                }
            }
            TeamRole::DefenderMain => {
                let s = segment_distance(p, self.ball, self.own_goal());
                v += 0.6 * (-(s * s) / (2.0 * 0.4 * 0.4)).exp();
            }
            _ => {}
        }
        v
    }

    pub fn value(&self, p: Vec2) -> f64 {
        self.value_with(&self.static_terms(), p)
    }
}

/// The best spot of a role's field, and the coarse grid it was found on (for a heat map).
#[derive(Debug, Clone)]
pub struct PositionPlan {
    pub target: Vec2,
    pub value: f64,
    pub coarse: MuGrid,
}

pub fn position_target(pf: &PositionField) -> PositionPlan {
    let f = pf.static_terms();
    let min = pf.anchor - Vec2::new(COARSE_HALF_M, COARSE_HALF_M);
    let n = (2.0 * COARSE_HALF_M / COARSE_STEP_M).round() as usize + 1;
    let mut values = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            values.push(pf.value_with(
                &f,
                min + Vec2::new(i as f64 * COARSE_STEP_M, j as f64 * COARSE_STEP_M),
            ));
        }
    }
    let coarse = MuGrid {
        min,
        step_m: COARSE_STEP_M,
        nx: n,
        ny: n,
        values,
    };
    let (mut best, mut best_v) = (pf.anchor, f64::NEG_INFINITY);
    for (k, v) in coarse.values.iter().enumerate() {
        if *v > best_v {
            best_v = *v;
            best = coarse.pos(k % n, k / n);
        }
    }
    for (half, step) in [(COARSE_STEP_M, FINE_STEP_M), (FINE_STEP_M, FINEST_STEP_M)] {
        let centre = best;
        let m = (2.0 * half / step).round() as i32;
        for j in 0..=m {
            for i in 0..=m {
                let p =
                    centre - Vec2::new(half, half) + Vec2::new(i as f64 * step, j as f64 * step);
                let v = pf.value_with(&f, p);
                if v > best_v {
                    best_v = v;
                    best = p;
                }
            }
        }
    }
    PositionPlan {
        target: best,
        value: best_v,
        coarse,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynpush_proto::Team;

    fn base<'a>(role: TeamRole, opp: &'a [Circle], mates: &'a [Vec2]) -> PositionField<'a> {
        PositionField {
            role,
            frame: TeamFrame::of(Team::A),
            field: Field::MSL2014,
            ball: Vec2::new(0.0, 0.0),
            anchor: Vec2::new(2.0, 4.0),
            opponents: opp,
            mates,
            ball_radius_m: 0.11,
            keep_off_ball_m: 0.0,
        }
    }

    #[test]
    fn the_assist_finds_a_free_lane_and_the_coarse_to_fine_search_finds_the_optimum() {
        // An opponent on the line from the ball to the anchor pushes the assist aside.
        let opp = [Circle {
            centre: Vec2::new(1.0, 2.0),
            radius_m: 0.26,
        }];
        let pf = base(TeamRole::AttackerAssist, &opp, &[]);
        let plan = position_target(&pf);
        assert!(
            lane_clearance(pf.ball, plan.target, &opp, 0.11) > 0.0,
            "{:?}",
            plan.target
        );
        // Within a few centimetres of a brute-force 2 cm grid's best.
        let mut brute = f64::NEG_INFINITY;
        for j in 0..=300 {
            for i in 0..=300 {
                let p =
                    pf.anchor - Vec2::new(3.0, 3.0) + Vec2::new(i as f64 * 0.02, j as f64 * 0.02);
                brute = brute.max(pf.value(p));
            }
        }
        assert!(plan.value >= brute - 0.02, "{} vs {brute}", plan.value);
    }

    #[test]
    fn the_defender_stands_on_the_shot_line_and_respects_the_restart_distance() {
        let mut pf = base(TeamRole::DefenderMain, &[], &[]);
        pf.ball = Vec2::new(2.0, -2.0);
        pf.anchor = Vec2::new(1.0, -5.0);
        let plan = position_target(&pf);
        assert!(segment_distance(plan.target, pf.ball, Vec2::new(0.0, -9.0)) < 0.3);
        pf.keep_off_ball_m = 3.5;
        pf.anchor = Vec2::new(2.0, -3.0);
        let plan = position_target(&pf);
        assert!(plan.target.distance(pf.ball) >= 3.5, "{:?}", plan.target);
    }
}
