//! The team-bus side of a robot: counters of what was sent, received, lost and refused. Written
//! by zenoh callbacks and the bus tasks, read by `status`. (The merged team worldmodel is the
//! brain's own, shown through the motion loop's snapshot.)

use dynpush::bus::{BusReport, ChannelCounters, Rejects, SeqTracker};
use dynpush::proto::team::TeamShare;
use dynpush::proto::RobotId;
use dynpush::rt::Percentiles;

#[derive(Debug)]
pub struct BusState {
    pub tracker: SeqTracker,
    pub rejects: Rejects,
    pub sensor_latency_ms: Percentiles,
    pub sent: u64,
    pub bytes_sent: u64,
    pub injected_drops: u64,
    /// Inputs the motion task's queue could not take (it fell behind).
    pub input_overflow: u64,
    pub peers_vanished: u64,
    pub started: std::time::Instant,
    /// The multicast team channel's own counters (zeros on the zenoh team bus).
    pub channel: ChannelCounters,
    /// Teammates present on the team channel, by their shares.
    pub present: Vec<RobotId>,
    /// Each teammate's silence limit (`PeerBook::give_up_us`), in ms.
    pub give_up_ms: std::collections::BTreeMap<RobotId, u64>,
    /// This robot's latest share and its sequence number, for the `share` queryable.
    pub latest_share: Option<(u32, TeamShare)>,
    /// The stamp of the last referee frame taken (a frame not later is a replay).
    pub last_referee_stamp_us: u64,
    /// Referee frames taken from the base station's answer at start (the mode of a game
    /// already on).
    pub referee_caught_up: u64,
}

impl BusState {
    pub fn new() -> Self {
        BusState {
            tracker: SeqTracker::default(),
            rejects: Rejects::default(),
            sensor_latency_ms: Percentiles::new(8192),
            sent: 0,
            bytes_sent: 0,
            injected_drops: 0,
            input_overflow: 0,
            peers_vanished: 0,
            started: std::time::Instant::now(),
            channel: ChannelCounters::default(),
            present: Vec::new(),
            give_up_ms: Default::default(),
            latest_share: None,
            last_referee_stamp_us: 0,
            referee_caught_up: 0,
        }
    }

    pub fn report(&self) -> BusReport {
        let (received, lost) = self.tracker.totals();
        let (p50, p99) = self.tracker.latency_all_ms();
        let elapsed = self.started.elapsed().as_secs_f64().max(1e-3);
        BusReport {
            sent: self.sent,
            received,
            lost,
            loss_rate: if received + lost == 0 {
                0.0
            } else {
                lost as f64 / (received + lost) as f64
            },
            rejected: self.rejects.total(),
            rejected_by_kind: self
                .rejects
                .by_kind()
                .iter()
                .map(|(k, n)| (k.to_string(), *n))
                .collect(),
            latency_p50_ms: p50,
            latency_p99_ms: p99,
            bytes_per_s: self.bytes_sent as f64 / elapsed,
            injected_drops: self.injected_drops,
            sensor_latency_p50_ms: self.sensor_latency_ms.quantile(0.5),
            sensor_latency_p99_ms: self.sensor_latency_ms.quantile(0.99),
            input_overflow: self.input_overflow,
            peers_vanished: self.peers_vanished,
            peers: self.tracker.stats(),
            channel: self.channel.clone(),
            present: self.present.clone(),
            give_up_ms: self.give_up_ms.clone(),
            referee_caught_up: self.referee_caught_up,
        }
    }
}
