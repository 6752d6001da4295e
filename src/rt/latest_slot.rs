//! A latest-value hand-off out of a real-time loop that never wakes another thread.
//!
//! Waking a parked thread from the motion loop (a tokio `watch`, an async channel) costs a futex
//! call and, on a VM, an inter-processor interrupt: measured on the 2-core development VM, a
//! `watch::send_replace` with its task parked took p50 13 µs, p99 163 µs, max 520 µs, against
//! 0.1 / 0.3 µs for storing under an uncontended lock. At 1 kHz that wake was most of the
//! daemon's tick (issue 14: work p50 16–28 µs, p99 124–205 µs while the brain itself took
//! 0.3 / 4 µs). So the loop only stores here, and the shell polls on its own clock.
//!
//! The writer never blocks: if the reader holds the slot at that instant the value is dropped and
//! counted; the writer's next value (one period later) supersedes it anyway. A reader preempted
//! while holding the lock therefore cannot stall the loop.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

#[derive(Debug, Default)]
pub struct LatestSlot<T> {
    value: Mutex<Option<T>>,
    busy: AtomicU64,
}

impl<T> LatestSlot<T> {
    pub fn new() -> Self {
        LatestSlot {
            value: Mutex::new(None),
            busy: AtomicU64::new(0),
        }
    }

    /// Replaces the held value; `false` (and counted) when the reader held the slot.
    pub fn put(&self, v: T) -> bool {
        match self.value.try_lock() {
            Ok(mut g) => {
                *g = Some(v);
                true
            }
            Err(_) => {
                self.busy.fetch_add(1, Ordering::Relaxed);
                false
            }
        }
    }

    /// The value put since the last take, if any.
    pub fn take(&self) -> Option<T> {
        self.value.lock().map_or(None, |mut g| g.take())
    }

    /// Values the writer dropped because the reader held the slot.
    pub fn busy(&self) -> u64 {
        self.busy.load(Ordering::Relaxed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reader_gets_only_the_latest_value_once() {
        let s = LatestSlot::new();
        assert_eq!(s.take(), None);
        assert!(s.put(1));
        assert!(s.put(2));
        assert_eq!(s.take(), Some(2));
        assert_eq!(s.take(), None, "taken values are gone");
        assert_eq!(s.busy(), 0);
    }

    #[test]
    fn a_writer_meeting_the_reader_drops_its_value_and_counts_it() {
        let s = LatestSlot::new();
        s.put(1);
        let held = s.value.lock().unwrap();
        assert!(!s.put(2), "the writer must not wait for the reader");
        assert_eq!(s.busy(), 1);
        drop(held);
        assert_eq!(s.take(), Some(1));
    }
}
