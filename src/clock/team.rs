//! Team time: microseconds since the UNIX epoch.

use std::time::{SystemTime, UNIX_EPOCH};

use super::{Clock, Micros};

/// Every process of a team reads the same clock (on one machine trivially; on real robots
/// through chrony/PTP), so a teammate's stamps, such as the kick prior `KickShare.t_us`, mean the
/// same instant to every brain.
#[derive(Debug, Clone, Copy, Default)]
pub struct TeamClock;

impl Clock for TeamClock {
    fn now_us(&self) -> Micros {
        SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map_or(0, |d| d.as_micros() as Micros)
    }
}
