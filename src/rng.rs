//! Seeded randomness. Every random draw in dynpush comes from a `SimRng` made from the run's seed
//! and a named stream, so adding draws to one stream (say, vision noise) never shifts another
//! (say, the kicker's) and a seed reproduces a run bit for bit.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(Debug, Clone)]
pub struct SimRng {
    inner: ChaCha8Rng,
}

/// Independent streams of one run.
#[derive(Debug, Clone, Copy)]
pub enum Stream {
    Scenario = 1,
    World = 2,
    Kicker = 3,
    Vision = 4,
    Odometry = 5,
    /// Loss and latency of the team channel in the lab.
    Team = 6,
    /// Per-trial seeds of the lab.
    Trials = 7,
}

impl SimRng {
    /// `sub` separates instances of one stream (e.g. one vision stream per robot).
    pub fn new(seed: u64, stream: Stream, sub: u64) -> Self {
        let mut inner = ChaCha8Rng::seed_from_u64(seed);
        inner.set_stream(((stream as u64) << 32) | (sub & 0xffff_ffff));
        SimRng { inner }
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.inner.gen::<f64>()
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        if hi <= lo {
            return lo;
        }
        lo + (hi - lo) * self.uniform()
    }

    /// Standard normal by Box–Muller: written out so the numbers depend on nothing but ChaCha.
    pub fn gauss(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    pub fn normal(&mut self, sigma: f64) -> f64 {
        if sigma <= 0.0 {
            0.0
        } else {
            sigma * self.gauss()
        }
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.uniform() < p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_independent_and_reproducible() {
        let a: Vec<f64> = (0..4)
            .map({
                let mut r = SimRng::new(7, Stream::Vision, 1);
                move |_| r.uniform()
            })
            .collect();
        let b: Vec<f64> = (0..4)
            .map({
                let mut r = SimRng::new(7, Stream::Vision, 1);
                move |_| r.uniform()
            })
            .collect();
        let c: Vec<f64> = (0..4)
            .map({
                let mut r = SimRng::new(7, Stream::Vision, 2);
                move |_| r.uniform()
            })
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn gauss_has_unit_variance() {
        let mut r = SimRng::new(1, Stream::World, 0);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| r.gauss()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "var {var}");
    }
}
