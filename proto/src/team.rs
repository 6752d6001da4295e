//! What a robot shares with its team (`dynpush/team/{team}/{id}/share`): its estimates, role and
//! push state. Re-broadcast at the worldmodel rate; the push handshake is built on it (report
//! §3.4: state re-broadcast, not events), so a lost frame only delays, never deadlocks.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamShare {
    /// Sender clock when the estimates were valid, µs.
    pub t_us: u64,
    pub pose: [f64; 3],
    pub vel: [f64; 2],
    pub ball: Option<BallShare>,
    pub role: RoleTag,
    pub push: PushShare,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallShare {
    pub pos: [f64; 2],
    pub vel: [f64; 2],
    pub pos_sigma_m: f64,
    pub vel_sigma_mps: f64,
    pub decel_mps2: f64,
    pub held: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RoleTag {
    Other,
    AttackerMain,
    AttackerAssist,
}

/// The push handshake as the report numbers it (§3.1, §3.4), plus the plan the passer shares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushShare {
    /// `PushState` as its number.
    pub state: u8,
    /// Counts attempts, so a partner can tell a new attempt from an old one after an abort.
    pub attempt: u16,
    /// The passer's chosen intercept point.
    pub intercept: Option<[f64; 2]>,
    /// Planned ball speed at the intercept.
    pub arrival_speed_mps: f64,
    /// Where the pushed ball should go.
    pub push_target: [f64; 2],
    /// The kick, once the passer has kicked.
    pub kick: Option<KickShare>,
}

/// What the passer knows of its own kick: when, from where and how fast, as commanded. Every
/// teammate's ball filter takes it as a prior; a robot seeing the ball come at it along its
/// viewing ray cannot measure that speed well itself.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KickShare {
    /// Team clock (synchronised between robots), µs.
    pub t_us: u64,
    pub from: [f64; 2],
    pub vel: [f64; 2],
}
