//! The clock a fixed-rate loop reads and waits on (`rt::Pacer`): the machine's, or a test's that
//! only moves when told, so a loop's rules are tested without timing the machine.

use std::time::{Duration, Instant};

/// Where a pacer reads the time and how it waits.
pub trait PaceClock {
    /// Time since some fixed origin of this clock.
    fn now(&self) -> Duration;
    fn sleep(&mut self, d: Duration);
}

/// The machine's monotonic clock and `thread::sleep`.
#[derive(Debug, Clone, Copy)]
pub struct RealTime {
    origin: Instant,
}

impl Default for RealTime {
    fn default() -> Self {
        RealTime {
            origin: Instant::now(),
        }
    }
}

impl PaceClock for RealTime {
    fn now(&self) -> Duration {
        self.origin.elapsed()
    }
    fn sleep(&mut self, d: Duration) {
        std::thread::sleep(d);
    }
}

/// Time that moves only by `sleep` and `advance`: a sleep takes exactly what was asked, a stall
/// is an `advance`.
#[derive(Debug, Clone, Copy, Default)]
pub struct ManualTime {
    pub now: Duration,
}

impl ManualTime {
    pub fn advance(&mut self, d: Duration) {
        self.now += d;
    }
}

impl PaceClock for ManualTime {
    fn now(&self) -> Duration {
        self.now
    }
    fn sleep(&mut self, d: Duration) {
        self.now += d;
    }
}
