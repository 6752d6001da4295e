//! Each child's resident memory and open file descriptors, read from `/proc` every so often
//! while a match runs (`dynpush match --sample-s`), for the summary's `resources`.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use dynpush::summary::{ChildResources, ResourceSample};

/// A process's resident set (KiB, `VmRSS` of `/proc/PID/status`) and its open descriptors
/// (entries of `/proc/PID/fd`); `None` once it is gone.
pub fn look(pid: u32) -> Option<(u64, u64)> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let rss = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())?;
    let fds = std::fs::read_dir(format!("/proc/{pid}/fd")).ok()?.count() as u64;
    Some((rss, fds))
}

/// Samples kept per child name, one round every `every`.
pub struct Sampler {
    every: Duration,
    started: Instant,
    next: Instant,
    samples: BTreeMap<String, Vec<ResourceSample>>,
}

impl Sampler {
    pub fn new(every: Duration, started: Instant) -> Self {
        Sampler {
            every,
            started,
            next: Instant::now(),
            samples: BTreeMap::new(),
        }
    }

    /// A round of samples when one is due (`force`: now, whatever the time).
    pub fn maybe<'a>(&mut self, procs: impl Iterator<Item = (&'a str, u32)>, force: bool) {
        let now = Instant::now();
        if !force && now < self.next {
            return;
        }
        self.next = now + self.every;
        let t_s = now.duration_since(self.started).as_secs_f64();
        for (name, pid) in procs {
            if let Some((rss_kib, fds)) = look(pid) {
                self.samples
                    .entry(name.to_string())
                    .or_default()
                    .push(ResourceSample { t_s, rss_kib, fds });
            }
        }
    }

    /// Every child's samples, growth measured after `warmup_s`.
    pub fn finish(self, warmup_s: f64) -> Vec<ChildResources> {
        self.samples
            .into_iter()
            .map(|(name, s)| ChildResources::of(&name, s, warmup_s))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn this_process_can_be_looked_at_and_a_gone_one_cannot() {
        let (rss, fds) = look(std::process::id()).expect("our own /proc entry");
        assert!(rss > 0 && fds >= 3, "{rss} KiB, {fds} fds");
        // Above the kernel's pid_max (at most 2^22): never a live process.
        assert_eq!(look(u32::MAX - 1), None);
    }
}
