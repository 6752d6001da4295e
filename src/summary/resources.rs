//! What each process of a match held over time: its resident memory and open file descriptors,
//! sampled while it runs (`dynpush match --sample-s`), and how much they grew once it had
//! settled. A long match (issue 32's 30-minute game) is where a leak shows: a buffer that is
//! never trimmed, a socket per reconnect that is never closed.
//!
//! And where the CPU went: each process's threads, grouped by name, with the time they ran and
//! the time they waited runnable for a core (the kernel's `schedstat`). On two cores a motion
//! loop that wakes late is either doing too much in its tick or queued behind other threads;
//! the run-queue wait per wake-up tells which.

use std::collections::BTreeMap;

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
    /// Its threads by name at the match's end (empty where `/proc` has no `schedstat`, or
    /// for a child that ended before).
    #[serde(default)]
    pub threads: Vec<ThreadCpu>,
}

/// The threads of one process sharing a name (trailing digits dropped: zenoh's `rx-0`, `rx-1`
/// are one group `rx`), summed from `/proc/PID/task/TID/schedstat` at one moment. Threads that
/// ended before it are not in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ThreadCpu {
    pub group: String,
    pub threads: u32,
    /// Seconds on a core.
    pub cpu_s: f64,
    /// Seconds runnable but waiting for a core.
    pub run_wait_s: f64,
    /// Times they were put on a core (about one per wake-up for a loop that sleeps each tick).
    pub slices: u64,
}

impl ThreadCpu {
    /// An empty group of that name.
    pub fn none(group: &str) -> Self {
        ThreadCpu {
            group: group.to_string(),
            threads: 0,
            cpu_s: 0.0,
            run_wait_s: 0.0,
            slices: 0,
        }
    }

    /// `other`'s threads counted in this group too.
    pub fn add(&mut self, other: &ThreadCpu) {
        self.threads += other.threads;
        self.cpu_s += other.cpu_s;
        self.run_wait_s += other.run_wait_s;
        self.slices += other.slices;
    }

    /// The run-queue wait per time on a core, in microseconds: what a sleeping loop loses to
    /// the other threads at each wake-up.
    pub fn wait_per_slice_us(&self) -> f64 {
        1e6 * self.run_wait_s / self.slices.max(1) as f64
    }

    /// The group a thread's name belongs to: the name without its trailing digits and the
    /// separator before them.
    pub fn group_of(comm: &str) -> &str {
        let c = comm.trim();
        let stem = c.trim_end_matches(|ch: char| ch.is_ascii_digit());
        let stem = stem.trim_end_matches(['-', '_', ' ', '#']);
        if stem.is_empty() {
            c
        } else {
            stem
        }
    }
}

impl ChildResources {
    /// `samples` of `name`, growth measured from the first sample at or after `warmup_s`.
    pub fn of(
        name: &str,
        samples: Vec<ResourceSample>,
        warmup_s: f64,
        threads: Vec<ThreadCpu>,
    ) -> Self {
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
            threads,
        }
    }
}

/// The CPU seconds of every child's threads summed by kind of child: the children named in
/// `robots` are `robots`; the others go by their name up to a `-` (`basestation-A` and
/// `basestation-B` are both `basestation`).
pub fn cpu_by_kind(res: &[ChildResources], robots: &[&str]) -> BTreeMap<String, f64> {
    let mut by = BTreeMap::new();
    for c in res {
        let kind = if robots.contains(&c.name.as_str()) {
            "robots".to_string()
        } else {
            c.name.split('-').next().unwrap_or(&c.name).to_string()
        };
        *by.entry(kind).or_insert(0.0) += c.threads.iter().map(|t| t.cpu_s).sum::<f64>();
    }
    by
}

/// One thread group summed over every child that has it; `None` where no child has it.
pub fn group_total(res: &[ChildResources], group: &str) -> Option<ThreadCpu> {
    let mut total = ThreadCpu::none(group);
    for t in res.iter().flat_map(|c| &c.threads) {
        if t.group == group {
            total.add(t);
        }
    }
    (total.threads > 0).then_some(total)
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
            vec![],
        );
        assert!((c.rss_growth.unwrap() - 0.025).abs() < 1e-12, "{c:?}");
        assert_eq!(c.fd_growth, Some(1));
    }

    #[test]
    fn without_two_settled_samples_there_is_no_growth_to_tell() {
        let c = ChildResources::of(
            "sim",
            vec![at(0.0, 1_000, 10), at(130.0, 2_000, 10)],
            120.0,
            vec![],
        );
        assert_eq!((c.rss_growth, c.fd_growth), (None, None));
    }

    #[test]
    fn thread_names_group_without_their_numbers() {
        assert_eq!(ThreadCpu::group_of("rx-0"), "rx");
        assert_eq!(ThreadCpu::group_of("rx-12"), "rx");
        assert_eq!(ThreadCpu::group_of("tokio-runtime-w"), "tokio-runtime-w");
        assert_eq!(ThreadCpu::group_of("motion"), "motion");
        assert_eq!(ThreadCpu::group_of("worker 3"), "worker");
        // A name of digits only stays itself rather than becoming nothing.
        assert_eq!(ThreadCpu::group_of("42"), "42");
    }

    #[test]
    fn wait_per_slice_is_the_mean_wait_per_time_on_a_core() {
        let t = ThreadCpu {
            group: "motion".into(),
            threads: 1,
            cpu_s: 1.0,
            run_wait_s: 0.3,
            slices: 1_000,
        };
        assert!((t.wait_per_slice_us() - 300.0).abs() < 1e-9);
        let idle = ThreadCpu {
            slices: 0,
            run_wait_s: 0.0,
            ..t
        };
        assert_eq!(idle.wait_per_slice_us(), 0.0);
    }

    #[test]
    fn cpu_sums_by_kind_of_child_and_a_group_across_children() {
        let t = |group: &str, cpu_s: f64, run_wait_s: f64, slices: u64| ThreadCpu {
            group: group.into(),
            threads: 1,
            cpu_s,
            run_wait_s,
            slices,
        };
        let child = |name: &str, threads: Vec<ThreadCpu>| {
            ChildResources::of(name, vec![at(0.0, 1, 1)], 0.0, threads)
        };
        let res = vec![
            child(
                "A1",
                vec![t("motion", 2.0, 0.1, 1_000), t("rx", 1.0, 0.0, 5)],
            ),
            child("B1", vec![t("motion", 3.0, 0.3, 1_000)]),
            child("sim", vec![t("world", 4.0, 0.0, 10)]),
            child("basestation-A", vec![t("rx", 0.5, 0.0, 10)]),
            child("basestation-B", vec![t("rx", 0.25, 0.0, 10)]),
        ];
        let by = cpu_by_kind(&res, &["A1", "B1"]);
        assert_eq!(by.get("robots"), Some(&6.0));
        assert_eq!(by.get("sim"), Some(&4.0));
        assert_eq!(by.get("basestation"), Some(&0.75));
        let motion = group_total(&res, "motion").unwrap();
        assert_eq!((motion.threads, motion.cpu_s), (2, 5.0));
        let wait_us = motion.wait_per_slice_us();
        assert!((wait_us - 200.0).abs() < 1e-9, "{wait_us}");
        assert_eq!(group_total(&res, "nothing"), None);
    }
}
