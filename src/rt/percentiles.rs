//! Percentiles of a stream of samples in bounded memory: a fixed-size reservoir (Vitter's
//! algorithm R with a seeded xorshift), exact until it fills.

use serde::Serialize;

#[derive(Debug, Clone)]
pub struct Percentiles {
    samples: Vec<f64>,
    cap: usize,
    seen: u64,
    max: f64,
    state: u64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Summary {
    pub count: u64,
    pub p50: f64,
    pub p99: f64,
    pub max: f64,
}

impl Percentiles {
    pub fn new(cap: usize) -> Self {
        Percentiles {
            samples: Vec::with_capacity(cap.min(1 << 16)),
            cap: cap.max(1),
            seen: 0,
            max: 0.0,
            state: 0x9E37_79B9_7F4A_7C15,
        }
    }

    fn next_rand(&mut self) -> u64 {
        let mut x = self.state;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.state = x;
        x
    }

    pub fn add(&mut self, v: f64) {
        self.seen += 1;
        if v > self.max || self.seen == 1 {
            self.max = v;
        }
        if self.samples.len() < self.cap {
            self.samples.push(v);
        } else {
            let j = self.next_rand() % self.seen;
            if (j as usize) < self.cap {
                self.samples[j as usize] = v;
            }
        }
    }

    pub fn count(&self) -> u64 {
        self.seen
    }

    /// Nearest-rank percentile, `q` in 0..=1; 0 for no samples.
    pub fn quantile(&self, q: f64) -> f64 {
        self.quantiles([q])[0]
    }

    /// Several nearest-rank percentiles from one copy, each by selection (linear time, not a
    /// sort): the motion loop asks for its figures inside a tick, where sorting 8 192 samples
    /// four times cost about a millisecond.
    fn quantiles<const N: usize>(&self, qs: [f64; N]) -> [f64; N] {
        if self.samples.is_empty() {
            return [0.0; N];
        }
        let mut s = self.samples.clone();
        let n = s.len();
        qs.map(|q| {
            let rank = ((q.clamp(0.0, 1.0) * n as f64).ceil() as usize).clamp(1, n);
            *s.select_nth_unstable_by(rank - 1, f64::total_cmp).1
        })
    }

    pub fn summary(&self) -> Summary {
        let [p50, p99] = self.quantiles([0.5, 0.99]);
        Summary {
            count: self.seen,
            p50,
            p99,
            max: if self.seen == 0 { 0.0 } else { self.max },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_while_the_reservoir_has_room() {
        let mut p = Percentiles::new(1000);
        for v in 1..=100 {
            p.add(v as f64);
        }
        let s = p.summary();
        assert_eq!(s.count, 100);
        assert_eq!(s.p50, 50.0);
        assert_eq!(s.p99, 99.0);
        assert_eq!(s.max, 100.0);
    }

    #[test]
    fn a_full_reservoir_still_tracks_the_distribution_and_the_true_max() {
        let mut p = Percentiles::new(512);
        for v in 0..100_000 {
            p.add((v % 1000) as f64);
        }
        p.add(5000.0);
        let s = p.summary();
        assert_eq!(s.max, 5000.0);
        assert!((s.p50 - 500.0).abs() < 80.0, "p50 {}", s.p50);
        assert!(s.p99 > 900.0, "p99 {}", s.p99);
    }

    #[test]
    fn empty_is_zero() {
        assert_eq!(Percentiles::new(8).summary(), Summary::default());
    }
}
