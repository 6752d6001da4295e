//! What each process of a match held over time: its resident memory and open file descriptors,
//! sampled while it runs (`dynpush match --sample-s`), and how much they grew once it had
//! settled. A long match (issue 32's 30-minute game) is where a leak shows: a buffer that is
//! never trimmed, a socket per reconnect that is never closed.

use serde::{Deserialize, Serialize};

/// One look at a process.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ResourceSample {
    /// Seconds since the match started.
    pub t_s: f64,
    pub rss_kib: u64,
    pub fds: u64,
}

/// A process's samples and its growth after the warm-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ChildResources {
    pub name: String,
    pub samples: Vec<ResourceSample>,
    /// The largest sample after the warm-up against the first one after it, as a fraction
    /// (0.03: 3 % more); `None` without two samples after the warm-up.
    pub rss_growth: Option<f64>,
    /// Likewise for open file descriptors, as a count.
    pub fd_growth: Option<i64>,
}

impl ChildResources {
    /// `samples` of `name`, growth measured from the first sample at or after `warmup_s`.
    pub fn of(name: &str, samples: Vec<ResourceSample>, warmup_s: f64) -> Self {
        let settled: Vec<&ResourceSample> = samples.iter().filter(|s| s.t_s >= warmup_s).collect();
        let (rss_growth, fd_growth) = match settled.split_first() {
            Some((first, rest)) if !rest.is_empty() => {
                let rss = rest
                    .iter()
                    .map(|s| s.rss_kib)
                    .max()
                    .unwrap_or(first.rss_kib);
                let fds = rest.iter().map(|s| s.fds).max().unwrap_or(first.fds);
                (
                    Some(rss as f64 / first.rss_kib.max(1) as f64 - 1.0),
                    Some(fds as i64 - first.fds as i64),
                )
            }
            _ => (None, None),
        };
        ChildResources {
            name: name.to_string(),
            samples,
            rss_growth,
            fd_growth,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(t_s: f64, rss_kib: u64, fds: u64) -> ResourceSample {
        ResourceSample { t_s, rss_kib, fds }
    }

    #[test]
    fn growth_counts_from_the_first_settled_sample_to_the_largest_after_it() {
        let c = ChildResources::of(
            "robot-A1",
            vec![
                at(0.0, 1_000, 10),
                at(60.0, 20_000, 30),
                at(120.0, 40_000, 31),
                at(180.0, 41_000, 31),
                at(240.0, 40_500, 32),
            ],
            120.0,
        );
        assert!((c.rss_growth.unwrap() - 0.025).abs() < 1e-12, "{c:?}");
        assert_eq!(c.fd_growth, Some(1));
    }

    #[test]
    fn without_two_settled_samples_there_is_no_growth_to_tell() {
        let c = ChildResources::of("sim", vec![at(0.0, 1_000, 10), at(130.0, 2_000, 10)], 120.0);
        assert_eq!((c.rss_growth, c.fd_growth), (None, None));
    }
}
