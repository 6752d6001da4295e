//! Ground truth of the simulated world, for viewers and tests (never fed to a robot brain).

use serde::{Deserialize, Serialize};

use crate::envelope::{RobotId, Team};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldSnapshot {
    pub t_us: u64,
    pub ball: BallState,
    pub robots: Vec<RobotState>,
    pub obstacles: Vec<ObstacleState>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallState {
    pub x_m: f64,
    pub y_m: f64,
    pub vx_mps: f64,
    pub vy_mps: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObstacleState {
    pub x_m: f64,
    pub y_m: f64,
    pub radius_m: f64,
}
