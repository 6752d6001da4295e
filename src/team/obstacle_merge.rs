//! The team's obstacles (docs/src/architecture/worldmodel.md): every robot's tracks predicted to one time, gated into
//! clusters (one per real obstacle), each cluster fused by inverse covariance. A robot far from
//! an opponent sees it with a σ of decimetres, one close by with centimetres: the fused track
//! leans on the close one, and an opponent hidden from one robot is still known through another.

use dynpush_proto::RobotId;
use serde::Serialize;

use crate::clock::{elapsed_s, Micros};
use crate::fusion::{DRIFT_SIGMA_MPS, OBSTACLE_EXPIRE_US as EXPIRE_US};
use crate::geom::{Circle, Vec2};

/// Tracks whose centres are closer than this share of their radii's sum are one body whatever
/// their σ say: two bodies touching stand a radius sum apart, and the camera's noise is
/// centimetres.
const SAME_BODY_SHARE: f64 = 0.8;
/// The gate: the squared distance over the summed variances, χ² with 2 degrees of freedom at
/// 99 % (an isotropic 2-D Gaussian).
const GATE_CHI2: f64 = 9.21;
/// A track closer than this to a teammate (or to the robot itself) is that robot (docs/src/architecture/worldmodel.md):
/// vision cannot tell a teammate from an opponent, the shares can. A robot's diameter plus the
/// shares' age and noise.
pub const MATE_TRACK_GATE_M: f64 = 0.6;

/// A track this close to one of `robots` (teammates, the robot itself) is that robot.
pub fn is_a_robot(pos: Vec2, robots: &[Vec2]) -> bool {
    !robots.iter().all(|r| r.distance(pos) > MATE_TRACK_GATE_M)
}

/// One robot's track, as it went into the merge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackReport {
    /// Who tracked it (one robot's tracks never merge with each other: its own tracker already
    /// split them).
    pub source: RobotId,
    pub pos: Vec2,
    pub vel: Vec2,
    pub pos_sigma_m: f64,
    pub radius_m: f64,
    /// When `pos` and `pos_sigma_m` were valid (team clock).
    pub t_us: Micros,
    /// When it was last seen (team clock): it expires 0.5 s after.
    pub seen_us: Micros,
}

/// One obstacle as the team knows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MergedObstacle {
    pub pos: Vec2,
    pub vel: Vec2,
    pub pos_sigma_m: f64,
    pub radius_m: f64,
    /// How many robots' tracks went into it.
    pub sources: usize,
    /// The latest sighting among them (team clock).
    pub seen_us: Micros,
}

impl MergedObstacle {
    /// The body to keep clear of.
    pub fn circle(&self) -> Circle {
        Circle {
            centre: self.pos,
            radius_m: self.radius_m,
        }
    }
}

impl TrackReport {
    /// Predicted to `now` on its velocity, its σ grown by the drift since it was valid.
    fn at(&self, now: Micros) -> TrackReport {
        let dt = elapsed_s(now, self.t_us);
        TrackReport {
            pos: self.pos + self.vel * dt,
            pos_sigma_m: self.pos_sigma_m.hypot(DRIFT_SIGMA_MPS * dt),
            t_us: now.max(self.t_us),
            ..*self
        }
    }
}

struct Cluster {
    /// Inverse-variance sums.
    w: f64,
    wpos: Vec2,
    wvel: Vec2,
    radius_m: f64,
    seen_us: Micros,
    sources: Vec<RobotId>,
}

impl Cluster {
    fn pos(&self) -> Vec2 {
        self.wpos * (1.0 / self.w)
    }

    fn var(&self) -> f64 {
        1.0 / self.w
    }

    fn take(&mut self, t: &TrackReport) {
        let w = 1.0 / t.pos_sigma_m.max(1e-3).powi(2);
        self.w += w;
        self.wpos += t.pos * w;
        self.wvel += t.vel * w;
        self.radius_m = self.radius_m.max(t.radius_m);
        self.seen_us = self.seen_us.max(t.seen_us);
        self.sources.push(t.source);
    }
}

/// The team's obstacles at `now` from everyone's tracks. Tracks last seen more than 0.5 s ago
/// are gone; tracks near a position in `robots` (the teammates and the robot itself) are those
/// robots. Sharpest tracks found clusters first, so a vague far sighting joins a sharp one and
/// never splits it. Two tracks of one robot join only when they must be one body (its tracker
/// split a sighting it should not have). Deterministic: ties keep the input order.
pub fn merge_obstacles(
    tracks: &[TrackReport],
    robots: &[Vec2],
    now: Micros,
) -> Vec<MergedObstacle> {
    let mut live: Vec<TrackReport> = tracks
        .iter()
        .filter(|t| now.saturating_sub(t.seen_us) <= EXPIRE_US)
        .map(|t| t.at(now))
        .filter(|t| !is_a_robot(t.pos, robots))
        .collect();
    live.sort_by(|a, b| a.pos_sigma_m.total_cmp(&b.pos_sigma_m));
    let mut clusters: Vec<Cluster> = Vec::new();
    for t in &live {
        let var_t = t.pos_sigma_m.max(1e-3).powi(2);
        let best = clusters
            .iter_mut()
            .map(|c| {
                let d = c.pos().distance(t.pos);
                let same_body = d <= SAME_BODY_SHARE * (c.radius_m + t.radius_m);
                let gated =
                    !c.sources.contains(&t.source) && d * d / (c.var() + var_t) <= GATE_CHI2;
                (d, same_body || gated, c)
            })
            .filter(|(_, joins, _)| *joins)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match best {
            Some((_, _, c)) => c.take(t),
            None => {
                let mut c = Cluster {
                    w: 0.0,
                    wpos: Vec2::ZERO,
                    wvel: Vec2::ZERO,
                    radius_m: 0.0,
                    seen_us: 0,
                    sources: Vec::new(),
                };
                c.take(t);
                clusters.push(c);
            }
        }
    }
    clusters
        .into_iter()
        .map(|c| MergedObstacle {
            pos: c.pos(),
            vel: c.wvel * (1.0 / c.w),
            pos_sigma_m: c.var().sqrt(),
            radius_m: c.radius_m,
            sources: c.sources.len(),
            seen_us: c.seen_us,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn track(source: RobotId, x: f64, y: f64, sigma: f64, seen_us: Micros) -> TrackReport {
        TrackReport {
            source,
            pos: Vec2::new(x, y),
            vel: Vec2::ZERO,
            pos_sigma_m: sigma,
            radius_m: 0.25,
            t_us: seen_us,
            seen_us,
        }
    }

    #[test]
    fn two_robots_tracks_of_one_obstacle_fuse_by_inverse_variance() {
        // σ 0.05 and 0.10: weights 4:1, so 0.2 of the way to the vaguer one.
        let m = merge_obstacles(
            &[track(1, 0.0, 0.0, 0.05, 0), track(2, 0.1, 0.0, 0.10, 0)],
            &[],
            0,
        );
        assert_eq!(m.len(), 1);
        assert!((m[0].pos.x - 0.02).abs() < 1e-9, "{:?}", m[0].pos);
        assert!((m[0].pos_sigma_m - (1.0f64 / 500.0).sqrt()).abs() < 1e-9);
        assert_eq!(m[0].sources, 2);
    }

    #[test]
    fn obstacles_outside_the_gate_stay_apart_and_one_robot_never_merges_with_itself() {
        // 1 m apart with σ 0.05: far outside the gate.
        let m = merge_obstacles(
            &[track(1, 0.0, 0.0, 0.05, 0), track(2, 1.0, 0.0, 0.05, 0)],
            &[],
            0,
        );
        assert_eq!(m.len(), 2);
        // Both from robot 1 and 0.45 m apart: its tracker sees two bodies (and they could be).
        let m = merge_obstacles(
            &[track(1, 0.0, 0.0, 0.2, 0), track(1, 0.45, 0.0, 0.2, 0)],
            &[],
            0,
        );
        assert_eq!(m.len(), 2);
        // 0.3 m apart cannot be two bodies of radius 0.25: one, whoever tracked them.
        let m = merge_obstacles(
            &[track(1, 0.0, 0.0, 0.02, 0), track(1, 0.3, 0.0, 0.02, 0)],
            &[],
            0,
        );
        assert_eq!(m.len(), 1);
        // A vague far sighting (σ 0.4) 0.6 m off a sharp one joins it, and barely moves it.
        let m = merge_obstacles(
            &[track(2, 0.6, 0.0, 0.4, 0), track(1, 0.0, 0.0, 0.03, 0)],
            &[],
            0,
        );
        assert_eq!(m.len(), 1);
        assert!(m[0].pos.x < 0.01, "{:?}", m[0].pos);
    }

    #[test]
    fn teammates_the_robot_itself_and_stale_tracks_drop_out() {
        let tracks = [
            track(1, 2.0, 2.0, 0.05, 0),
            track(2, 0.0, 0.0, 0.05, 0),
            track(3, 4.0, 0.0, 0.05, 0),
        ];
        let robots = [Vec2::new(2.1, 2.0), Vec2::new(0.0, 0.2)];
        let m = merge_obstacles(&tracks, &robots, 100_000);
        assert_eq!(m.len(), 1);
        assert!((m[0].pos.x - 4.0).abs() < 1e-9);
        assert!(merge_obstacles(&tracks, &[], EXPIRE_US + 1).is_empty());
        // Predicted on its velocity, σ grown by the drift.
        let moving = TrackReport {
            vel: Vec2::new(1.0, 0.0),
            ..track(1, 0.0, 0.0, 0.05, 0)
        };
        let m = merge_obstacles(&[moving], &[], 200_000);
        assert!((m[0].pos.x - 0.2).abs() < 1e-9);
        assert!(m[0].pos_sigma_m > 0.1);
    }
}
