//! Time, in one place. The pure cores (brains, the world, the referee) never read a clock: they
//! are handed `now` in microseconds by whoever drives them. The lab's lockstep counts world steps
//! from zero; the daemons and the sim server read team time (`TeamClock`); a fixed-rate loop
//! reads and waits on a `PaceClock` (the machine's, or a test's that moves only when told).

mod pace;
mod team;

pub use pace::{ManualTime, PaceClock, RealTime};
pub use team::TeamClock;

/// Microseconds: since the driver's start (lab), or since the UNIX epoch (team time).
pub type Micros = u64;

/// Seconds of `t` microseconds.
pub fn micros_to_s(t: Micros) -> f64 {
    t as f64 * 1e-6
}

/// Seconds from `then` to `now`; zero when `then` is later (a stamp from a clock a little ahead).
pub fn elapsed_s(now: Micros, then: Micros) -> f64 {
    micros_to_s(now.saturating_sub(then))
}

/// Microseconds of `t_s` seconds, rounded; zero for negative times.
pub fn s_to_micros(t_s: f64) -> Micros {
    (t_s.max(0.0) * 1e6).round() as Micros
}

/// What reads the time in microseconds.
pub trait Clock {
    fn now_us(&self) -> Micros;
}
