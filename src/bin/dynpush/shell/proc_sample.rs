//! Each child's resident memory and open file descriptors, read from `/proc` every so often
//! while a match runs (`dynpush match --sample-s`), for the summary's `resources`; and its
//! threads' time on and waiting for a core, from the kernel's scheduler statistics.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use dynpush::summary::{ChildResources, ResourceSample, ThreadCpu};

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

/// A process's threads grouped by name (`ThreadCpu::group_of`), from
/// `/proc/PID/task/TID/{comm,schedstat}`: `schedstat` holds the nanoseconds on a core, the
/// nanoseconds waiting runnable, and the count of times put on a core. Empty once it is gone
/// or where the kernel keeps no scheduler statistics.
pub fn threads(pid: u32) -> Vec<ThreadCpu> {
    let mut groups: BTreeMap<String, ThreadCpu> = BTreeMap::new();
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
        return Vec::new();
    };
    for task in tasks.flatten() {
        let dir = task.path();
        let (Ok(comm), Ok(stat)) = (
            std::fs::read_to_string(dir.join("comm")),
            std::fs::read_to_string(dir.join("schedstat")),
        ) else {
            continue; // the thread ended between the listing and the read
        };
        let f: Vec<u64> = stat
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        let [on_ns, wait_ns, slices] = f[..] else {
            continue;
        };
        let group = ThreadCpu::group_of(&comm);
        let thread = ThreadCpu {
            threads: 1,
            cpu_s: on_ns as f64 * 1e-9,
            run_wait_s: wait_ns as f64 * 1e-9,
            slices,
            ..ThreadCpu::none(group)
        };
        groups
            .entry(group.to_string())
            .or_insert_with(|| ThreadCpu::none(group))
            .add(&thread);
    }
    groups.into_values().collect()
}

/// Samples kept per child name, one round every `every`.
pub struct Sampler {
    every: Duration,
    started: Instant,
    next: Instant,
    samples: BTreeMap<String, Vec<ResourceSample>>,
    /// Each child's threads at its latest sample (a restarted child: its last process's).
    threads: BTreeMap<String, Vec<ThreadCpu>>,
}

impl Sampler {
    pub fn new(every: Duration, started: Instant) -> Self {
        Sampler {
            every,
            started,
            next: Instant::now(),
            samples: BTreeMap::new(),
            threads: BTreeMap::new(),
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
                let t = threads(pid);
                if !t.is_empty() {
                    self.threads.insert(name.to_string(), t);
                }
            }
        }
    }

    /// Every child's samples, growth measured after `warmup_s`. A child's threads are kept
    /// only if it was there for the last round (the match's end): one that ended by itself
    /// before (the sim of a drill) would otherwise show what it had used by some earlier round.
    pub fn finish(mut self, warmup_s: f64) -> Vec<ChildResources> {
        let last_round = self
            .samples
            .values()
            .filter_map(|s| s.last())
            .map(|s| s.t_s)
            .fold(f64::NEG_INFINITY, f64::max);
        self.samples
            .into_iter()
            .map(|(name, s)| {
                let at_end = s.last().is_some_and(|x| x.t_s == last_round);
                let t = self.threads.remove(&name).filter(|_| at_end);
                ChildResources::of(&name, s, warmup_s, t.unwrap_or_default())
            })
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
        assert!(threads(u32::MAX - 1).is_empty());
    }

    fn thread_cpu_s() -> f64 {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: a valid out-pointer to a timespec on this stack.
        unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    }

    #[test]
    fn a_child_gone_before_the_last_round_keeps_no_threads() {
        let mut s = Sampler::new(Duration::ZERO, Instant::now());
        let me = std::process::id();
        s.maybe([("early", me), ("late", me)].into_iter(), true);
        s.maybe(std::iter::once(("late", me)), true);
        let r = s.finish(0.0);
        let threads = |n: &str| &r.iter().find(|c| c.name == n).unwrap().threads;
        assert!(threads("early").is_empty(), "{r:?}");
        if std::path::Path::new("/proc/self/schedstat").exists() {
            assert!(!threads("late").is_empty(), "{r:?}");
        }
        assert_eq!(
            r.iter().find(|c| c.name == "early").unwrap().samples.len(),
            1
        );
    }

    #[test]
    fn a_thread_that_spins_shows_its_time_under_its_own_name() {
        if !std::path::Path::new("/proc/self/schedstat").exists() {
            eprintln!("skipped: this kernel keeps no scheduler statistics");
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
        let spinner = std::thread::Builder::new()
            .name("spinner-7".into())
            .spawn(move || {
                // Spin on this thread's own CPU clock, so a busy machine only makes it longer.
                let mut x = 0u64;
                while thread_cpu_s() < 0.03 {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
                }
                tx.send(x).unwrap();
                // Alive until looked at.
                let _ = done_rx.recv();
            })
            .unwrap();
        rx.recv().unwrap();
        let t = threads(std::process::id());
        done_tx.send(()).unwrap();
        spinner.join().unwrap();
        let g = t
            .iter()
            .find(|g| g.group == "spinner")
            .unwrap_or_else(|| panic!("no spinner group in {t:?}"));
        assert_eq!(g.threads, 1);
        assert!(g.cpu_s >= 0.03, "{g:?}");
        assert!(g.slices >= 1, "{g:?}");
    }
}
