//! Real-time helpers for the shells (sim server, robot daemon, match runner): a fixed-rate pacer
//! that never drops a tick, and the statistics a person needs to judge a loop on a VM that wakes
//! sleeping threads late. No zenoh and no tokio here.

mod pacer;
mod percentiles;

pub use pacer::{bare_sleep_loop, LoopStats, Pacer};
pub use percentiles::Percentiles;

use std::time::{SystemTime, UNIX_EPOCH};

use crate::clock::{Clock, Micros};

/// Team time: microseconds since the UNIX epoch. Every process of a team reads the same clock
/// (on one machine trivially; on real robots through chrony/PTP), so a teammate's stamps, such as
/// the kick prior `KickShare.t_us`, mean the same instant to every brain.
#[derive(Debug, Clone, Copy, Default)]
pub struct TeamClock;

impl Clock for TeamClock {
    fn now_us(&self) -> Micros {
        SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as Micros)
    }
}
