//! Obstacles as tracks: nearest-neighbour association and an α–β filter per track; a track not
//! seen for 0.5 s expires (DESIGN §5).

use dynpush_proto::sim_to_robot::ObstacleSeen;
use serde::Serialize;

use crate::clock::Micros;
use crate::geom::Vec2;

const GATE_M: f64 = 0.6;
const ALPHA: f64 = 0.4;
const BETA: f64 = 0.1;
pub const EXPIRE_US: Micros = 500_000;

#[derive(Debug, Clone, Serialize)]
pub struct ObstacleTrack {
    pub pos: Vec2,
    pub vel: Vec2,
    pub radius_m: f64,
    pub last_seen_us: Micros,
    pub hits: u32,
}

#[derive(Debug, Clone, Default)]
pub struct ObstacleTracker {
    tracks: Vec<ObstacleTrack>,
}

impl ObstacleTracker {
    pub fn on_frame(&mut self, t_us: Micros, seen: &[ObstacleSeen]) {
        let mut taken = vec![false; self.tracks.len()];
        for s in seen {
            let z = Vec2::new(s.x_m, s.y_m);
            let best = self
                .tracks
                .iter()
                .enumerate()
                .filter(|(i, _)| !taken[*i])
                .map(|(i, tr)| {
                    let dt = t_us.saturating_sub(tr.last_seen_us) as f64 * 1e-6;
                    (i, (tr.pos + tr.vel * dt).distance(z))
                })
                .filter(|(_, d)| *d < GATE_M)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((i, _)) => {
                    taken[i] = true;
                    let tr = &mut self.tracks[i];
                    let dt = (t_us.saturating_sub(tr.last_seen_us) as f64 * 1e-6).max(1e-3);
                    let pred = tr.pos + tr.vel * dt;
                    let r = z - pred;
                    tr.pos = pred + r * ALPHA;
                    tr.vel += r * (BETA / dt);
                    tr.radius_m = s.radius_m;
                    tr.last_seen_us = t_us;
                    tr.hits += 1;
                }
                None => {
                    // A track born in this frame is not free for another sighting in it.
                    taken.push(true);
                    self.tracks.push(ObstacleTrack {
                        pos: z,
                        vel: Vec2::ZERO,
                        radius_m: s.radius_m,
                        last_seen_us: t_us,
                        hits: 1,
                    });
                }
            }
        }
        self.tracks.retain(|tr| tr.last_seen_us + EXPIRE_US >= t_us);
    }

    /// Live tracks predicted to `now`.
    pub fn at(&self, now: Micros) -> Vec<ObstacleTrack> {
        self.tracks
            .iter()
            .filter(|tr| tr.last_seen_us + EXPIRE_US >= now)
            .map(|tr| {
                let dt = now.saturating_sub(tr.last_seen_us) as f64 * 1e-6;
                ObstacleTrack {
                    pos: tr.pos + tr.vel * dt,
                    ..tr.clone()
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracks_a_moving_obstacle_and_expires_it() {
        let mut t = ObstacleTracker::default();
        for k in 0..100u64 {
            let x = 1.0 * k as f64 * 0.015;
            t.on_frame(
                k * 15_000,
                &[ObstacleSeen {
                    x_m: x,
                    y_m: 2.0,
                    radius_m: 0.25,
                }],
            );
        }
        let now = 99 * 15_000;
        let tr = t.at(now);
        assert_eq!(tr.len(), 1);
        assert!((tr[0].vel.x - 1.0).abs() < 0.05, "{:?}", tr[0].vel);
        assert!(t.at(now + EXPIRE_US + 1).is_empty());
    }
}
