//! Looking for a ball no one sees: the omnidirectional camera sees about 8 m (`VisionParams::
//! range_m`), less than the field's diagonal, so a robot whose team has lost the ball drives
//! through a few look-out spots that together see the whole floor, nearest first.

use crate::field::Field;
use crate::geom::{Pose2, Vec2};

/// A look-out counts as visited this close.
const REACHED_M: f64 = 0.5;

/// The look-outs still to visit: the centres of the six cells of a 2 × 3 split of the field,
/// from which an 8 m camera covers every point of either MSL field.
#[derive(Debug, Clone, Default)]
pub struct BallSearch {
    visited: u8,
}

impl BallSearch {
    fn spots(field: &Field) -> [Vec2; 6] {
        let (x, y) = (field.half_width() / 2.0, field.half_length() * 2.0 / 3.0);
        [
            Vec2::new(-x, -y),
            Vec2::new(x, -y),
            Vec2::new(-x, 0.0),
            Vec2::new(x, 0.0),
            Vec2::new(-x, y),
            Vec2::new(x, y),
        ]
    }

    /// Where to drive now: the nearest look-out not yet visited (all visited: start over),
    /// keeping the heading (the camera sees all round).
    pub fn goal(&mut self, field: &Field, pose: Pose2) -> Pose2 {
        let spots = Self::spots(field);
        for (i, s) in spots.iter().enumerate() {
            if pose.pos.distance(*s) < REACHED_M {
                self.visited |= 1 << i;
            }
        }
        if self.visited == (1 << spots.len()) - 1 {
            self.visited = 0;
        }
        let next = spots
            .iter()
            .enumerate()
            .filter(|(i, _)| self.visited & (1 << i) == 0)
            .min_by(|a, b| pose.pos.distance(*a.1).total_cmp(&pose.pos.distance(*b.1)))
            .map_or(Vec2::ZERO, |(_, s)| *s);
        Pose2 {
            pos: next,
            heading_rad: pose.heading_rad,
        }
    }

    /// The ball was found: the next search starts afresh.
    pub fn reset(&mut self) {
        self.visited = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_look_outs_see_every_point_of_both_fields_and_are_all_visited() {
        for field in [Field::MSL2014, Field::MSL2023] {
            let spots = BallSearch::spots(&field);
            let (hx, hy) = (field.half_width(), field.half_length());
            for i in 0..=40 {
                for j in 0..=40 {
                    let p = Vec2::new(
                        -hx + 2.0 * hx * i as f64 / 40.0,
                        -hy + 2.0 * hy * j as f64 / 40.0,
                    );
                    let nearest = spots.iter().map(|s| s.distance(p)).fold(f64::MAX, f64::min);
                    assert!(
                        nearest < 7.5,
                        "{}: {p:?} is {nearest} m from a look-out",
                        field.name
                    );
                }
            }
            // Driving to each goal in turn visits all six, then starts over.
            let mut s = BallSearch::default();
            let mut pose = Pose2::new(0.3, 0.2, 0.0);
            let mut seen = Vec::new();
            for _ in 0..6 {
                let g = s.goal(&field, pose);
                assert!(!seen.contains(&g.pos), "{:?} twice", g.pos);
                seen.push(g.pos);
                pose = g;
            }
            s.goal(&field, pose);
            assert_eq!(s.visited, 0, "all visited: starts over");
        }
    }
}
