//! The one fault model of the team channel: a fraction of messages lost, a fixed delay and an
//! optional uniform jitter. The lab's channel applies it to every copy; the daemon, on the
//! sending side (issue 4: so tests need no root), where the receiver sees it as sequence gaps
//! and late frames, the way it would see a lossy WLAN. `--loss` and `--delay-ms` set it on every
//! command that has it.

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
}

impl Faults {
    /// When a message sent at `now` arrives, or `None` when it is lost: one loss draw, then one
    /// jitter draw only when there is jitter (so a jitter-free run draws as it always did).
    pub fn draw(&self, rng: &mut SimRng, now: Micros) -> Option<Micros> {
        if rng.chance(self.loss) {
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
    pub dropped: u64,
}

impl FaultInjector {
    pub fn new(faults: Faults, seed: u64, robot: usize) -> Self {
        FaultInjector {
            faults,
            rng: SimRng::new(seed, Stream::Team, robot as u64 + 1),
            dropped: 0,
        }
    }

    /// `None`: drop this frame. `Some(t)`: send it at `t`.
    pub fn schedule(&mut self, now: Micros) -> Option<Micros> {
        let at = self.faults.draw(&mut self.rng, now);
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
            jitter_us: 0,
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
}
