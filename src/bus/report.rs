//! What a robot's team bus did, as its status and the match summary show it.

use std::collections::BTreeMap;

use dynpush_proto::RobotId;
use serde::{Deserialize, Serialize};

use super::{ChannelCounters, PeerStats};

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BusReport {
    /// Shares sent.
    pub sent: u64,
    /// Teammates' shares taken, lost (gaps in their sequence numbers), the share lost.
    pub received: u64,
    pub lost: u64,
    pub loss_rate: f64,
    /// Frames refused (malformed, wrong version or team, implausible), and by kind.
    pub rejected: u64,
    pub rejected_by_kind: BTreeMap<String, u64>,
    /// From the sender's stamp to this robot, over every teammate.
    pub latency_p50_ms: f64,
    pub latency_p99_ms: f64,
    pub bytes_per_s: f64,
    /// Shares dropped by the seeded fault injector (`--loss`).
    pub injected_drops: u64,
    /// Sensor frames from their capture to this robot.
    pub sensor_latency_p50_ms: f64,
    pub sensor_latency_p99_ms: f64,
    /// Inputs the motion task's queue could not take (it fell behind).
    pub input_overflow: u64,
    pub peers_vanished: u64,
    pub peers: Vec<PeerStats>,
    pub channel: ChannelCounters,
    /// Teammates present on the team channel, by their shares.
    pub present: Vec<RobotId>,
    /// How long each teammate may be silent before it is given up, from its measured link
    /// (the floor on a clean one), in milliseconds.
    #[serde(default)]
    pub give_up_ms: BTreeMap<RobotId, u64>,
    /// Referee frames taken from the base station's answer when this robot started: the
    /// referee's mode of a game already on (0 for a robot that started before the game).
    #[serde(default)]
    pub referee_caught_up: u64,
}
