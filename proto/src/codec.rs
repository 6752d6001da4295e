use serde::{de::DeserializeOwned, Serialize};

use crate::envelope::{Envelope, Team, PROTOCOL_VERSION};
use crate::plausible::{Implausible, Plausible};
use crate::seal::TeamKey;

/// Largest frame a receiver accepts. A world snapshot of a full match is a few hundred bytes;
/// anything near this is garbage or an attack and is rejected before decoding.
pub const MAX_FRAME_BYTES: usize = 16 * 1024;

fn config() -> impl bincode::config::Config {
    bincode::config::standard()
        .with_little_endian()
        .with_fixed_int_encoding()
        .with_limit::<MAX_FRAME_BYTES>()
}

/// Why a frame was rejected. Each kind is counted separately by the receivers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DecodeError {
    #[error("frame of {len} bytes exceeds the {max}-byte limit")]
    Oversize { len: usize, max: usize },
    #[error("frame of {len} bytes is too short to hold an envelope")]
    Truncated { len: usize },
    #[error("protocol version {got}, this build speaks {PROTOCOL_VERSION}")]
    WrongVersion { got: u16 },
    #[error("frame from team {got}, expected team {expected}")]
    WrongTeam { got: Team, expected: Team },
    #[error("{extra} trailing bytes after the message")]
    TrailingBytes { extra: usize },
    #[error("malformed frame: {0}")]
    Malformed(String),
    #[error("implausible value: {0}")]
    Implausible(Implausible),
    #[error("envelope stamp {stamp_us} µs is {skew_us} µs from the receiver's clock")]
    BadStamp { stamp_us: u64, skew_us: u64 },
    #[error("frame carries no team tag, and this receiver holds the team's key")]
    Untagged,
    #[error("frame sealed with another key (id {}), not this team's", hex(id))]
    OtherKey { id: [u8; 4] },
    #[error("team tag does not match the frame: forged or altered")]
    BadTag,
}

fn hex(id: &[u8]) -> String {
    id.iter().map(|b| format!("{b:02x}")).collect()
}

impl DecodeError {
    /// Stable short name, used as a counter label in status reports.
    pub fn kind(&self) -> &'static str {
        match self {
            DecodeError::Oversize { .. } => "oversize",
            DecodeError::Truncated { .. } => "truncated",
            DecodeError::WrongVersion { .. } => "wrong_version",
            DecodeError::WrongTeam { .. } => "wrong_team",
            DecodeError::TrailingBytes { .. } => "trailing_bytes",
            DecodeError::Malformed(_) => "malformed",
            DecodeError::Implausible(i) => i.kind,
            DecodeError::BadStamp { .. } => "bad_time",
            DecodeError::Untagged => "untagged",
            DecodeError::OtherKey { .. } => "other_key",
            DecodeError::BadTag => "bad_tag",
        }
    }
}

/// What the receiver insists on beyond a well-formed frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct Expect {
    pub team: Option<Team>,
    /// The receiver's clock (team time): the envelope's stamp must lie within
    /// `MAX_STAMP_SKEW_US` of it. `None` for receivers without a shared clock.
    pub now_us: Option<u64>,
    /// The team's key: the frame must be sealed with it (`seal`). `None`: a seal, if any, is
    /// taken off unchecked (observers, and teams that run without a key).
    pub key: Option<TeamKey>,
}

impl Expect {
    /// A frame of `team`, stamped near `now_us`.
    pub fn team_at(team: Team, now_us: u64) -> Self {
        Expect {
            team: Some(team),
            now_us: Some(now_us),
            key: None,
        }
    }

    /// The same, the frame sealed with `key` (when there is one).
    pub fn with_key(self, key: Option<TeamKey>) -> Self {
        Expect { key, ..self }
    }
}

/// Encodes an envelope. Encoding our own types into a growable buffer cannot fail except by
/// exceeding the frame limit, which is a bug in the caller (a message type grew too large).
pub fn encode<T: Serialize>(env: &Envelope<T>) -> Vec<u8> {
    bincode::serde::encode_to_vec(env, config())
        .expect("dynpush message exceeds MAX_FRAME_BYTES: a wire type grew too large")
}

/// Strict decode: seal, size, version, full consumption, team, stamp and the body's
/// plausibility are all checked; nothing panics.
pub fn decode<T: DeserializeOwned + Plausible>(
    bytes: &[u8],
    expect: Expect,
) -> Result<Envelope<T>, DecodeError> {
    if bytes.len() > MAX_FRAME_BYTES {
        return Err(DecodeError::Oversize {
            len: bytes.len(),
            max: MAX_FRAME_BYTES,
        });
    }
    let bytes = crate::seal::unseal(bytes, expect.key.as_ref())?;
    // The version is the first field, a fixed-width little-endian u16.
    let [lo, hi, ..] = *bytes else {
        return Err(DecodeError::Truncated { len: bytes.len() });
    };
    let got = u16::from_le_bytes([lo, hi]);
    if got != PROTOCOL_VERSION {
        return Err(DecodeError::WrongVersion { got });
    }
    let (env, used): (Envelope<T>, usize) = bincode::serde::decode_from_slice(bytes, config())
        .map_err(|e| DecodeError::Malformed(e.to_string()))?;
    if used != bytes.len() {
        return Err(DecodeError::TrailingBytes {
            extra: bytes.len() - used,
        });
    }
    if let Some(expected) = expect.team {
        if env.team != expected {
            return Err(DecodeError::WrongTeam {
                got: env.team,
                expected,
            });
        }
    }
    if let Some(now) = expect.now_us {
        let skew_us = env.stamp_us.abs_diff(now);
        if skew_us > crate::plausible::MAX_STAMP_SKEW_US {
            return Err(DecodeError::BadStamp {
                stamp_us: env.stamp_us,
                skew_us,
            });
        }
    }
    env.body
        .check(env.stamp_us)
        .map_err(DecodeError::Implausible)?;
    Ok(env)
}
