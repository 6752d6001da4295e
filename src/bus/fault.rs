//! Seeded fault injection on the sending side of the team bus (issue 4: applied in the daemon
//! so tests need no root). The receiver sees the effect as sequence gaps and late frames, the
//! way it would see a lossy WLAN.

use crate::clock::Micros;
use crate::rng::{SimRng, Stream};

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Faults {
    /// Fraction of frames dropped, 0..=1.
    pub loss: f64,
    /// Extra delay of every frame.
    pub delay_us: Micros,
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
        if self.rng.chance(self.faults.loss) {
            self.dropped += 1;
            return None;
        }
        Some(now + self.faults.delay_us)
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
