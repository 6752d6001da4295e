//! Frames the sim server (or, on a real robot, the camera and wheel encoders) send to a robot.

use serde::{Deserialize, Serialize};

/// One omnivision frame, already in the field frame as the vision pipeline reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct VisionFrame {
    /// When the image was taken (sender clock, µs); the frame arrives 10–20 ms later.
    pub capture_us: u64,
    /// Self-localisation from the field lines; `None` when it failed this frame.
    pub self_pose: Option<PoseMsg>,
    pub ball: Option<BallSeen>,
    pub obstacles: Vec<ObstacleSeen>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PoseMsg {
    pub x_m: f64,
    pub y_m: f64,
    pub heading_rad: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BallSeen {
    pub x_m: f64,
    pub y_m: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ObstacleSeen {
    pub x_m: f64,
    pub y_m: f64,
    pub radius_m: f64,
}

/// Wheel odometry, in the robot frame (x forward, y left), plus the ball-handler sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct OdometryFrame {
    pub stamp_us: u64,
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub omega_radps: f64,
    pub ball_held: bool,
}

impl crate::plausible::Plausible for VisionFrame {
    fn check(&self, stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        use crate::plausible::{finite, position, time, within};
        time("vision.capture_us", self.capture_us, stamp_us)?;
        if let Some(p) = &self.self_pose {
            position("vision.self_pose", p.x_m, p.y_m)?;
            finite("vision.self_pose.heading_rad", p.heading_rad)?;
        }
        if let Some(b) = &self.ball {
            position("vision.ball", b.x_m, b.y_m)?;
        }
        for o in &self.obstacles {
            position("vision.obstacles", o.x_m, o.y_m)?;
            within("vision.obstacles.radius_m", o.radius_m, 0.0, 2.0)?;
        }
        Ok(())
    }
}

impl crate::plausible::Plausible for OdometryFrame {
    fn check(&self, stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        use crate::plausible::{speed, time, within, MAX_OMEGA_RADPS};
        time("odometry.stamp_us", self.stamp_us, stamp_us)?;
        speed("odometry.v", self.vx_mps, self.vy_mps)?;
        within(
            "odometry.omega_radps",
            self.omega_radps,
            -MAX_OMEGA_RADPS,
            MAX_OMEGA_RADPS,
        )
    }
}
