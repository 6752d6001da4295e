//! A fixed-rate loop on an OS thread. Deadlines are absolute (start + k·period), so a late wake
//! never shifts the schedule: the ticks that fell due while the thread slept run back to back,
//! each told the true time, and none is lost (issue 4: "a late tick runs with the true elapsed
//! time"). Lateness is measured against the deadline, exactly as the bare sleep loop measures it,
//! so the two can be compared in one run.
//!
//! Catching up is bounded: after a stall longer than `MAX_CATCH_UP` periods the schedule restarts
//! from now and the ticks in between are counted as `skipped`. Without the bound a loop whose
//! ticks ever cost more than a period never catches up and spins forever; under SCHED_FIFO that
//! starves every other thread on its core (found in the 4-daemon benchmark).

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
    skipped: u64,
    late_us: Percentiles,
    work_us: Percentiles,
    last_woke: Option<Instant>,
}

/// Periods a loop may fall behind before it gives up catching up.
pub const MAX_CATCH_UP: u32 = 50;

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
    /// Ticks given up after a stall of more than `MAX_CATCH_UP` periods.
    pub skipped: u64,
    /// Time from a wake to the next wait: the loop's own work per tick.
    pub work_p50_us: f64,
    pub work_p99_us: f64,
    pub work_max_us: f64,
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
            skipped: 0,
            late_us: Percentiles::new(1 << 13),
            work_us: Percentiles::new(1 << 13),
            last_woke: None,
        }
    }

    /// Sleeps until the next deadline (or returns at once when it has passed) and records the
    /// lateness of this tick.
    pub fn wait(&mut self) -> Instant {
        let now = Instant::now();
        if let Some(w) = self.last_woke {
            self.work_us
                .add(now.saturating_duration_since(w).as_secs_f64() * 1e6);
        }
        let behind = now.saturating_duration_since(self.next);
        if behind > self.period * MAX_CATCH_UP {
            let lost = (behind.as_nanos() / self.period.as_nanos().max(1)) as u64;
            self.skipped += lost;
            self.next += self.period * lost as u32;
        }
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
        self.last_woke = Some(woke);
        woke
    }

    /// Ticks so far (cheap, unlike `stats`, which sorts the samples).
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    pub fn stats(&self) -> LoopStats {
        let s = self.late_us.summary();
        let w = self.work_us.summary();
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
            skipped: self.skipped,
            work_p50_us: w.p50,
            work_p99_us: w.p99,
            work_max_us: w.max,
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
        assert_eq!(s.skipped, 0);
        assert!(s.overruns >= 10, "{s:?}");
        assert!(s.late_max_us >= 15_000.0, "{s:?}");
        assert!(
            s.work_max_us >= 20_000.0,
            "the stall counts as that tick's work: {s:?}"
        );
    }

    #[test]
    fn a_stall_past_the_catch_up_bound_restarts_the_schedule() {
        let mut p = Pacer::new(Duration::from_millis(1));
        p.wait();
        std::thread::sleep(Duration::from_millis(MAX_CATCH_UP as u64 + 30));
        p.wait();
        let s = p.stats();
        assert!(s.skipped >= 30, "{s:?}");
        // Back on schedule: the next deadline is in the future, not 80 periods ago.
        p.wait();
        assert_eq!(p.stats().skipped, s.skipped);
        assert!(p.stats().ticks == 3);
    }
}
