//! Time for the pure cores. Brains and the world never read the wall clock: they are handed `now`
//! by whoever drives them. The lab drives a logical clock (one tick per world step); the daemons a
//! monotonic wall clock. Both count microseconds from their own start.

use std::time::Instant;

/// Microseconds since the driver started.
pub type Micros = u64;

pub fn micros_to_s(t: Micros) -> f64 {
    t as f64 * 1e-6
}

pub fn s_to_micros(t_s: f64) -> Micros {
    (t_s.max(0.0) * 1e6).round() as Micros
}

pub trait Clock {
    fn now_us(&self) -> Micros;
}

/// Advanced by hand: the lab steps it in lockstep with the world.
#[derive(Debug, Default, Clone)]
pub struct LogicalClock {
    now: Micros,
}

impl LogicalClock {
    pub fn advance(&mut self, dt_us: Micros) {
        self.now += dt_us;
    }
}

impl Clock for LogicalClock {
    fn now_us(&self) -> Micros {
        self.now
    }
}

/// Monotonic wall time, for the real-time shells.
#[derive(Debug, Clone)]
pub struct WallClock {
    start: Instant,
}

impl Default for WallClock {
    fn default() -> Self {
        WallClock {
            start: Instant::now(),
        }
    }
}

impl Clock for WallClock {
    fn now_us(&self) -> Micros {
        self.start.elapsed().as_micros() as Micros
    }
}
