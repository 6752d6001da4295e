//! What a robot asks of its actuators.

use serde::{Deserialize, Serialize};

/// Velocity setpoint in the robot frame (x forward, y left), kicker and ball handler.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RobotCommand {
    pub vx_mps: f64,
    pub vy_mps: f64,
    pub omega_radps: f64,
    /// Kick effort (report eq. 3.8 units, 0..=100); 0 means no kick. The kicker fires once per
    /// charge, so a repeated command does not kick twice.
    pub kick_effort: f64,
    pub handler_on: bool,
}

impl RobotCommand {
    /// Stand still, handler off: what the sim applies when a robot falls silent.
    pub const HALT: RobotCommand = RobotCommand {
        vx_mps: 0.0,
        vy_mps: 0.0,
        omega_radps: 0.0,
        kick_effort: 0.0,
        handler_on: false,
    };
}

impl crate::plausible::Plausible for RobotCommand {
    fn check(&self, _stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        use crate::plausible::{speed, within, MAX_KICK_EFFORT, MAX_OMEGA_RADPS};
        speed("cmd.v", self.vx_mps, self.vy_mps)?;
        within(
            "cmd.omega_radps",
            self.omega_radps,
            -MAX_OMEGA_RADPS,
            MAX_OMEGA_RADPS,
        )?;
        within("cmd.kick_effort", self.kick_effort, 0.0, MAX_KICK_EFFORT)
    }
}
