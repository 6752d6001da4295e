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

impl PushShare {
    /// A share in `state` of attempt `attempt`, with no plan and no kick yet; a passer or pusher
    /// fills in what it has (`PushShare { intercept, ..PushShare::new(..) }`).
    pub fn new(state: u8, attempt: u16, push_target: [f64; 2]) -> Self {
        PushShare {
            state,
            attempt,
            intercept: None,
            arrival_speed_mps: 0.0,
            push_target,
            kick: None,
        }
    }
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

impl crate::plausible::Plausible for TeamShare {
    fn check(&self, stamp_us: u64) -> Result<(), crate::plausible::Implausible> {
        use crate::plausible::{finite, position, speed, time, within, MAX_SIGMA, MAX_SPEED_MPS};
        time("share.t_us", self.t_us, stamp_us)?;
        position("share.pose", self.pose[0], self.pose[1])?;
        finite("share.pose.heading", self.pose[2])?;
        speed("share.vel", self.vel[0], self.vel[1])?;
        if let Some(b) = &self.ball {
            position("share.ball.pos", b.pos[0], b.pos[1])?;
            speed("share.ball.vel", b.vel[0], b.vel[1])?;
            within("share.ball.pos_sigma_m", b.pos_sigma_m, 0.0, MAX_SIGMA)?;
            within("share.ball.vel_sigma_mps", b.vel_sigma_mps, 0.0, MAX_SIGMA)?;
            within("share.ball.decel_mps2", b.decel_mps2, 0.0, 10.0)?;
        }
        let p = &self.push;
        if let Some(i) = p.intercept {
            position("share.push.intercept", i[0], i[1])?;
        }
        within(
            "share.push.arrival_speed_mps",
            p.arrival_speed_mps,
            0.0,
            MAX_SPEED_MPS,
        )?;
        position("share.push.push_target", p.push_target[0], p.push_target[1])?;
        if let Some(k) = &p.kick {
            time("share.push.kick.t_us", k.t_us, stamp_us)?;
            position("share.push.kick.from", k.from[0], k.from[1])?;
            speed("share.push.kick.vel", k.vel[0], k.vel[1])?;
        }
        Ok(())
    }
}
