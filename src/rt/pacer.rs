//! A fixed-rate loop on an OS thread. Deadlines are absolute (start + k·period), so a late wake
//! never shifts the schedule: the ticks that fell due while the thread slept run back to back,
//! each told the true time, and none is lost (issue 4: "a late tick runs with the true elapsed
//! time"). Lateness is measured against the deadline, exactly as the bare sleep loop measures it,
//! so the two can be compared in one run.

use std::time::{Duration, Instant};

use serde::Serialize;

use super::percentiles::Percentiles;

#[derive(Debug, Clone)]
pub struct Pacer {
    period: Duration,
    start: Instant,
    next: Instant,
    ticks: u64,
    overruns: u64,
    late_us: Percentiles,
}

/// What a loop did, in the units of the `dynpush match` contract.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct LoopStats {
    pub ticks: u64,
    pub hz: f64,
    pub late_p50_us: f64,
    pub late_p99_us: f64,
    pub late_max_us: f64,
    /// Ticks that started a full period or more after their deadline.
    pub overruns: u64,
}

impl Pacer {
    pub fn new(period: Duration) -> Self {
        let now = Instant::now();
        Pacer {
            period,
            start: now,
            next: now + period,
            ticks: 0,
            overruns: 0,
            late_us: Percentiles::new(1 << 15),
        }
    }

    /// Sleeps until the next deadline (or returns at once when it has passed) and records the
    /// lateness of this tick.
    pub fn wait(&mut self) -> Instant {
        let now = Instant::now();
        if self.next > now {
            std::thread::sleep(self.next - now);
        }
        let woke = Instant::now();
        let late = woke.saturating_duration_since(self.next);
        self.late_us.add(late.as_secs_f64() * 1e6);
        if late >= self.period {
            self.overruns += 1;
        }
        self.ticks += 1;
        self.next += self.period;
        woke
    }

    pub fn stats(&self) -> LoopStats {
        let s = self.late_us.summary();
        let elapsed = self.start.elapsed().as_secs_f64();
        LoopStats {
            ticks: self.ticks,
            hz: if elapsed > 0.0 {
                self.ticks as f64 / elapsed
            } else {
                0.0
            },
            late_p50_us: s.p50,
            late_p99_us: s.p99,
            late_max_us: s.max,
            overruns: self.overruns,
        }
    }
}

/// The reference: a loop that only sleeps to absolute 1 kHz deadlines and measures how late it
/// wakes, for `duration`. Run beside a real loop, it tells what the machine itself costs.
pub fn bare_sleep_loop(
    period: Duration,
    duration: Duration,
    stop: &std::sync::atomic::AtomicBool,
) -> LoopStats {
    let mut p = Pacer::new(period);
    let end = Instant::now() + duration;
    while Instant::now() < end && !stop.load(std::sync::atomic::Ordering::Relaxed) {
        p.wait();
    }
    p.stats()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_tick_is_lost_when_the_thread_oversleeps() {
        let mut p = Pacer::new(Duration::from_millis(1));
        p.wait();
        // A stall of 20 periods: the ticks due meanwhile must all still run.
        std::thread::sleep(Duration::from_millis(20));
        for _ in 0..19 {
            p.wait();
        }
        let s = p.stats();
        assert_eq!(s.ticks, 20);
        assert!(s.overruns >= 10, "{s:?}");
        assert!(s.late_max_us >= 15_000.0, "{s:?}");
    }
}
