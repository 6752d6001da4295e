//! The roles a scenario can give a robot.

use crate::geom::{FieldVel, Pose2, Vec2};

#[derive(Debug, Clone, PartialEq, strum::IntoStaticStr, strum::VariantNames)]
#[strum(serialize_all = "snake_case")]
pub enum Role {
    /// Stand still.
    Idle,
    /// Drive to a pose and stay there.
    Goto { target: Pose2 },
    /// Constant velocity in the field frame, for tests.
    Drive { vel: FieldVel },
    /// Get the ball, turn toward `target` and kick it at `speed_mps`.
    Kick { target: Vec2, speed_mps: f64 },
    /// The passer of the dynamic push.
    AttackerMain,
    /// The pusher of the dynamic push.
    AttackerAssist,
    /// A team player: its role (keeper, defenders, attackers) assigned every tick by the team
    /// play (docs/src/architecture/team-play.md).
    Team,
}

impl Role {
    pub fn name(&self) -> &'static str {
        self.into()
    }
}
