//! Where a kicked ball can go, and how likely a shot or a pass is to work, from the merged
//! picture (report §2.2.2.1: the skill selector weighs each skill's success chance). Below both
//! `play` (the push aims at the open part of the goal) and `strategy` (the ball player's
//! skills), so neither imports the other for it. A lane is open when no obstacle comes within its
//! radius plus the ball's plus a margin that grows with the distance (the kicker's direction
//! error, σ ≈ 1.5°, is about 2.6 cm a metre; the margin covers two σ and a robot's step aside).

use crate::field::{Field, GoalSide};
use crate::geom::{segment_distance, Circle, Vec2};

/// Margin of a lane: fixed part and per metre of length.
const LANE_MARGIN_M: f64 = 0.08;
const LANE_MARGIN_PER_M: f64 = 0.06;
/// Aim points tried across the goal mouth.
const AIM_POINTS: usize = 11;
/// Shots from farther than this do not go in often enough (the keeper has time to move).
pub const SHOT_RANGE_M: f64 = 7.5;
/// A shot whose aimed-at mouth spans a smaller angle than it does from this far straight in front
/// of the goal rates lower in proportion: from beside the goal line the mouth is a sliver a
/// keeper on the line from the ball to the goal centre covers with one step, and its aim points,
/// evenly spread across the mouth, would rate it as open as a shot from the penalty spot (games:
/// a dynpush ball player shot 25 times to the other side's 8 in 10 games, most from beside the
/// goal line near the corners, and scored fewer).
const FULL_MOUTH_FROM_M: f64 = 5.0;

/// Clearance of the lane from `a` to `b`: the smallest gap (m) between the ball's swept path and
/// an obstacle, less the lane's margin. Positive: open.
pub fn lane_clearance(a: Vec2, b: Vec2, obstacles: &[Circle], ball_radius_m: f64) -> f64 {
    let len = a.distance(b);
    let margin = LANE_MARGIN_M + LANE_MARGIN_PER_M * len;
    obstacles
        .iter()
        // An obstacle behind the kicker or past the target is not in the lane.
        .filter(|o| {
            let d = b - a;
            let t = (o.centre - a).dot(d) / d.norm_sq().max(1e-9);
            (-0.05..=1.05).contains(&t)
        })
        .map(|o| segment_distance(o.centre, a, b) - o.radius_m - ball_radius_m - margin)
        .fold(f64::INFINITY, f64::min)
}

/// A shot's best aim point and its chance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShotAim {
    pub aim: Vec2,
    /// Share of the mouth that is open, times the range factor, in [0, 1].
    pub chance: f64,
    /// Share of the mouth (its widest open run) that is open from here, whatever the range.
    pub open_share: f64,
}

/// The middle of the widest open run of aim points across the mouth of the goal at `side`.
pub fn shot_aim(
    field: &Field,
    side: GoalSide,
    from: Vec2,
    obstacles: &[Circle],
    ball_radius_m: f64,
) -> Option<ShotAim> {
    let (a, b) = mouth(field, side, ball_radius_m);
    let clear = clearances(from, &aim_points(a, b), obstacles, ball_radius_m);
    let (start, len) = widest_open_run(&clear)?;
    let mid = (start + start + len - 1) as f64 / 2.0;
    let aim = a + (b - a) * (mid / (AIM_POINTS - 1) as f64);
    Some(rate_aim(from, (a, b), aim, len))
}

/// Like `shot_aim`, but at the open point whose path passes farthest from every obstacle
/// rather than the middle of the widest open run. Against a keeper that moves onto the ball's
/// predicted path as soon as it rolls (`strategy::keeper`), the middle of the run beside it is
/// the point it reaches soonest; the farthest point is the one it reaches last (games: the
/// push's aim and the ball player's shot).
pub fn shot_aim_past_keeper(
    field: &Field,
    side: GoalSide,
    from: Vec2,
    obstacles: &[Circle],
    ball_radius_m: f64,
) -> Option<ShotAim> {
    let (a, b) = mouth(field, side, ball_radius_m);
    let pts = aim_points(a, b);
    let clear = clearances(from, &pts, obstacles, ball_radius_m);
    let (_, len) = widest_open_run(&clear)?;
    let (k, _) = clear
        .iter()
        .enumerate()
        .filter(|(_, c)| **c > 0.0)
        .max_by(|x, y| x.1.total_cmp(y.1))?;
    Some(rate_aim(from, (a, b), pts[k], len))
}

/// The ends of the aimed-at part of the goal mouth: inset from the posts by the post, the ball
/// and 0.1 m, lower x first.
fn mouth(field: &Field, side: GoalSide, ball_radius_m: f64) -> (Vec2, Vec2) {
    let [p0, p1] = field.posts(side);
    let inset = field.post_radius_m + ball_radius_m + 0.1;
    let (a, b) = if p0.x < p1.x { (p0, p1) } else { (p1, p0) };
    (a + Vec2::new(inset, 0.0), b - Vec2::new(inset, 0.0))
}

/// `AIM_POINTS` points evenly from `a` to `b`.
fn aim_points(a: Vec2, b: Vec2) -> Vec<Vec2> {
    (0..AIM_POINTS)
        .map(|k| a + (b - a) * (k as f64 / (AIM_POINTS - 1) as f64))
        .collect()
}

/// Each aim point's lane clearance from `from` (positive: open).
fn clearances(from: Vec2, pts: &[Vec2], obstacles: &[Circle], ball_radius_m: f64) -> Vec<f64> {
    pts.iter()
        .map(|p| lane_clearance(from, *p, obstacles, ball_radius_m))
        .collect()
}

/// The first of the longest runs of open points (clearance > 0), as (start, length); `None`
/// when no point is open.
fn widest_open_run(clear: &[f64]) -> Option<(usize, usize)> {
    let (mut best, mut start) = (None, 0);
    for (k, c) in clear.iter().enumerate() {
        if *c <= 0.0 {
            start = k + 1;
            continue;
        }
        let len = k + 1 - start;
        if best.is_none_or(|(_, l)| len > l) {
            best = Some((start, len));
        }
    }
    best
}

/// A shot at `aim` from `from` whose widest open run holds `best_len` of the aim points across
/// the aimed-at mouth `(a, b)`.
fn rate_aim(from: Vec2, (a, b): (Vec2, Vec2), aim: Vec2, best_len: usize) -> ShotAim {
    let dist = from.distance(aim);
    let range = ((SHOT_RANGE_M - dist) / (SHOT_RANGE_M - 2.0)).clamp(0.0, 1.0);
    let open_share = best_len as f64 / AIM_POINTS as f64;
    let (u, v) = (a - from, b - from);
    let spans = u.cross(v).atan2(u.dot(v)).abs();
    let full = 2.0 * (a.distance(b) / 2.0).atan2(FULL_MOUTH_FROM_M);
    let width = (spans / full).min(1.0);
    ShotAim {
        aim,
        chance: (0.3 + 0.7 * open_share) * range * width,
        open_share,
    }
}

/// A pass to a teammate and its chance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassOption {
    pub to_id: u8,
    pub target: Vec2,
    pub chance: f64,
}

/// The best pass: an open lane, a receiver no opponent stands next to, the length a pass can be
/// controlled over, and a gain toward the attacked goal (`attack_dir`, unit).
pub fn best_pass(
    from: Vec2,
    mates: &[(u8, Vec2)],
    obstacles: &[Circle],
    ball_radius_m: f64,
    attack_dir: Vec2,
) -> Option<PassOption> {
    mates
        .iter()
        .filter_map(|&(id, p)| {
            let len = from.distance(p);
            if !(1.5..=9.0).contains(&len) {
                return None;
            }
            let lane = lane_clearance(from, p, obstacles, ball_radius_m);
            if lane <= 0.0 {
                return None;
            }
            let marked = obstacles
                .iter()
                .map(|o| o.centre.distance(p) - o.radius_m)
                .fold(f64::INFINITY, f64::min);
            let free = ((marked - 0.3) / 1.2).clamp(0.0, 1.0);
            let gain = ((p - from).dot(attack_dir) / 6.0).clamp(-1.0, 1.0);
            let length = 1.0 - ((len - 5.0) / 6.0).clamp(0.0, 0.5);
            let chance = (0.35 + 0.3 * gain + 0.35 * (lane / 0.5).min(1.0)) * free * length;
            (chance > 0.0).then_some(PassOption {
                to_id: id,
                target: p,
                chance: chance.clamp(0.0, 1.0),
            })
        })
        .max_by(|a, b| a.chance.total_cmp(&b.chance).then(b.to_id.cmp(&a.to_id)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(x: f64, y: f64) -> Circle {
        Circle {
            centre: Vec2::new(x, y),
            radius_m: 0.26,
        }
    }

    #[test]
    fn the_shot_goes_past_the_keeper_to_the_open_side() {
        let f = Field::MSL2014;
        let from = Vec2::new(0.0, 4.0);
        let keeper = robot(-0.5, 8.6);
        let aim = shot_aim(&f, GoalSide::PlusY, from, &[keeper], 0.11).unwrap();
        assert!(aim.aim.x > 0.2, "{aim:?}");
        let open = shot_aim(&f, GoalSide::PlusY, from, &[], 0.11).unwrap();
        assert!(open.chance > aim.chance);
        assert!(open.aim.x.abs() < 1e-9);
        // Walled off: no shot at all.
        let wall: Vec<Circle> = (-2..=2).map(|k| robot(k as f64 * 0.45, 7.0)).collect();
        assert!(shot_aim(&f, GoalSide::PlusY, from, &wall, 0.11).is_none());
    }

    #[test]
    fn past_the_keeper_the_shot_goes_where_the_keeper_is_last() {
        let f = Field::MSL2014;
        let from = Vec2::new(0.0, 4.0);
        let keeper = robot(-0.7, 8.6);
        let mid = shot_aim(&f, GoalSide::PlusY, from, &[keeper], 0.11).unwrap();
        let far = shot_aim_past_keeper(&f, GoalSide::PlusY, from, &[keeper], 0.11).unwrap();
        // The same open run beside the keeper; the aim is its far end (the last aim point, by
        // the far post), not its middle.
        assert_eq!(far.open_share, mid.open_share);
        let (_, right) = mouth(&f, GoalSide::PlusY, 0.11);
        assert!((far.aim - right).norm() < 1e-9, "{far:?}");
        let gap = |a: Vec2| lane_clearance(from, a, &[keeper], 0.11);
        assert!(far.aim.x > mid.aim.x + 0.3, "{far:?} {mid:?}");
        assert!(gap(far.aim) > gap(mid.aim) + 0.1, "{far:?} {mid:?}");
        let wall: Vec<Circle> = (-2..=2).map(|k| robot(k as f64 * 0.45, 7.0)).collect();
        assert!(shot_aim_past_keeper(&f, GoalSide::PlusY, from, &wall, 0.11).is_none());
    }

    #[test]
    fn a_shot_from_beside_the_goal_line_rates_below_one_from_in_front() {
        let f = Field::MSL2014;
        let line = f.half_length();
        let front = Vec2::new(0.0, line - 3.0);
        let beside = Vec2::new(3.0, line - 0.4);
        let rate = |from| shot_aim(&f, GoalSide::PlusY, from, &[], 0.11).unwrap();
        let (front, beside) = (rate(front), rate(beside));
        // Both see the whole mouth open and about as far.
        assert_eq!(front.open_share, 1.0);
        assert_eq!(beside.open_share, 1.0);
        assert!(beside.chance < 0.5 * front.chance, "{beside:?} {front:?}");
        // From 5 m in front the mouth spans the full angle: only range counts there.
        let five = rate(Vec2::new(0.0, line - 5.0));
        let range = (SHOT_RANGE_M - 5.0) / (SHOT_RANGE_M - 2.0);
        assert!((five.chance - range).abs() < 0.02, "{five:?}");
    }

    #[test]
    fn the_pass_goes_to_the_open_mate() {
        let from = Vec2::new(0.0, 0.0);
        let mates = [(2, Vec2::new(0.0, 4.0)), (3, Vec2::new(3.0, 3.0))];
        let blocker = robot(0.0, 2.0);
        let p = best_pass(from, &mates, &[blocker], 0.11, Vec2::new(0.0, 1.0)).unwrap();
        assert_eq!(p.to_id, 3);
        let marker = robot(3.3, 3.2);
        assert!(best_pass(from, &mates, &[blocker, marker], 0.11, Vec2::new(0.0, 1.0)).is_none());
    }
}
