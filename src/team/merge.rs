//! The team merge: teammates' latest shares, and inverse-covariance fusion of ball estimates
//! from several robots (obstacles: `obstacle_merge`). Each estimate is first
//! predicted to the common time with the constant-deceleration model of the ball filter (the
//! ball slows along its velocity and stops); its position variance grows by the velocity
//! variance over the gap. Covariances are isotropic here because the shares carry one σ each.

use std::collections::BTreeMap;

use dynpush_proto::team::{RoleTag, TeamShare};
use dynpush_proto::RobotId;
use serde::Serialize;

use super::obstacle_merge::{merge_obstacles, MergedObstacle, TrackReport};
use crate::clock::{elapsed_s, Micros};
use crate::fusion::BallEstimate;
use crate::geom::Vec2;

/// docs/src/architecture/worldmodel.md: ball 2 s, teammate 2 s.
pub const BALL_EXPIRE_US: Micros = 2_000_000;
pub const MATE_EXPIRE_US: Micros = 2_000_000;

/// The estimate at `now` under constant deceleration along the velocity.
pub fn predict_ball(b: &BallEstimate, now: Micros) -> BallEstimate {
    let dt = elapsed_s(now, b.t_us);
    let speed = b.vel.norm();
    let (pos, vel) = if speed < 1e-9 || b.decel_mps2 <= 0.0 {
        (b.pos + b.vel * dt, b.vel)
    } else {
        let t_stop = speed / b.decel_mps2;
        let t = dt.min(t_stop);
        let dir = b.vel * (1.0 / speed);
        let s = speed * t - 0.5 * b.decel_mps2 * t * t;
        (b.pos + dir * s, dir * (speed - b.decel_mps2 * t))
    };
    BallEstimate {
        pos,
        vel,
        decel_mps2: b.decel_mps2,
        pos_sigma_m: (b.pos_sigma_m.powi(2) + (b.vel_sigma_mps * dt).powi(2)).sqrt(),
        vel_sigma_mps: b.vel_sigma_mps,
        t_us: now.max(b.t_us),
    }
}

/// Fuses estimates taken at any times into one at `now`; `None` when there is none.
pub fn fuse_balls(estimates: &[BallEstimate], now: Micros) -> Option<BallEstimate> {
    let predicted: Vec<BallEstimate> = estimates.iter().map(|b| predict_ball(b, now)).collect();
    if predicted.is_empty() {
        return None;
    }
    let (mut wp, mut wv) = (0.0, 0.0);
    let (mut pos, mut vel) = (Vec2::default(), Vec2::default());
    let mut decel = 0.0;
    for b in &predicted {
        let ip = 1.0 / b.pos_sigma_m.max(1e-4).powi(2);
        let iv = 1.0 / b.vel_sigma_mps.max(1e-4).powi(2);
        pos += b.pos * ip;
        vel += b.vel * iv;
        decel += b.decel_mps2 * iv;
        wp += ip;
        wv += iv;
    }
    Some(BallEstimate {
        pos: pos * (1.0 / wp),
        vel: vel * (1.0 / wv),
        decel_mps2: decel / wv,
        pos_sigma_m: (1.0 / wp).sqrt(),
        vel_sigma_mps: (1.0 / wv).sqrt(),
        t_us: now,
    })
}

/// A share's ball as an estimate at the sender's stamp.
fn shared_ball(s: &TeamShare) -> Option<BallEstimate> {
    s.ball.as_ref().map(|b| BallEstimate {
        pos: Vec2::new(b.pos[0], b.pos[1]),
        vel: Vec2::new(b.vel[0], b.vel[1]),
        decel_mps2: b.decel_mps2,
        pos_sigma_m: b.pos_sigma_m,
        vel_sigma_mps: b.vel_sigma_mps,
        t_us: s.t_us,
    })
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct MateView {
    pub id: RobotId,
    pub role: RoleTag,
    pub pose: [f64; 3],
    pub vel: [f64; 2],
    pub push_state: u8,
    pub age_ms: f64,
}

/// What the team knows now.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TeamWorldView {
    pub ball: Option<BallEstimate>,
    /// How many robots' estimates went into `ball`.
    pub ball_sources: usize,
    pub mates: Vec<MateView>,
    /// Everyone's obstacle tracks merged, teammates and the robot itself taken out.
    pub obstacles: Vec<MergedObstacle>,
}

/// What the robot asking knows itself (nothing, for the base station).
#[derive(Debug, Clone, Default)]
pub struct OwnPicture {
    pub ball: Option<BallEstimate>,
    /// Where the robot is: its own body is no obstacle to it.
    pub pos: Option<Vec2>,
    pub tracks: Vec<TrackReport>,
}

#[derive(Debug, Clone, Default)]
pub struct TeamWorld {
    /// Latest share per teammate, by sender stamp, and when it arrived (receiver clock).
    mates: BTreeMap<RobotId, (TeamShare, Micros)>,
}

impl TeamWorld {
    /// Keeps the newest share by the sender's stamp (late frames can overtake); false when
    /// `share` is older than the one held and was not taken.
    pub fn hear(&mut self, id: RobotId, share: &TeamShare, now: Micros) -> bool {
        match self.mates.get(&id) {
            Some((old, _)) if old.t_us > share.t_us => false,
            _ => {
                self.mates.insert(id, (share.clone(), now));
                true
            }
        }
    }

    /// A teammate left (its presence token went, or it fell silent): its last share, if any.
    pub fn forget(&mut self, id: RobotId) -> Option<TeamShare> {
        self.mates.remove(&id).map(|(s, _)| s)
    }

    /// Teammates heard within `MATE_EXPIRE_US`: id, latest share, when it arrived (receiver clock).
    pub fn fresh_mates(&self, now: Micros) -> impl Iterator<Item = (RobotId, &TeamShare, Micros)> {
        self.mates
            .iter()
            .filter(move |(_, (_, heard))| now.saturating_sub(*heard) <= MATE_EXPIRE_US)
            .map(|(id, (s, heard))| (*id, s, *heard))
    }

    /// Where each fresh teammate is now: its shared position moved on by its shared velocity
    /// since it was valid (sender's stamp, team clock).
    pub fn mate_positions(&self, now: Micros) -> impl Iterator<Item = Vec2> + '_ {
        self.fresh_mates(now).map(move |(_, s, _)| {
            let dt = elapsed_s(now, s.t_us);
            Vec2::new(s.pose[0] + s.vel[0] * dt, s.pose[1] + s.vel[1] * dt)
        })
    }

    /// The teammates' shared tracks beside `own`, merged; teammates and `own_pos` taken out.
    pub fn obstacles(
        &self,
        own: &[TrackReport],
        own_pos: Option<Vec2>,
        now: Micros,
    ) -> Vec<MergedObstacle> {
        let mut tracks = own.to_vec();
        for (id, s, _) in self.fresh_mates(now) {
            tracks.extend(s.obstacles.iter().map(|o| {
                let [x, y] = o.pos_m();
                let [vx, vy] = o.vel_mps();
                TrackReport {
                    source: id,
                    pos: Vec2::new(x, y),
                    vel: Vec2::new(vx, vy),
                    pos_sigma_m: o.sigma_m(),
                    radius_m: o.radius_m(),
                    t_us: s.t_us,
                    seen_us: s.t_us.saturating_sub(o.age_ms as Micros * 1000),
                }
            }));
        }
        let robots: Vec<Vec2> = self.mate_positions(now).chain(own_pos).collect();
        merge_obstacles(&tracks, &robots, now)
    }

    /// The teammates' shared balls fused at `now` (the robot's own left out).
    pub fn mates_ball(&self, now: Micros) -> Option<BallEstimate> {
        let balls: Vec<BallEstimate> = self
            .fresh_mates(now)
            .filter(|(_, s, _)| now.saturating_sub(s.t_us) <= BALL_EXPIRE_US)
            .filter_map(|(_, s, _)| shared_ball(s))
            .collect();
        fuse_balls(&balls, now)
    }

    pub fn view(&self, own: &OwnPicture, now: Micros) -> TeamWorldView {
        let fresh = |t: Micros, limit: Micros| now.saturating_sub(t) <= limit;
        let mut balls: Vec<BallEstimate> = own
            .ball
            .into_iter()
            .filter(|b| fresh(b.t_us, BALL_EXPIRE_US))
            .collect();
        let mut mates = Vec::new();
        for (id, s, heard) in self.fresh_mates(now) {
            if fresh(s.t_us, BALL_EXPIRE_US) {
                balls.extend(shared_ball(s));
            }
            let dt = elapsed_s(now, s.t_us);
            mates.push(MateView {
                id,
                role: s.role,
                pose: [
                    s.pose[0] + s.vel[0] * dt,
                    s.pose[1] + s.vel[1] * dt,
                    s.pose[2],
                ],
                vel: s.vel,
                push_state: s.push.state,
                age_ms: now.saturating_sub(heard) as f64 * 1e-3,
            });
        }
        TeamWorldView {
            ball_sources: balls.len(),
            ball: fuse_balls(&balls, now),
            mates,
            obstacles: self.obstacles(&own.tracks, own.pos, now),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn est(x: f64, vx: f64, sigma: f64, t_us: Micros) -> BallEstimate {
        BallEstimate {
            pos: Vec2::new(x, 0.0),
            vel: Vec2::new(vx, 0.0),
            decel_mps2: 0.5,
            pos_sigma_m: sigma,
            vel_sigma_mps: 0.1,
            t_us,
        }
    }

    #[test]
    fn prediction_slows_the_ball_and_stops_it() {
        // 2 m/s at 0.5 m/s² stops after 4 s and 4 m.
        let p = predict_ball(&est(0.0, 2.0, 0.05, 0), 1_000_000);
        assert!((p.pos.x - 1.75).abs() < 1e-9);
        assert!((p.vel.x - 1.5).abs() < 1e-9);
        let p = predict_ball(&est(0.0, 2.0, 0.05, 0), 10_000_000);
        assert!((p.pos.x - 4.0).abs() < 1e-9);
        assert!(p.vel.x.abs() < 1e-9);
        assert!(p.pos_sigma_m > 0.05);
    }

    #[test]
    fn inverse_covariance_weights_the_sharper_estimate() {
        // σ 0.1 and 0.2: weights 4:1, fused σ = sqrt(1/(100+25)).
        let f = fuse_balls(&[est(0.0, 0.0, 0.1, 0), est(1.0, 0.0, 0.2, 0)], 0).unwrap();
        assert!((f.pos.x - 0.2).abs() < 1e-9, "{}", f.pos.x);
        assert!((f.pos_sigma_m - (1.0f64 / 125.0).sqrt()).abs() < 1e-12);
        assert!(fuse_balls(&[], 0).is_none());
    }

    #[test]
    fn stale_mates_and_balls_expire() {
        let share = TeamShare {
            t_us: 0,
            pose: [1.0, 2.0, 0.0],
            vel: [0.0, 0.0],
            ball: None,
            role: dynpush_proto::team::RoleTag::Other,
            push: dynpush_proto::team::PushShare::new(0, 0, [0.0, 9.0]),
            obstacles: Vec::new(),
        };
        let mut w = TeamWorld::default();
        w.hear(3, &share, 0);
        let nothing = OwnPicture::default();
        assert_eq!(w.view(&nothing, 1_000_000).mates.len(), 1);
        assert_eq!(w.view(&nothing, MATE_EXPIRE_US + 1).mates.len(), 0);
        let own = OwnPicture {
            ball: Some(est(0.0, 0.0, 0.1, 0)),
            ..OwnPicture::default()
        };
        assert_eq!(w.view(&own, 1_000).ball_sources, 1);
        assert_eq!(w.view(&own, BALL_EXPIRE_US + 1).ball_sources, 0);
    }

    #[test]
    fn a_mates_shared_track_joins_ours_and_the_mate_and_we_are_no_obstacles() {
        use dynpush_proto::team::ObstacleShare;
        let mut share = TeamShare {
            t_us: 100_000,
            pose: [1.0, 2.0, 0.0],
            vel: [0.0, 0.0],
            ball: None,
            role: dynpush_proto::team::RoleTag::Other,
            push: dynpush_proto::team::PushShare::new(0, 0, [0.0, 9.0]),
            obstacles: Vec::new(),
        };
        // The mate sees the opponent at (3, 0) sharply (seen 20 ms before its share), and us.
        share
            .obstacles
            .push(ObstacleShare::new([3.0, 0.0], [0.0, 0.0], 0.03, 0.25, 0.02));
        share
            .obstacles
            .push(ObstacleShare::new([0.0, -1.0], [0.0, 0.0], 0.05, 0.25, 0.0));
        let mut w = TeamWorld::default();
        w.hear(4, &share, 100_000);
        let own = OwnPicture {
            ball: None,
            pos: Some(Vec2::new(0.0, -1.0)),
            // We see the opponent vaguely, 0.2 m off, and the mate itself.
            tracks: vec![
                TrackReport {
                    source: 1,
                    pos: Vec2::new(3.2, 0.0),
                    vel: Vec2::ZERO,
                    pos_sigma_m: 0.15,
                    radius_m: 0.25,
                    t_us: 100_000,
                    seen_us: 100_000,
                },
                TrackReport {
                    source: 1,
                    pos: Vec2::new(1.0, 2.1),
                    vel: Vec2::ZERO,
                    pos_sigma_m: 0.05,
                    radius_m: 0.25,
                    t_us: 100_000,
                    seen_us: 100_000,
                },
            ],
        };
        let v = w.view(&own, 100_000);
        assert_eq!(v.obstacles.len(), 1, "{:?}", v.obstacles);
        let o = &v.obstacles[0];
        assert_eq!(o.sources, 2);
        assert!(o.pos.x > 3.0 && o.pos.x < 3.02, "{:?}", o.pos);
        assert_eq!(o.seen_us, 100_000);
        // The mate's track was last seen 20 ms before its share: it expires 20 ms earlier.
        assert_eq!(w.view(&own, 100_000 + 480_000).obstacles[0].sources, 2);
        assert_eq!(w.view(&own, 100_000 + 481_000).obstacles[0].sources, 1);
        let blind = OwnPicture {
            tracks: Vec::new(),
            ..own.clone()
        };
        assert_eq!(w.view(&blind, 100_000 + 481_000).obstacles.len(), 0);
    }
}
