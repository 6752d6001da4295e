//! Every wire type of dynpush, the envelope around it, the key expressions and the codec.
//!
//! This crate is the only place that encodes or decodes bytes: the codec (bincode 2 with its serde
//! support, fixed-width little-endian integers) can be swapped here without touching any other
//! crate. Messages are grouped by direction (`sim_to_robot`, `robot_to_sim`, `team`, `world`), as in
//! dora-rs' message crate.

mod codec;
mod envelope;
pub mod keys;
pub mod plausible;
pub mod refbox;
pub mod robot_to_sim;
pub mod seal;
pub mod sim_to_robot;
pub mod team;
pub mod world;

pub use codec::{decode, encode, DecodeError, Expect, MAX_FRAME_BYTES};
pub use envelope::{Envelope, RobotId, Team, PROTOCOL_VERSION};
pub use plausible::{Implausible, Plausible};
pub use seal::{seal, seal_with, KeyError, TeamKey};
