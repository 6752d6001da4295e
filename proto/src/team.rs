//! What a robot shares with its team (`dynpush/team/{team}/{id}/share`): its estimates, role and
//! push state. Re-broadcast at the worldmodel rate; the push handshake is built on it (report
//! §3.4: state re-broadcast, not events), so a lost frame only delays, never deadlocks.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct TeamShare {
    /// Sender clock when the estimates were valid, µs.
    pub t_us: u64,
    pub pose: [f64; 3],
    pub vel: [f64; 2],
    pub ball: Option<BallShare>,
    pub role: RoleTag,
    pub push: PushShare,
    /// The sender's own obstacle tracks (teammates already taken out), sharpest first, at most
    /// `MAX_SHARED_OBSTACLES`; the team merge fuses them (docs/src/architecture/worldmodel.md).
    pub obstacles: Vec<ObstacleShare>,
}

/// At most this many tracks ride in one share: five opponents and a few more, in one small
/// datagram (a share with five tracks stays under 300 B).
pub const MAX_SHARED_OBSTACLES: usize = 8;

/// One obstacle track, quantised for the wire: millimetres and mm/s (i16 spans ±32 m, beyond
/// any field), σ in mm, radius in cm, all predicted to the share's `t_us`, and how long before
/// that it was last seen (it expires 0.5 s after).
/// 13 bytes where f64s would take 48; a track's σ is centimetres, so nothing is lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ObstacleShare {
    pub pos_mm: [i16; 2],
    pub vel_mmps: [i16; 2],
    pub sigma_mm: u16,
    pub radius_cm: u8,
    /// Milliseconds from the last sighting to the share's `t_us`.
    pub age_ms: u16,
}

fn quantise_i16(v: f64, scale: f64) -> i16 {
    // `as` saturates and maps NaN to 0: a wild estimate cannot wrap around the field.
    (v * scale).round() as i16
}

impl ObstacleShare {
    /// Metres, m/s, seconds in; rounded and saturated to the wire's units.
    pub fn new(pos: [f64; 2], vel: [f64; 2], sigma_m: f64, radius_m: f64, age_s: f64) -> Self {
        ObstacleShare {
            pos_mm: [quantise_i16(pos[0], 1e3), quantise_i16(pos[1], 1e3)],
            vel_mmps: [quantise_i16(vel[0], 1e3), quantise_i16(vel[1], 1e3)],
            // A σ below a millimetre would claim more than the quantisation knows; a NaN σ is
            // no estimate at all, the vaguest the wire can say.
            sigma_mm: if sigma_m.is_nan() {
                u16::MAX
            } else {
                (sigma_m * 1e3).round().clamp(1.0, u16::MAX as f64) as u16
            },
            radius_cm: (radius_m * 1e2).round().clamp(0.0, u8::MAX as f64) as u8,
            age_ms: (age_s * 1e3).round().clamp(0.0, u16::MAX as f64) as u16,
        }
    }

    pub fn pos_m(&self) -> [f64; 2] {
        [self.pos_mm[0] as f64 * 1e-3, self.pos_mm[1] as f64 * 1e-3]
    }

    pub fn vel_mps(&self) -> [f64; 2] {
        [
            self.vel_mmps[0] as f64 * 1e-3,
            self.vel_mmps[1] as f64 * 1e-3,
        ]
    }

    pub fn sigma_m(&self) -> f64 {
        self.sigma_mm as f64 * 1e-3
    }

    pub fn radius_m(&self) -> f64 {
        self.radius_cm as f64 * 1e-2
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BallShare {
    pub pos: [f64; 2],
    pub vel: [f64; 2],
    pub pos_sigma_m: f64,
    pub vel_sigma_mps: f64,
    pub decel_mps2: f64,
    pub held: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RoleTag {
    /// A drill's fixed role outside the team's five (idle, goto, kick, ...).
    Other,
    AttackerMain,
    AttackerAssist,
    Keeper,
    DefenderMain,
    DefenderAssist,
}

/// The push handshake as the report numbers it (§3.1, §3.4), plus the plan the passer shares.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct PushShare {
    /// `PushState` as its number.
    pub state: u8,
    /// Counts attempts, so a partner can tell a new attempt from an old one after an abort.
    pub attempt: u16,
    /// The passer's chosen intercept point (the pusher echoes it). Outside a push (state
    /// `GoToStart`, attempt 0) it is the spot a teammate proposes for one: the assist preparing
    /// its team's restart as a set play.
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct KickShare {
    /// Team clock (synchronised between robots), µs.
    pub t_us: u64,
    pub from: [f64; 2],
    pub vel: [f64; 2],
}

impl TeamShare {
    /// The fullest share a robot sends in a 5-a-side match at `t_us`: its ball, a push plan
    /// with the kick, and `tracks` obstacle tracks (five in a game). The datagram budget
    /// (300 bytes) and the seal's cost are measured on it.
    pub fn fullest(t_us: u64, tracks: usize) -> Self {
        TeamShare {
            t_us,
            pose: [1.0, -2.0, 0.5],
            vel: [0.3, 0.1],
            ball: Some(BallShare {
                pos: [0.5, 1.5],
                vel: [0.0, 2.0],
                pos_sigma_m: 0.05,
                vel_sigma_mps: 0.1,
                decel_mps2: 0.6,
                held: false,
            }),
            role: RoleTag::AttackerMain,
            push: PushShare {
                intercept: Some([2.0, 6.0]),
                arrival_speed_mps: 2.5,
                kick: Some(KickShare {
                    t_us,
                    from: [0.0, 0.0],
                    vel: [1.0, 4.0],
                }),
                ..PushShare::new(5, 1, [0.0, 9.0])
            },
            obstacles: (0..tracks)
                .map(|k| ObstacleShare::new([k as f64 - 2.0, 3.0], [0.4, -0.2], 0.06, 0.25, 0.012))
                .collect(),
        }
    }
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
        if self.obstacles.len() > MAX_SHARED_OBSTACLES {
            return Err(crate::plausible::Implausible {
                kind: "out_of_range",
                field: "share.obstacles",
            });
        }
        for o in &self.obstacles {
            // Integers are finite; what is left to check is the field, the speed, the size.
            let [x, y] = o.pos_m();
            position("share.obstacles.pos", x, y)?;
            let [vx, vy] = o.vel_mps();
            speed("share.obstacles.vel", vx, vy)?;
            within("share.obstacles.radius", o.radius_m(), 0.0, 2.0)?;
        }
        Ok(())
    }
}
