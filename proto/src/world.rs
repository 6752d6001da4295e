//! Ground truth of the simulated world, for viewers and tests (never fed to a robot brain).

use serde::{Deserialize, Serialize};

use crate::envelope::{RobotId, Team};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WorldSnapshot {
    pub t_us: u64,
    pub ball: BallState,
    pub robots: Vec<RobotState>,
    pub obstacles: Vec<ObstacleState>,
    /// Index into `robots` of the robot whose handler holds the ball (the referee needs it for
    /// the dribbling rule).
    pub ball_holder: Option<u16>,
    /// Index into `robots` of the robot that touched the ball last (kick, contact, handler):
    /// the referee gives the restart against its team when the ball goes out.
    pub last_touch: Option<u16>,
}

/// The referee puts the ball down for a restart (RefBox emulator → sim, `dynpush/sim/place`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BallPlacement {
    pub x_m: f64,
    pub y_m: f64,
}

impl crate::plausible::Plausible for BallPlacement {
    fn check(&self, _stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        crate::plausible::position("place.ball", self.x_m, self.y_m)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BallState {
    pub x_m: f64,
    pub y_m: f64,
    pub vx_mps: f64,
    pub vy_mps: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RobotState {
    pub team: Team,
    pub id: RobotId,
    pub x_m: f64,
    pub y_m: f64,
    pub heading_rad: f64,
    /// Field frame.
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub omega_radps: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ObstacleState {
    pub x_m: f64,
    pub y_m: f64,
    pub radius_m: f64,
}

impl crate::plausible::Plausible for WorldSnapshot {
    fn check(&self, stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        use crate::plausible::{finite, position, speed, time};
        time("world.t_us", self.t_us, stamp_us)?;
        position("world.ball", self.ball.x_m, self.ball.y_m)?;
        speed("world.ball.v", self.ball.vx_mps, self.ball.vy_mps)?;
        for r in &self.robots {
            position("world.robots", r.x_m, r.y_m)?;
            finite("world.robots.heading_rad", r.heading_rad)?;
            speed("world.robots.v", r.vx_mps, r.vy_mps)?;
            finite("world.robots.omega_radps", r.omega_radps)?;
        }
        for o in &self.obstacles {
            position("world.obstacles", o.x_m, o.y_m)?;
            finite("world.obstacles.radius_m", o.radius_m)?;
        }
        if self
            .ball_holder
            .is_some_and(|h| usize::from(h) >= self.robots.len())
        {
            return Err(crate::plausible::bad("no_such_robot", "world.ball_holder"));
        }
        if self
            .last_touch
            .is_some_and(|h| usize::from(h) >= self.robots.len())
        {
            return Err(crate::plausible::bad("no_such_robot", "world.last_touch"));
        }
        Ok(())
    }
}
