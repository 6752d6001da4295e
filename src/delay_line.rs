//! "Deliver what is due, in order": sensor frames with their latency, team shares with the
//! channel's delay, the sim server's outgoing frames. Items come out by due time; items due at
//! the same time come out in the order they went in, so a run is the same whatever the heap does.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::clock::Micros;

#[derive(Debug, Clone)]
struct Entry<T> {
    due_us: Micros,
    seq: u64,
    item: T,
}

impl<T> PartialEq for Entry<T> {
    fn eq(&self, other: &Self) -> bool {
        (self.due_us, self.seq) == (other.due_us, other.seq)
    }
}

impl<T> Eq for Entry<T> {}

impl<T> PartialOrd for Entry<T> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl<T> Ord for Entry<T> {
    // BinaryHeap is a max-heap: the earliest (due, seq) must compare greatest.
    fn cmp(&self, other: &Self) -> Ordering {
        (other.due_us, other.seq).cmp(&(self.due_us, self.seq))
    }
}

#[derive(Debug, Clone)]
pub struct DelayLine<T> {
    heap: BinaryHeap<Entry<T>>,
    next_seq: u64,
}

impl<T> Default for DelayLine<T> {
    fn default() -> Self {
        DelayLine {
            heap: BinaryHeap::new(),
            next_seq: 0,
        }
    }
}

impl<T> DelayLine<T> {
    pub fn push(&mut self, due_us: Micros, item: T) {
        self.heap.push(Entry {
            due_us,
            seq: self.next_seq,
            item,
        });
        self.next_seq += 1;
    }

    /// The next item due by `now`, with its due time.
    pub fn pop_due(&mut self, now: Micros) -> Option<(Micros, T)> {
        if self.heap.peek()?.due_us > now {
            return None;
        }
        self.heap.pop().map(|e| (e.due_us, e.item))
    }

    /// Every item due by `now`, in order, handed to `f`.
    pub fn deliver(&mut self, now: Micros, mut f: impl FnMut(T)) {
        while let Some((_, item)) = self.pop_due(now) {
            f(item);
        }
    }

    pub fn len(&self) -> usize {
        self.heap.len()
    }

    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn due_items_come_out_by_time_then_by_arrival() {
        let mut d = DelayLine::default();
        d.push(30, "c");
        d.push(10, "a1");
        d.push(20, "b");
        d.push(10, "a2");
        d.push(50, "late");
        let mut got = vec![];
        d.deliver(30, |x| got.push(x));
        assert_eq!(got, ["a1", "a2", "b", "c"]);
        assert_eq!(d.len(), 1);
        assert_eq!(d.pop_due(49), None);
        assert_eq!(d.pop_due(50), Some((50, "late")));
        assert!(d.is_empty());
    }
}
