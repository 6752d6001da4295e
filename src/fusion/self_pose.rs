//! Self pose from odometry between frames and vision to pull it back (a complementary filter).
//! Vision arrives 10–20 ms late, so its correction is computed against the estimate we had at
//! capture time, not the current one.

use std::collections::VecDeque;

use dynpush_proto::sim_to_robot::OdometryFrame;

use crate::clock::{elapsed_s, Micros};
use crate::geom::{wrap_angle, FieldVel, Pose2, RobotVel, Vec2};

/// How much of each vision correction is taken: 0.15 leaves σ_pose ≈ 0.3 × the vision σ.
const POS_GAIN: f64 = 0.15;
const HEADING_GAIN: f64 = 0.15;
const HISTORY_US: Micros = 200_000;

#[derive(Debug, Clone, Default)]
pub struct SelfPoseFilter {
    pose: Pose2,
    vel: FieldVel,
    t_us: Micros,
    initialized: bool,
    history: VecDeque<(Micros, Pose2)>,
    /// Odometry frames older than the newest taken, dropped: their wheel speeds are the past.
    pub out_of_order: u32,
}

impl SelfPoseFilter {
    pub fn is_initialized(&self) -> bool {
        self.initialized
    }

    pub fn on_odometry(&mut self, f: &OdometryFrame) {
        if f.stamp_us < self.t_us {
            self.out_of_order += 1;
            return;
        }
        if self.initialized && f.stamp_us > self.t_us {
            let dt = elapsed_s(f.stamp_us, self.t_us);
            self.pose.pos += self.vel.v_mps * dt;
            self.pose.heading_rad = wrap_angle(self.pose.heading_rad + self.vel.omega_radps * dt);
        }
        self.t_us = self.t_us.max(f.stamp_us);
        self.vel = RobotVel {
            v_mps: Vec2::new(f.vx_mps, f.vy_mps),
            omega_radps: f.omega_radps,
        }
        .to_field(self.pose.heading_rad);
        self.history.push_back((self.t_us, self.pose));
        while self
            .history
            .front()
            .is_some_and(|(t, _)| *t + HISTORY_US < self.t_us)
        {
            self.history.pop_front();
        }
    }

    pub fn on_vision(&mut self, capture_us: Micros, measured: Pose2) {
        if !self.initialized {
            self.pose = measured;
            self.t_us = self.t_us.max(capture_us);
            self.initialized = true;
            return;
        }
        let then = self
            .history
            .iter()
            .rev()
            .find(|(t, _)| *t <= capture_us)
            .map(|(_, p)| *p)
            .unwrap_or(self.pose);
        let dp = measured.pos - then.pos;
        let dh = wrap_angle(measured.heading_rad - then.heading_rad);
        self.pose.pos += dp * POS_GAIN;
        self.pose.heading_rad = wrap_angle(self.pose.heading_rad + dh * HEADING_GAIN);
        for (_, p) in &mut self.history {
            p.pos += dp * POS_GAIN;
            p.heading_rad = wrap_angle(p.heading_rad + dh * HEADING_GAIN);
        }
    }

    /// The pose extrapolated to `now` with the last measured velocity.
    pub fn pose_at(&self, now: Micros) -> Pose2 {
        let dt = elapsed_s(now, self.t_us);
        Pose2 {
            pos: self.pose.pos + self.vel.v_mps * dt,
            heading_rad: wrap_angle(self.pose.heading_rad + self.vel.omega_radps * dt),
        }
    }

    pub fn velocity(&self) -> FieldVel {
        self.vel
    }
}
