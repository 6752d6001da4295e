//! The one fault model of the team channel: a fraction of messages lost, independently or in
//! bursts, a fixed delay and an optional uniform jitter. The lab's channel applies it to every
//! copy; the daemon, on the sending side (issue 4: so tests need no root), where the receiver
//! sees it as sequence gaps and late frames, the way it would see a lossy WLAN. `--loss`,
//! `--loss-burst` and `--delay-ms` set it on every command that has it.
//!
//! Bursts (issue 32): a Wi-Fi loses packets in runs (a fade, a crowded channel), which long
//! silences and timeouts feel far more than the same rate lost evenly. `burst` is the mean
//! length of a run of lost messages; the two-state Gilbert model with loss rate `L` and mean run
//! `B` stays lost with `q = 1 − 1/B` and enters loss with `p = L·(1 − q)/(1 − L)`. A `burst` no
//! longer than independent loss's own mean run, `1/(1 − L)`, is independent loss, drawn exactly
//! as before bursts existed.

use crate::clock::Micros;
use crate::rng::{SimRng, Stream};

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Faults {
    /// Fraction of frames dropped, 0..=1.
    pub loss: f64,
    /// Extra delay of every frame.
    pub delay_us: Micros,
    /// Extra uniform random delay on top, 0..jitter (0 for none).
    pub jitter_us: Micros,
    /// Mean length of a run of lost frames (0: independent loss).
    pub burst: f64,
}

impl Faults {
    /// The Gilbert model's (P(enter loss), P(stay lost)), or `None` for independent loss.
    fn gilbert(&self) -> Option<(f64, f64)> {
        let l = self.loss;
        if !(0.0..1.0).contains(&l) || self.burst * (1.0 - l) <= 1.0 {
            return None;
        }
        let q = 1.0 - 1.0 / self.burst;
        Some((l * (1.0 - q) / (1.0 - l), q))
    }

    /// When a message sent at `now` arrives, or `None` when it is lost: one loss draw, then one
    /// jitter draw only when there is jitter (so a jitter-free run draws as it always did).
    /// `in_loss`: whether the link's last message was lost (the burst state; untouched by
    /// independent loss).
    pub fn draw(&self, rng: &mut SimRng, now: Micros, in_loss: &mut bool) -> Option<Micros> {
        let lost = match self.gilbert() {
            None => rng.chance(self.loss),
            Some((p, q)) => {
                *in_loss = rng.chance(if *in_loss { q } else { p });
                *in_loss
            }
        };
        if lost {
            return None;
        }
        let jitter = if self.jitter_us > 0 {
            (rng.uniform() * self.jitter_us as f64) as Micros
        } else {
            0
        };
        Some(now + self.delay_us + jitter)
    }
}

#[derive(Debug, Clone)]
pub struct FaultInjector {
    faults: Faults,
    rng: SimRng,
    in_loss: bool,
    pub dropped: u64,
}

impl FaultInjector {
    pub fn new(faults: Faults, seed: u64, robot: usize) -> Self {
        FaultInjector {
            faults,
            rng: SimRng::new(seed, Stream::Team, robot as u64 + 1),
            in_loss: false,
            dropped: 0,
        }
    }

    /// `None`: drop this frame. `Some(t)`: send it at `t`.
    pub fn schedule(&mut self, now: Micros) -> Option<Micros> {
        let at = self.faults.draw(&mut self.rng, now, &mut self.in_loss);
        if at.is_none() {
            self.dropped += 1;
        }
        at
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drops_the_asked_fraction_and_is_seeded() {
        let f = Faults {
            loss: 0.3,
            delay_us: 25_000,
            ..Faults::default()
        };
        let run = |seed| {
            let mut inj = FaultInjector::new(f, seed, 0);
            (0..10_000)
                .map(|k| inj.schedule(k))
                .collect::<Vec<Option<Micros>>>()
        };
        let a = run(7);
        assert_eq!(a, run(7));
        assert_ne!(a, run(8));
        let dropped = a.iter().filter(|s| s.is_none()).count();
        assert!((2800..3200).contains(&dropped), "{dropped}");
        assert!(a
            .iter()
            .enumerate()
            .all(|(k, s)| s.is_none_or(|t| t == k as Micros + 25_000)));
    }

    /// Runs of lost frames: their count and mean length.
    fn runs(lost: &[bool]) -> (usize, f64) {
        let mut lens = Vec::new();
        let mut run = 0;
        for &l in lost.iter().chain([false].iter()) {
            if l {
                run += 1;
            } else if run > 0 {
                lens.push(run);
                run = 0;
            }
        }
        (
            lens.len(),
            lens.iter().sum::<usize>() as f64 / lens.len().max(1) as f64,
        )
    }

    #[test]
    fn bursts_keep_the_rate_and_lengthen_the_runs() {
        let lost = |f: Faults| {
            let mut inj = FaultInjector::new(f, 11, 0);
            (0..40_000)
                .map(|k| inj.schedule(k).is_none())
                .collect::<Vec<bool>>()
        };
        let even = lost(Faults {
            loss: 0.5,
            ..Faults::default()
        });
        let bursty = lost(Faults {
            loss: 0.5,
            burst: 8.0,
            ..Faults::default()
        });
        let rate = |v: &[bool]| v.iter().filter(|l| **l).count() as f64 / v.len() as f64;
        assert!((rate(&even) - 0.5).abs() < 0.02);
        assert!((rate(&bursty) - 0.5).abs() < 0.05, "{}", rate(&bursty));
        let (_, mean_even) = runs(&even);
        let (_, mean_bursty) = runs(&bursty);
        assert!((mean_even - 2.0).abs() < 0.2, "{mean_even}");
        assert!((mean_bursty - 8.0).abs() < 1.0, "{mean_bursty}");
        // A burst no longer than independent loss's own (2 at 50 %) is independent loss, drawn
        // exactly as without one.
        let short = lost(Faults {
            loss: 0.5,
            burst: 2.0,
            ..Faults::default()
        });
        assert_eq!(short, even);
    }
}
