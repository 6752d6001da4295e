//! Sub-target planner (report §2.2.2.2): when the straight line to the target is blocked, aim
//! for a point beside the first obstacle in the way, on the side that makes the shorter path,
//! then go on from there. Re-run every tick, so the sub-target slides round the obstacle.

pub use crate::geom::Circle;
use crate::geom::{segment_distance, Vec2};

/// How much room to leave beyond touching.
const MARGIN_M: f64 = 0.1;
const MAX_DEPTH: usize = 3;

/// The first obstacle the segment `from`→`to` runs into, for a body of radius `body_m`.
fn first_blocking(from: Vec2, to: Vec2, obstacles: &[Circle], body_m: f64) -> Option<Circle> {
    obstacles
        .iter()
        .filter(|o| {
            let clear = o.radius_m + body_m;
            // An obstacle we are already inside (overlapping start) does not block leaving it.
            from.distance(o.centre) > clear && segment_distance(o.centre, from, to) < clear
        })
        .min_by(|a, b| from.distance(a.centre).total_cmp(&from.distance(b.centre)))
        .copied()
}

fn inside_any(p: Vec2, obstacles: &[Circle], body_m: f64) -> bool {
    obstacles
        .iter()
        .any(|o| p.distance(o.centre) < o.radius_m + body_m)
}

/// Where to drive now to reach `to` without touching any obstacle.
pub fn sub_target(from: Vec2, to: Vec2, obstacles: &[Circle], body_m: f64) -> Vec2 {
    plan(from, to, obstacles, body_m, 0)
}

fn plan(from: Vec2, to: Vec2, obstacles: &[Circle], body_m: f64, depth: usize) -> Vec2 {
    let Some(block) = first_blocking(from, to, obstacles, body_m) else {
        return to;
    };
    if depth >= MAX_DEPTH {
        return to;
    }
    let dir = (to - from).normalized().unwrap_or(Vec2::new(1.0, 0.0));
    let clear = block.radius_m + body_m + MARGIN_M;
    // Beside the obstacle, square to the line of travel, a little further out than touching.
    let candidates = [
        block.centre + dir.perp() * clear * 1.2,
        block.centre - dir.perp() * clear * 1.2,
    ];
    let cost = |c: &Vec2| {
        let blocked = inside_any(*c, obstacles, body_m) as u8 as f64 * 100.0;
        from.distance(*c) + c.distance(to) + blocked
    };
    let best = if cost(&candidates[0]) <= cost(&candidates[1]) {
        candidates[0]
    } else {
        candidates[1]
    };
    // The way to the detour point may itself be blocked by a nearer obstacle.
    plan(from, best, obstacles, body_m, depth + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clear_line_goes_straight() {
        let t = sub_target(Vec2::ZERO, Vec2::new(0.0, 5.0), &[], 0.3);
        assert_eq!(t, Vec2::new(0.0, 5.0));
    }

    #[test]
    fn blocked_line_detours_clear_of_the_obstacle() {
        let obs = [Circle {
            centre: Vec2::new(0.1, 2.5),
            radius_m: 0.25,
        }];
        let t = sub_target(Vec2::ZERO, Vec2::new(0.0, 5.0), &obs, 0.3);
        assert!(t.distance(obs[0].centre) > 0.55);
        // The shorter side: the obstacle is right of the line, so go left.
        assert!(t.x < 0.0, "{t:?}");
        assert!(first_blocking(Vec2::ZERO, t, &obs, 0.3).is_none());
    }
}
