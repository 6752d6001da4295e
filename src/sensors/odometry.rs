//! Wheel odometry: the robot-frame velocity the encoders measure, with slip noise, plus the
//! ball-handler's "ball is in" sensor.

use dynpush_proto::sim_to_robot::OdometryFrame;

use crate::clock::Micros;
use crate::params::OdometryParams;
use crate::rng::{SimRng, Stream};
use crate::world::World;

#[derive(Debug, Clone)]
pub struct OdometrySensor {
    params: OdometryParams,
    rng: SimRng,
    next_us: f64,
}

impl OdometrySensor {
    pub fn new(params: &OdometryParams, seed: u64, robot: usize) -> Self {
        OdometrySensor {
            params: params.clone(),
            rng: SimRng::new(seed, Stream::Odometry, robot as u64),
            next_us: 0.0,
        }
    }

    pub fn sample(&mut self, w: &World, me: usize) -> Option<(Micros, OdometryFrame)> {
        let now = w.now_us();
        if (now as f64) < self.next_us {
            return None;
        }
        self.next_us += 1e6 / self.params.rate_hz;
        let r = &w.robots[me];
        let v = r.vel.to_robot(r.pose.heading_rad);
        let p = &self.params;
        let (nx, ny, nw) = if p.noise {
            let s =
                |rng: &mut SimRng, x: f64| rng.normal(p.vel_sigma_mps + p.vel_sigma_rel * x.abs());
            (
                s(&mut self.rng, v.v_mps.x),
                s(&mut self.rng, v.v_mps.y),
                self.rng.normal(p.omega_sigma_radps),
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let frame = OdometryFrame {
            stamp_us: now,
            vx_mps: v.v_mps.x + nx,
            vy_mps: v.v_mps.y + ny,
            omega_radps: v.omega_radps + nw,
            ball_held: w.ball.held_by == Some(me),
        };
        Some((now + (p.latency_ms * 1000.0).round() as Micros, frame))
    }
}
