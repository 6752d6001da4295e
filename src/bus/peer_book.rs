//! Who is on the team's multicast channel (issue 11): presence from the shares themselves (a
//! teammate silent for longer than its link explains is gone: N share periods on a clean link,
//! more on a lossy one, `LinkEstimate`), each robot id bound to the address it sends from, and
//! replays refused. Pure: the daemon's receive loop feeds it.
//!
//! MSL team channels (Tech United's comm, the Falcons' RtDB comm) identify a sender by the id in
//! its datagram; on one host every robot sends from 127.0.0.1, so the id is bound to the source
//! *port* too: a datagram claiming a live teammate's id from another socket is refused. A robot
//! that restarts gets a new socket: once its old binding fell silent, the new one takes over —
//! or at once on a keyed team, where only a teammate can seal a share: a new socket whose first
//! share counts from the start again and is stamped after the old life's last is the robot
//! restarted (a genuine frame captured and sent again is older, and still refused), and the
//! binding follows the newest frames, so a relay heard before the robot itself cannot hold it.

use std::collections::BTreeMap;
use std::net::SocketAddr;

use dynpush_proto::RobotId;
use serde::Serialize;

use super::LinkEstimate;
use crate::clock::Micros;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Peer {
    source: SocketAddr,
    last_seq: u32,
    last_stamp_us: u64,
    heard_us: Micros,
    /// Heard within the silence limit. A peer that left is remembered (its socket above all),
    /// so its return tells a healed link (same socket) from a restart (a new one).
    present: bool,
    /// Its shares' loss as measured from sequence gaps (kept across a restart: same link).
    link: LinkEstimate,
}

/// Why a datagram was not taken; each is a counter in `status`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refused {
    /// Our own datagram, looped back by the group (not an error; not counted).
    Own,
    /// A live teammate's id from another source address.
    SourceMismatch,
    /// A sequence number and stamp not newer than the last taken: a duplicate or a replay.
    Replayed,
}

impl Refused {
    pub fn kind(self) -> &'static str {
        match self {
            Refused::Own => "own",
            Refused::SourceMismatch => "source_mismatch",
            Refused::Replayed => "replayed",
        }
    }
}

/// A change in who is present.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Presence {
    Joined(RobotId),
    /// Back from a new socket: the robot restarted, its sequence numbers begin again.
    Restarted(RobotId),
    Left(RobotId),
}

#[derive(Debug, Clone)]
pub struct PeerBook {
    own: RobotId,
    period_us: Micros,
    /// The shortest silence that means gone, in share periods (the limit on a clean link).
    floor_periods: u32,
    /// The team's frames are sealed with its key (`proto::seal`): nobody else can make one.
    sealed: bool,
    peers: BTreeMap<RobotId, Peer>,
}

impl PeerBook {
    /// `own`: this robot's id; a teammate is gone after `silent_periods` share periods of
    /// `period_us` without a datagram on a clean link, after as many as its measured loss makes
    /// a chance silence unlikely on a lossy one (`LinkEstimate::silence_periods`).
    pub fn new(own: RobotId, period_us: Micros, silent_periods: u32) -> Self {
        PeerBook {
            own,
            period_us,
            floor_periods: silent_periods.max(1),
            sealed: false,
            peers: BTreeMap::new(),
        }
    }

    /// Every datagram that reaches the book was sealed with the team's key and checked.
    pub fn sealed(mut self, sealed: bool) -> Self {
        self.sealed = sealed;
        self
    }

    fn silence_us(&self, p: &Peer) -> Micros {
        self.period_us * Micros::from(p.link.silence_periods(self.floor_periods))
    }

    /// Each teammate's silence limit now, in microseconds.
    pub fn give_up_us(&self) -> BTreeMap<RobotId, Micros> {
        self.peers
            .iter()
            .map(|(id, p)| (*id, self.silence_us(p)))
            .collect()
    }

    /// A well-formed datagram from `id` (sequence `seq`, envelope stamp `stamp_us`) arrived
    /// from `source` at `now`: taken (with `Joined` when it is new or back), or refused.
    pub fn admit(
        &mut self,
        id: RobotId,
        seq: u32,
        stamp_us: u64,
        source: SocketAddr,
        now: Micros,
    ) -> Result<Option<Presence>, Refused> {
        if id == self.own {
            return Err(Refused::Own);
        }
        let fresh = |link| Peer {
            source,
            last_seq: seq,
            last_stamp_us: stamp_us,
            heard_us: now,
            present: true,
            link,
        };
        let Some(old) = self.peers.get(&id) else {
            self.peers.insert(id, fresh(LinkEstimate::default()));
            return Ok(Some(Presence::Joined(id)));
        };
        let alive = old.present && now.saturating_sub(old.heard_us) <= self.silence_us(old);
        let p = self.peers.get_mut(&id).expect("looked up above");
        // Only a teammate seals. On a keyed team a frame newer than any taken (sequence and
        // stamp) is the robot's own wherever it comes from, so the binding follows the robot's
        // newest frames: a copy relayed by someone who heard the robot before we did cannot
        // keep it. A new socket counting from the start again with a newer stamp is the
        // robot's new life, taken without waiting for the old one's silence.
        let newest = seq > p.last_seq && stamp_us > p.last_stamp_us;
        if p.source != source && !(self.sealed && newest && alive) {
            let restarted = self.sealed && seq < p.last_seq && stamp_us > p.last_stamp_us;
            if alive && !restarted {
                return Err(Refused::SourceMismatch);
            }
            // A new life stamps its shares later than the old one's last (the team clock goes
            // on); an older stamp is an old frame sent again from elsewhere once the robot fell
            // silent — with sealed frames, the one thing a stranger can still try.
            if stamp_us <= p.last_stamp_us {
                return Err(Refused::Replayed);
            }
            // A new life (the robot restarted): its sequence starts over.
            *p = fresh(p.link);
            return Ok(Some(Presence::Restarted(id)));
        }
        if seq <= p.last_seq && stamp_us <= p.last_stamp_us {
            return Err(Refused::Replayed);
        }
        let back = !alive;
        // A silence that outlasted the limit was the teammate gone (a partition, a freeze),
        // not loss: learnt, it would make every later give-up as slow as the cap.
        if seq > p.last_seq && alive {
            p.link.observe(seq - p.last_seq - 1);
        }
        *p = Peer {
            last_seq: seq.max(p.last_seq),
            last_stamp_us: stamp_us.max(p.last_stamp_us),
            ..fresh(p.link)
        };
        Ok(back.then_some(Presence::Joined(id)))
    }

    /// Teammates that fell silent since the last call: gone now (they rejoin with their next
    /// datagram).
    pub fn expire(&mut self, now: Micros) -> Vec<Presence> {
        let (period, floor) = (self.period_us, self.floor_periods);
        let mut gone = Vec::new();
        for (id, p) in self.peers.iter_mut() {
            let silence = period * Micros::from(p.link.silence_periods(floor));
            if p.present && now.saturating_sub(p.heard_us) > silence {
                p.present = false;
                gone.push(Presence::Left(*id));
            }
        }
        gone
    }

    /// The teammates present now.
    pub fn present(&self) -> Vec<RobotId> {
        self.peers
            .iter()
            .filter(|(_, p)| p.present)
            .map(|(id, _)| *id)
            .collect()
    }
}

/// The team channel's own counters, for `status`.
#[derive(Debug, Clone, Default, Serialize, serde::Deserialize, PartialEq, schemars::JsonSchema)]
pub struct ChannelCounters {
    pub datagrams_in: u64,
    pub datagrams_out: u64,
    pub bytes_in: u64,
    pub bytes_out: u64,
    pub joins: u64,
    pub leaves: u64,
    pub send_errors: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Micros = 1_000;

    fn at(port: u16) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, 1], port))
    }

    #[test]
    fn a_teammate_joins_with_its_first_share_and_leaves_after_n_silent_periods() {
        let mut b = PeerBook::new(1, 100 * MS, 3);
        assert_eq!(
            b.admit(2, 0, 10, at(5000), 0),
            Ok(Some(Presence::Joined(2)))
        );
        assert_eq!(b.admit(2, 1, 20, at(5000), 100 * MS), Ok(None));
        assert!(b.expire(400 * MS).is_empty());
        assert_eq!(b.expire(401 * MS), vec![Presence::Left(2)]);
        assert!(b.present().is_empty());
        assert!(b.expire(402 * MS).is_empty(), "it left once");
        // Back with its next datagram on the same socket (a healed link): joined again.
        assert_eq!(
            b.admit(2, 2, 30, at(5000), 500 * MS),
            Ok(Some(Presence::Joined(2)))
        );
        assert_eq!(b.present(), vec![2]);
        // Gone again, then back from a new socket: a restart, whose sequence starts over.
        assert_eq!(b.expire(900 * MS), vec![Presence::Left(2)]);
        assert_eq!(
            b.admit(2, 0, 40, at(6000), 950 * MS),
            Ok(Some(Presence::Restarted(2)))
        );
    }

    #[test]
    fn own_datagrams_replays_and_impostors_are_refused() {
        let mut b = PeerBook::new(1, 100 * MS, 3);
        assert_eq!(b.admit(1, 0, 10, at(5000), 0), Err(Refused::Own));
        b.admit(2, 5, 50, at(5000), 0).unwrap();
        assert_eq!(b.admit(2, 5, 50, at(5000), MS), Err(Refused::Replayed));
        assert_eq!(b.admit(2, 3, 30, at(5000), MS), Err(Refused::Replayed));
        assert_eq!(
            b.admit(2, 6, 60, at(6000), MS),
            Err(Refused::SourceMismatch)
        );
        // The real next one is taken.
        assert_eq!(b.admit(2, 6, 60, at(5000), 2 * MS), Ok(None));
    }

    #[test]
    fn a_restarted_robot_takes_over_its_id_once_the_old_socket_fell_silent() {
        let mut b = PeerBook::new(1, 100 * MS, 3);
        b.admit(3, 900, 9_000, at(5000), 0).unwrap();
        // Restarted: new socket, sequence from 0. While the old one is fresh: refused.
        assert_eq!(
            b.admit(3, 0, 9_100, at(7000), 100 * MS),
            Err(Refused::SourceMismatch)
        );
        assert_eq!(
            b.admit(3, 1, 9_500, at(7000), 301 * MS),
            Ok(Some(Presence::Restarted(3)))
        );
        assert_eq!(b.admit(3, 2, 9_600, at(7000), 400 * MS), Ok(None));
    }

    #[test]
    fn on_a_keyed_team_a_restart_is_taken_at_once_and_a_captured_frame_is_not() {
        let mut b = PeerBook::new(1, 100 * MS, 3).sealed(true);
        b.admit(3, 899, 8_900, at(5000), 0).unwrap();
        b.admit(3, 900, 9_000, at(5000), 10 * MS).unwrap();
        // A genuine frame caught earlier, sent from elsewhere while A3 lives: older stamp.
        assert_eq!(
            b.admit(3, 899, 8_900, at(9000), 50 * MS),
            Err(Refused::SourceMismatch)
        );
        // A copy of A3's next frame that reached us before the original (someone heard A3
        // first and relayed it): its content is A3's own, and it is taken; the original, when
        // it comes, is the duplicate.
        assert_eq!(b.admit(3, 901, 9_100, at(9000), 60 * MS), Ok(None));
        assert_eq!(
            b.admit(3, 901, 9_100, at(5000), 61 * MS),
            Err(Refused::SourceMismatch)
        );
        // A3's next frame from its own socket takes the binding back; the relay's copy of it
        // is refused.
        assert_eq!(b.admit(3, 902, 9_120, at(5000), 62 * MS), Ok(None));
        assert_eq!(
            b.admit(3, 902, 9_120, at(9000), 63 * MS),
            Err(Refused::SourceMismatch)
        );
        // The restarted process: new socket, sequence from 0, stamped later. Taken at once.
        assert_eq!(
            b.admit(3, 0, 9_150, at(7000), 70 * MS),
            Ok(Some(Presence::Restarted(3)))
        );
        // And the old life's frames are the stranger's now.
        assert_eq!(
            b.admit(3, 902, 9_120, at(5000), 80 * MS),
            Err(Refused::SourceMismatch)
        );
    }

    #[test]
    fn on_a_keyed_team_a_teammate_first_heard_through_a_relay_is_bound_to_its_own_socket() {
        // A4 starts after A2 and first hears A2 by a stranger's copy of A2's sealed share.
        let mut b = PeerBook::new(4, 100 * MS, 10).sealed(true);
        let (relay, a2) = (at(9000), at(5002));
        assert_eq!(
            b.admit(2, 40, 4_000, relay, 0),
            Ok(Some(Presence::Joined(2)))
        );
        // A2's next share from its own socket is newer than anything taken: A2's, taken.
        for k in 41..60u32 {
            let t = Micros::from(k - 40) * 100 * MS;
            assert_eq!(b.admit(2, k, 4_000 + u64::from(k), a2, t), Ok(None), "{k}");
            // The relay's copy of each, a moment later, is refused.
            assert_eq!(
                b.admit(2, k, 4_000 + u64::from(k), relay, t + MS),
                Err(Refused::SourceMismatch)
            );
        }
    }

    #[test]
    fn a_partition_teaches_the_link_nothing_and_the_next_give_up_is_as_quick() {
        let mut b = PeerBook::new(1, 100 * MS, 10);
        for k in 0..50u32 {
            b.admit(2, k, u64::from(k), at(5002), Micros::from(k) * 100 * MS)
                .unwrap();
        }
        // Cut off for 3 s: given up after 1 s, back when the link heals.
        assert_eq!(b.expire(6_000 * MS), vec![Presence::Left(2)]);
        assert_eq!(
            b.admit(2, 80, 80, at(5002), 8_000 * MS),
            Ok(Some(Presence::Joined(2)))
        );
        assert_eq!(b.give_up_us()[&2], 1_000 * MS);
    }

    #[test]
    fn an_old_frame_from_a_new_socket_after_the_robot_fell_silent_is_a_replay() {
        let mut b = PeerBook::new(1, 100 * MS, 3);
        b.admit(4, 10, 5_000, at(5000), 0).unwrap();
        b.admit(4, 11, 5_100, at(5000), 100 * MS).unwrap();
        assert_eq!(b.expire(500 * MS), vec![Presence::Left(4)]);
        // Someone who kept A4's earlier frames sends one again from their own socket.
        assert_eq!(
            b.admit(4, 10, 5_000, at(9000), 600 * MS),
            Err(Refused::Replayed)
        );
        assert!(b.present().is_empty());
        // The robot's own new life, stamped later, is taken.
        assert_eq!(
            b.admit(4, 0, 600_000, at(7000), 600 * MS),
            Ok(Some(Presence::Restarted(4)))
        );
    }

    #[test]
    fn on_a_lossy_link_a_teammate_is_given_up_later_and_on_a_clean_one_at_the_floor() {
        let mut b = PeerBook::new(1, 100 * MS, 10);
        let mut rng = crate::rng::SimRng::new(7, crate::rng::Stream::Team, 0);
        // A2 gets every share through, A3 half of them (independently): 300 periods.
        let mut a3_last = 0;
        for k in 0..300u32 {
            let t = Micros::from(k) * 100 * MS;
            b.admit(2, k, t + 1, at(5002), t).unwrap();
            if rng.uniform() < 0.5 {
                b.admit(3, k, t + 1, at(5003), t).unwrap();
                a3_last = t;
            }
        }
        let limits = b.give_up_us();
        assert_eq!(limits[&2], 1_000 * MS, "clean: the floor");
        assert!(limits[&3] >= 1_400 * MS, "{limits:?}");
        // 1.2 s after both were last heard: the clean one is gone, the lossy one is not yet.
        let last = 299 * 100 * MS;
        assert_eq!(b.expire(last + 1_200 * MS), vec![Presence::Left(2)]);
        assert_eq!(b.present(), vec![3]);
        assert_eq!(
            b.expire(a3_last + limits[&3] + MS),
            vec![Presence::Left(3)],
            "gone for good after its own limit"
        );
    }
}
