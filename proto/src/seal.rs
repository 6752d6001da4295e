//! Sealed frames: a team's shares and its referee commands carry a tag keyed with the team's
//! secret, so a robot takes them only from key holders.
//!
//! Why: the team's multicast group and its zenoh keys are reachable by anyone on the venue's
//! network. Without a tag, a datagram with a teammate's id, its source address and a newer
//! sequence number is indistinguishable from the teammate. With one, a stranger cannot make a
//! frame the team takes; what is left (replaying a genuine frame) the receivers refuse by its
//! sequence number and stamp.
//!
//! Layout of a sealed frame: `SEAL_MAGIC` (2 bytes) ‖ key id (4) ‖ tag (32) ‖ the plain frame.
//! The magic sits where a plain frame has its protocol version and is no version this protocol
//! will reach, so a sealed frame is never mistaken for a plain one, and a build that knows no
//! seals refuses it as a wrong version (a clear error, not garbage). The tag is BLAKE3 in keyed
//! mode over the plain frame; the key id names which key sealed it (a BLAKE3 derivation, so it
//! tells nothing about the key), which lets a receiver count "another team's key" apart from
//! "forged".

use crate::codec::DecodeError;

/// The first two bytes of a sealed frame (little-endian 0x5EA7).
pub const SEAL_MAGIC: [u8; 2] = [0xA7, 0x5E];
/// Bytes a seal adds in front of the plain frame.
pub const SEAL_BYTES: usize = 2 + 4 + 32;

/// Context strings of BLAKE3's key derivation: the key and its public id never coincide with
/// any other use of the same secret.
const KEY_CONTEXT: &str = "dynpush 2026-12 team frames: key";
const ID_CONTEXT: &str = "dynpush 2026-12 team frames: key id";

/// A team's key, derived from its secret (a key file's contents or an environment variable).
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct TeamKey {
    key: [u8; 32],
    id: [u8; 4],
}

/// Why a secret makes no key.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum KeyError {
    #[error("the team secret has {got} bytes; at least {min} are needed (e.g. `dynpush keygen`)")]
    TooShort { got: usize, min: usize },
}

impl TeamKey {
    /// The shortest secret taken (128 bits if it is random; `dynpush keygen` writes 256).
    pub const MIN_SECRET_BYTES: usize = 16;

    /// The key of `secret`, leading and trailing whitespace (a file's last newline) ignored.
    pub fn from_secret(secret: &[u8]) -> Result<TeamKey, KeyError> {
        let s = secret.trim_ascii();
        if s.len() < Self::MIN_SECRET_BYTES {
            return Err(KeyError::TooShort {
                got: s.len(),
                min: Self::MIN_SECRET_BYTES,
            });
        }
        let key = blake3::derive_key(KEY_CONTEXT, s);
        let full = blake3::derive_key(ID_CONTEXT, s);
        let mut id = [0u8; 4];
        id.copy_from_slice(&full[..4]);
        Ok(TeamKey { key, id })
    }

    /// The key's public id, as hex (printed at start, so two processes can be seen to agree).
    pub fn id_hex(&self) -> String {
        self.id.iter().map(|b| format!("{b:02x}")).collect()
    }

    fn tag(&self, frame: &[u8]) -> blake3::Hash {
        blake3::keyed_hash(&self.key, frame)
    }
}

/// Only the id: a key must not end up in a log.
impl std::fmt::Debug for TeamKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TeamKey({})", self.id_hex())
    }
}

/// `frame` (an encoded envelope) sealed with `key`.
pub fn seal(key: &TeamKey, frame: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(SEAL_BYTES + frame.len());
    out.extend_from_slice(&SEAL_MAGIC);
    out.extend_from_slice(&key.id);
    out.extend_from_slice(key.tag(frame).as_bytes());
    out.extend_from_slice(frame);
    out
}

/// `frame` sealed if there is a key, as it is otherwise (a team that runs without one).
pub fn seal_with(key: Option<&TeamKey>, frame: Vec<u8>) -> Vec<u8> {
    match key {
        Some(k) => seal(k, &frame),
        None => frame,
    }
}

/// Is `bytes` a sealed frame?
pub fn is_sealed(bytes: &[u8]) -> bool {
    bytes.starts_with(&SEAL_MAGIC)
}

/// The plain frame inside `bytes`. With a key, a frame must be sealed by it: unsealed,
/// another key's or a wrong tag are refused, each by its own kind. Without one (a team with no
/// key, or an observer such as the recorder or the tap) a seal is taken off unchecked.
pub(crate) fn unseal<'a>(bytes: &'a [u8], key: Option<&TeamKey>) -> Result<&'a [u8], DecodeError> {
    if !is_sealed(bytes) {
        return match key {
            Some(_) => Err(DecodeError::Untagged),
            None => Ok(bytes),
        };
    }
    if bytes.len() < SEAL_BYTES {
        return Err(DecodeError::Truncated { len: bytes.len() });
    }
    let (id, rest) = bytes[2..].split_at(4);
    let (tag, frame) = rest.split_at(32);
    let Some(key) = key else {
        return Ok(frame);
    };
    if id != key.id {
        let mut got = [0u8; 4];
        got.copy_from_slice(id);
        return Err(DecodeError::OtherKey { id: got });
    }
    let mut t = [0u8; 32];
    t.copy_from_slice(tag);
    // `Hash`'s equality is constant-time: the comparison tells an attacker nothing.
    if blake3::Hash::from_bytes(t) != key.tag(frame) {
        return Err(DecodeError::BadTag);
    }
    Ok(frame)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(s: &str) -> TeamKey {
        TeamKey::from_secret(s.as_bytes()).unwrap()
    }

    #[test]
    fn a_sealed_frame_opens_with_its_key_only() {
        let (a, b) = (
            key("team A's secret, 32 bytes long!"),
            key("team B's secret ......."),
        );
        let frame = b"\x05\x00an envelope".to_vec();
        let sealed = seal(&a, &frame);
        assert_eq!(sealed.len(), SEAL_BYTES + frame.len());
        assert_eq!(unseal(&sealed, Some(&a)), Ok(&frame[..]));
        assert!(matches!(
            unseal(&sealed, Some(&b)),
            Err(DecodeError::OtherKey { .. })
        ));
        assert_eq!(unseal(&frame, Some(&a)), Err(DecodeError::Untagged));
        // Observers and keyless teams take the seal off without checking.
        assert_eq!(unseal(&sealed, None), Ok(&frame[..]));
        assert_eq!(unseal(&frame, None), Ok(&frame[..]));
    }

    #[test]
    fn any_altered_byte_or_a_short_seal_is_refused() {
        let a = key("0123456789abcdef0123456789abcdef");
        let sealed = seal(&a, b"\x05\x00body of the frame");
        for i in 6..sealed.len() {
            let mut bad = sealed.clone();
            bad[i] ^= 0x01;
            assert_eq!(unseal(&bad, Some(&a)), Err(DecodeError::BadTag), "byte {i}");
        }
        let mut other_id = sealed.clone();
        other_id[2] ^= 0x80;
        assert!(matches!(
            unseal(&other_id, Some(&a)),
            Err(DecodeError::OtherKey { .. })
        ));
        assert_eq!(
            unseal(&sealed[..SEAL_BYTES - 1], Some(&a)),
            Err(DecodeError::Truncated {
                len: SEAL_BYTES - 1
            })
        );
    }

    #[test]
    fn secrets_are_trimmed_and_short_ones_refused() {
        assert_eq!(key("0123456789abcdef\n"), key("  0123456789abcdef"));
        assert_ne!(
            key("0123456789abcdef").id_hex(),
            key("0123456789abcdeg").id_hex()
        );
        assert_eq!(
            TeamKey::from_secret(b"short\n"),
            Err(KeyError::TooShort { got: 5, min: 16 })
        );
        // The key never shows in a log line.
        let k = key("0123456789abcdef");
        assert_eq!(format!("{k:?}"), format!("TeamKey({})", k.id_hex()));
    }

    #[test]
    fn the_magic_is_no_protocol_version() {
        let v = u16::from_le_bytes(SEAL_MAGIC);
        assert!(v > 1000 * crate::PROTOCOL_VERSION, "{v:#x}");
    }
}
