//! Obstacles as tracks: nearest-neighbour association and a constant-velocity Kalman filter per
//! track; a track not seen for 0.5 s expires (docs/src/architecture/worldmodel.md).

use dynpush_proto::sim_to_robot::ObstacleSeen;
use serde::Serialize;

use crate::clock::{elapsed_s, Micros};
use crate::geom::Vec2;

const GATE_M: f64 = 0.6;
pub const EXPIRE_US: Micros = 500_000;
/// White-acceleration spectral density of an opponent, m²/s³: an MSL robot changes its speed
/// by a couple of m/s within a second (≈3 m/s² peak), a static obstacle not at all.
const ACCEL_DENSITY: f64 = 2.0;
/// A new track's velocity σ: it may be driving at any speed an MSL robot drives.
const NEW_VEL_SIGMA_MPS: f64 = 1.5;
/// How fast a shared position grows uncertain on the receiving side, where only its σ at the
/// share's time is known: a robot's velocity σ once tracked for a while (a fraction of a m/s).
pub const DRIFT_SIGMA_MPS: f64 = 0.5;

/// A constant-velocity Kalman filter per obstacle, the same covariance on both axes (the
/// camera's noise is isotropic in the field plane): position and velocity with honest σ, so
/// the team merge can gate and weigh one robot's track against another's.
#[derive(Debug, Clone, Serialize)]
pub struct ObstacleTrack {
    pub pos: Vec2,
    pub vel: Vec2,
    pub radius_m: f64,
    /// Position σ at `last_seen_us` (isotropic).
    pub pos_sigma_m: f64,
    pub last_seen_us: Micros,
    pub hits: u32,
    /// Covariance per axis: position, position–velocity, velocity.
    #[serde(skip)]
    cov: Cov,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Cov {
    pp: f64,
    pv: f64,
    vv: f64,
}

impl Cov {
    /// Moved on `dt` seconds under white acceleration.
    fn predict(self, dt: f64) -> Cov {
        let q = ACCEL_DENSITY;
        Cov {
            pp: self.pp + 2.0 * dt * self.pv + dt * dt * self.vv + q * dt.powi(3) / 3.0,
            pv: self.pv + dt * self.vv + q * dt * dt / 2.0,
            vv: self.vv + q * dt,
        }
    }
}

impl ObstacleTrack {
    fn born(z: Vec2, radius_m: f64, meas_var: f64, t_us: Micros) -> Self {
        ObstacleTrack {
            pos: z,
            vel: Vec2::ZERO,
            radius_m,
            pos_sigma_m: meas_var.sqrt(),
            last_seen_us: t_us,
            hits: 1,
            cov: Cov {
                pp: meas_var,
                pv: 0.0,
                vv: NEW_VEL_SIGMA_MPS * NEW_VEL_SIGMA_MPS,
            },
        }
    }

    fn dt_s(&self, t_us: Micros) -> f64 {
        elapsed_s(t_us, self.last_seen_us)
    }

    fn update(&mut self, t_us: Micros, z: Vec2, radius_m: f64, meas_var: f64) {
        let dt = self.dt_s(t_us);
        let c = self.cov.predict(dt);
        let pred = self.pos + self.vel * dt;
        let s = c.pp + meas_var;
        let (kp, kv) = (c.pp / s, c.pv / s);
        let r = z - pred;
        self.pos = pred + r * kp;
        self.vel += r * kv;
        self.cov = Cov {
            pp: (1.0 - kp) * c.pp,
            pv: (1.0 - kp) * c.pv,
            vv: c.vv - kv * c.pv,
        };
        self.pos_sigma_m = self.cov.pp.sqrt();
        self.radius_m = radius_m;
        self.last_seen_us = t_us;
        self.hits += 1;
    }

    /// The track moved on to `t_us` on its velocity, its σ grown by the filter's model.
    pub fn at(&self, t_us: Micros) -> ObstacleTrack {
        let dt = self.dt_s(t_us);
        let cov = self.cov.predict(dt);
        ObstacleTrack {
            pos: self.pos + self.vel * dt,
            pos_sigma_m: cov.pp.sqrt(),
            ..self.clone()
        }
    }
}

#[derive(Debug, Clone, Default)]
pub struct ObstacleTracker {
    tracks: Vec<ObstacleTrack>,
}

impl ObstacleTracker {
    /// One vision frame's sightings; `sigma_of(z)` is the camera's σ for a sighting at `z`
    /// (it grows with distance).
    pub fn on_frame(
        &mut self,
        t_us: Micros,
        seen: &[ObstacleSeen],
        sigma_of: impl Fn(Vec2) -> f64,
    ) {
        let mut taken = vec![false; self.tracks.len()];
        for s in seen {
            let z = Vec2::new(s.x_m, s.y_m);
            let meas_var = sigma_of(z).powi(2);
            let best = self
                .tracks
                .iter()
                .enumerate()
                .filter(|(i, _)| !taken[*i])
                .map(|(i, tr)| (i, (tr.pos + tr.vel * tr.dt_s(t_us)).distance(z)))
                .filter(|(_, d)| *d < GATE_M)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((i, _)) => {
                    taken[i] = true;
                    self.tracks[i].update(t_us, z, s.radius_m, meas_var);
                }
                None => {
                    // A track born in this frame is not free for another sighting in it.
                    taken.push(true);
                    self.tracks
                        .push(ObstacleTrack::born(z, s.radius_m, meas_var, t_us));
                }
            }
        }
        self.tracks.retain(|tr| tr.last_seen_us + EXPIRE_US >= t_us);
    }

    /// Live tracks predicted to `now` (each keeps its `last_seen_us`, for its age).
    pub fn at(&self, now: Micros) -> Vec<ObstacleTrack> {
        self.tracks
            .iter()
            .filter(|tr| tr.last_seen_us + EXPIRE_US >= now)
            .map(|tr| tr.at(now))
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
                |_| 0.1,
            );
        }
        let now = 99 * 15_000;
        let tr = t.at(now);
        assert_eq!(tr.len(), 1);
        assert!((tr[0].vel.x - 1.0).abs() < 0.05, "{:?}", tr[0].vel);
        // Settled: a hundred sightings of σ 0.1 m leave a few centimetres, growing again
        // while it is not seen.
        assert!(
            tr[0].pos_sigma_m > 0.01 && tr[0].pos_sigma_m < 0.05,
            "{}",
            tr[0].pos_sigma_m
        );
        assert!(t.at(now + 200_000)[0].pos_sigma_m > tr[0].pos_sigma_m);
        assert!(t.at(now + EXPIRE_US + 1).is_empty());
    }
}
