use serde::{de::DeserializeOwned, Serialize};

use crate::envelope::{Envelope, Team, PROTOCOL_VERSION};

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
        }
    }
}

/// What the receiver insists on beyond a well-formed frame.
#[derive(Debug, Clone, Copy, Default)]
pub struct Expect {
    pub team: Option<Team>,
}

/// Encodes an envelope. Encoding our own types into a growable buffer cannot fail except by
/// exceeding the frame limit, which is a bug in the caller (a message type grew too large).
pub fn encode<T: Serialize>(env: &Envelope<T>) -> Vec<u8> {
    bincode::serde::encode_to_vec(env, config())
        .expect("dynpush message exceeds MAX_FRAME_BYTES: a wire type grew too large")
}

/// Strict decode: size, version, full consumption and team are all checked; nothing panics.
pub fn decode<T: DeserializeOwned>(
    bytes: &[u8],
    expect: Expect,
) -> Result<Envelope<T>, DecodeError> {
    if bytes.len() > MAX_FRAME_BYTES {
        return Err(DecodeError::Oversize {
            len: bytes.len(),
            max: MAX_FRAME_BYTES,
        });
    }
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
    Ok(env)
}
