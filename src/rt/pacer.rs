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
//!
//! Time comes from a `clock::PaceClock`: the real one sleeps; a test's (`ManualTime`) only moves
//! when told, so the pacer's rules are tested without timing the machine.

use std::time::{Duration, Instant};

use serde::Serialize;

use super::percentiles::Percentiles;
use crate::clock::{PaceClock, RealTime};

#[derive(Debug, Clone)]
pub struct Pacer<C: PaceClock = RealTime> {
    clock: C,
    period: Duration,
    start: Duration,
    next: Duration,
    ticks: u64,
    overruns: u64,
    skipped: u64,
    late_us: Percentiles,
    work_us: Percentiles,
    last_woke: Option<Duration>,
}

/// Periods a loop may fall behind before it gives up catching up.
pub const MAX_CATCH_UP: u32 = 50;

/// What a loop did, in the units of the `dynpush match` contract.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Serialize, serde::Deserialize, schemars::JsonSchema,
)]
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
        Pacer::with_clock(period, RealTime::default())
    }
}

impl<C: PaceClock> Pacer<C> {
    pub fn with_clock(period: Duration, clock: C) -> Self {
        let now = clock.now();
        Pacer {
            clock,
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
    pub fn wait(&mut self) -> Duration {
        let now = self.clock.now();
        if let Some(w) = self.last_woke {
            self.work_us.add(now.saturating_sub(w).as_secs_f64() * 1e6);
        }
        let behind = now.saturating_sub(self.next);
        if behind > self.period * MAX_CATCH_UP {
            let lost = (behind.as_nanos() / self.period.as_nanos().max(1)) as u64;
            self.skipped += lost;
            self.next += self.period * lost as u32;
        }
        if self.next > now {
            self.clock.sleep(self.next - now);
        }
        let woke = self.clock.now();
        let late = woke.saturating_sub(self.next);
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

    /// The pacer's clock (a test moves a `ManualTime` through it).
    pub fn clock_mut(&mut self) -> &mut C {
        &mut self.clock
    }

    pub fn stats(&self) -> LoopStats {
        let s = self.late_us.summary();
        let w = self.work_us.summary();
        let elapsed = self.clock.now().saturating_sub(self.start).as_secs_f64();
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
    use crate::clock::ManualTime;

    const MS: Duration = Duration::from_millis(1);

    fn pacer() -> Pacer<ManualTime> {
        Pacer::with_clock(MS, ManualTime::default())
    }

    #[test]
    fn on_schedule_every_tick_wakes_at_its_deadline() {
        let mut p = pacer();
        for k in 1..=5u32 {
            assert_eq!(p.wait(), MS * k);
        }
        let s = p.stats();
        assert_eq!((s.ticks, s.overruns, s.skipped), (5, 0, 0));
        assert_eq!(s.late_max_us, 0.0);
        assert!((s.hz - 1000.0).abs() < 1e-6, "{s:?}");
    }

    #[test]
    fn no_tick_is_lost_when_the_thread_oversleeps() {
        let mut p = pacer();
        p.wait();
        // A stall of 20 periods: the ticks due meanwhile must all still run, back to back,
        // each told the true time.
        p.clock_mut().advance(MS * 20);
        let woke: Vec<Duration> = (0..19).map(|_| p.wait()).collect();
        assert!(woke.iter().all(|&w| w == MS * 21), "{woke:?}");
        let s = p.stats();
        assert_eq!(s.ticks, 20);
        assert_eq!(s.skipped, 0);
        // Tick 2 was due at 2 ms and ran at 21 ms; tick k at k ms: late ≥ 1 period for k ≤ 20.
        assert_eq!(s.overruns, 19, "{s:?}");
        assert_eq!(s.late_max_us, 19_000.0, "{s:?}");
        assert_eq!(
            s.work_max_us, 20_000.0,
            "the stall counts as that tick's work: {s:?}"
        );
        // Caught up: the tick due at 21 ms runs then, the next sleeps to its own deadline.
        assert_eq!(p.wait(), MS * 21);
        assert_eq!(p.wait(), MS * 22);
    }

    #[test]
    fn a_stall_past_the_catch_up_bound_restarts_the_schedule() {
        let mut p = pacer();
        p.wait();
        p.clock_mut().advance(MS * (MAX_CATCH_UP + 30));
        p.wait();
        let s = p.stats();
        // Woken at 81 ms with tick 2 due at 2 ms: the 79 deadlines passed are given up.
        assert_eq!(s.skipped, MAX_CATCH_UP as u64 + 29, "{s:?}");
        // Back on schedule: the next deadline is one period on, not 80 periods ago.
        let t = p.clock_mut().now;
        assert_eq!(p.wait(), t + MS);
        assert_eq!(p.stats().skipped, s.skipped);
        assert_eq!(p.stats().ticks, 3);
    }
}
