use serde::{Deserialize, Serialize};

/// Bumped on every change of any wire type; receivers reject other versions.
/// 2: shares carry obstacle tracks. 3: the keeper's and the defenders' role tags. 4: the world
/// snapshot says who touched the ball last. 5: a robot's boot record carries its calibration.
pub const PROTOCOL_VERSION: u16 = 5;

/// The two sides of a match. MSL teams are many, but a match has two; the team's real name and
/// multicast group live in the deployment config, not on the wire.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Serialize,
    Deserialize,
    schemars::JsonSchema,
)]
pub enum Team {
    A,
    B,
}

impl Team {
    pub fn as_str(self) -> &'static str {
        match self {
            Team::A => "A",
            Team::B => "B",
        }
    }

    pub fn parse(s: &str) -> Option<Team> {
        match s {
            "A" | "a" => Some(Team::A),
            "B" | "b" => Some(Team::B),
            _ => None,
        }
    }

    /// 0 for A, 1 for B: the team's slot in per-team arrays (scores, figures, hardware).
    pub fn index(self) -> usize {
        usize::from(self == Team::B)
    }

    pub fn other(self) -> Team {
        match self {
            Team::A => Team::B,
            Team::B => Team::A,
        }
    }
}

impl std::str::FromStr for Team {
    type Err = String;

    fn from_str(s: &str) -> Result<Team, String> {
        Team::parse(s).ok_or_else(|| format!("unknown team `{s}` (expected A or B)"))
    }
}

impl std::fmt::Display for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Shirt number of a robot inside its team (MSL uses 1..=10 on the field).
pub type RobotId = u8;

/// What travels on every key: who sent it, in which order, when, and the body.
///
/// `version` is the first field so a receiver can reject a frame of another protocol version
/// before it tries to read the rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Envelope<T> {
    pub version: u16,
    pub team: Team,
    pub robot: RobotId,
    /// Per-sender, per-key counter; gaps are lost frames.
    pub seq: u32,
    /// Sender's clock when the body was made, microseconds.
    pub stamp_us: u64,
    pub body: T,
}

impl<T> Envelope<T> {
    pub fn new(team: Team, robot: RobotId, seq: u32, stamp_us: u64, body: T) -> Self {
        Envelope {
            version: PROTOCOL_VERSION,
            team,
            robot,
            seq,
            stamp_us,
            body,
        }
    }
}
