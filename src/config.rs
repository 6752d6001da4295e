//! What a robot's brain knows about itself: its hardware's limits and calibrations, and the
//! play's parameters. Below both `play` and `brain`, so the skills and the brain read the same
//! record without importing each other.

use dynpush_proto::{RobotId, Team};

use crate::field::Field;
use crate::fusion::BallFilterParams;
use crate::params::{KickerParams, RobotParams, VisionParams};
use crate::play::PlayParams;

/// What a brain knows about itself: its hardware's limits and calibrations, and the play.
#[derive(Debug, Clone)]
pub struct BrainConfig {
    pub team: Team,
    pub id: RobotId,
    pub field: Field,
    pub robot: RobotParams,
    pub kicker: KickerParams,
    pub ball_radius_m: f64,
    /// The housing's restitution and friction, as calibrated (report §3.2.1: 0.71).
    pub restitution: f64,
    pub friction_mu: f64,
    pub vision_model: VisionParams,
    pub ball_filter: BallFilterParams,
    pub play: PlayParams,
}
