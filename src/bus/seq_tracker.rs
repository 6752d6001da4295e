//! Loss and latency per peer from envelope sequence numbers and stamps (docs/src/architecture/worldmodel.md: "every
//! message carries a sequence number so loss is counted per peer"). A gap in the sequence is
//! frames lost; a sequence number at or below the last one is a late (reordered) or duplicate
//! frame, counted but not taken as loss.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::rt::Percentiles;

#[derive(Debug, Clone)]
struct Peer {
    last_seq: u32,
    /// The next frame starts a new sequence (the sender restarted).
    new_life: bool,
    received: u64,
    lost: u64,
    reordered: u64,
    latency_ms: Percentiles,
}

#[derive(Debug, Clone, Default)]
pub struct SeqTracker {
    peers: BTreeMap<String, Peer>,
}

#[derive(Debug, Clone, Serialize, serde::Deserialize, PartialEq, schemars::JsonSchema)]
pub struct PeerStats {
    pub peer: String,
    pub received: u64,
    pub lost: u64,
    pub reordered: u64,
    pub loss_rate: f64,
    pub latency_p50_ms: f64,
    pub latency_p99_ms: f64,
}

impl SeqTracker {
    /// A frame `seq` from `peer`, stamped by the sender `latency_ms` before it arrived. Returns
    /// false for a frame that is not newer than the last one taken (the caller may drop it).
    pub fn observe(&mut self, peer: &str, seq: u32, latency_ms: f64) -> bool {
        let Some(p) = self.peers.get_mut(peer) else {
            let mut latency = Percentiles::new(4096);
            latency.add(latency_ms);
            self.peers.insert(
                peer.to_string(),
                Peer {
                    last_seq: seq,
                    new_life: false,
                    received: 1,
                    lost: 0,
                    reordered: 0,
                    latency_ms: latency,
                },
            );
            return true;
        };
        p.received += 1;
        p.latency_ms.add(latency_ms);
        if std::mem::take(&mut p.new_life) {
            p.last_seq = seq;
            return true;
        }
        if seq <= p.last_seq {
            // A restarted sender starts again from 0: a big step back is a new life, not a
            // reordering.
            if p.last_seq - seq > 1000 {
                p.last_seq = seq;
                return true;
            }
            p.reordered += 1;
            // A late frame fills a gap counted as lost before.
            p.lost = p.lost.saturating_sub(1);
            return false;
        }
        p.lost += u64::from(seq - p.last_seq - 1);
        p.last_seq = seq;
        true
    }

    /// `peer` started a new life (restarted; its sequence begins again): its next frame is
    /// the new base, neither loss nor a reordering. Counts so far are kept.
    pub fn new_life(&mut self, peer: &str) {
        if let Some(p) = self.peers.get_mut(peer) {
            p.new_life = true;
        }
    }

    pub fn stats(&self) -> Vec<PeerStats> {
        self.peers
            .iter()
            .map(|(name, p)| {
                let expected = p.received + p.lost;
                PeerStats {
                    peer: name.clone(),
                    received: p.received,
                    lost: p.lost,
                    reordered: p.reordered,
                    loss_rate: if expected == 0 {
                        0.0
                    } else {
                        p.lost as f64 / expected as f64
                    },
                    latency_p50_ms: p.latency_ms.quantile(0.5),
                    latency_p99_ms: p.latency_ms.quantile(0.99),
                }
            })
            .collect()
    }

    /// Sums over peers: (received, lost).
    pub fn totals(&self) -> (u64, u64) {
        self.peers
            .values()
            .fold((0, 0), |(r, l), p| (r + p.received, l + p.lost))
    }

    /// Latency percentiles over every peer's frames.
    pub fn latency_all_ms(&self) -> (f64, f64) {
        let mut all = Percentiles::new(1 << 14);
        for p in self.peers.values() {
            // Each peer's reservoir stands for its frames; merging reservoirs of similar sizes
            // keeps the percentiles honest enough for a status line.
            for q in [0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 1.0] {
                all.add(p.latency_ms.quantile(q));
            }
        }
        (all.quantile(0.5), all.quantile(0.99))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_are_lost_frames_per_peer() {
        let mut t = SeqTracker::default();
        for s in [0, 1, 2, 5, 6, 10] {
            assert!(t.observe("A1", s, 1.0));
        }
        for s in 0..4 {
            t.observe("A3", s, 2.0);
        }
        let st = t.stats();
        assert_eq!(st[0].peer, "A1");
        assert_eq!(st[0].received, 6);
        assert_eq!(st[0].lost, 2 + 3);
        assert!((st[0].loss_rate - 5.0 / 11.0).abs() < 1e-12);
        assert_eq!(st[1].lost, 0);
        assert_eq!(t.totals(), (10, 5));
    }

    #[test]
    fn a_late_frame_is_reordered_not_lost_and_is_refused() {
        let mut t = SeqTracker::default();
        t.observe("A1", 0, 1.0);
        t.observe("A1", 2, 1.0);
        assert!(!t.observe("A1", 1, 30.0));
        let st = &t.stats()[0];
        assert_eq!((st.received, st.lost, st.reordered), (3, 0, 1));
    }

    #[test]
    fn a_restarted_sender_is_a_new_life() {
        let mut t = SeqTracker::default();
        t.observe("A1", 5000, 1.0);
        assert!(t.observe("A1", 0, 1.0));
        assert!(t.observe("A1", 1, 1.0));
        assert_eq!(t.stats()[0].lost, 0);
    }
}
