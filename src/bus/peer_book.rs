//! Who is on the team's multicast channel (issue 11): presence from the shares themselves (a
//! teammate silent for N share periods is gone), each robot id bound to the address it sends
//! from, and replays refused. Pure: the daemon's receive loop feeds it.
//!
//! MSL team channels (Tech United's comm, the Falcons' RtDB comm) identify a sender by the id in
//! its datagram; on one host every robot sends from 127.0.0.1, so the id is bound to the source
//! *port* too: a datagram claiming a live teammate's id from another socket is refused. A robot
//! that restarts gets a new socket: once its old binding fell silent, the new one takes over.

use std::collections::BTreeMap;
use std::net::SocketAddr;

use dynpush_proto::RobotId;
use serde::Serialize;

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
    /// How long a silent teammate counts as present.
    silence_us: Micros,
    peers: BTreeMap<RobotId, Peer>,
}

impl PeerBook {
    /// `own`: this robot's id; a teammate is gone after `silent_periods` share periods of
    /// `period_us` without a datagram.
    pub fn new(own: RobotId, period_us: Micros, silent_periods: u32) -> Self {
        PeerBook {
            own,
            silence_us: period_us * Micros::from(silent_periods.max(1)),
            peers: BTreeMap::new(),
        }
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
        let fresh = Peer {
            source,
            last_seq: seq,
            last_stamp_us: stamp_us,
            heard_us: now,
            present: true,
        };
        let Some(p) = self.peers.get_mut(&id) else {
            self.peers.insert(id, fresh);
            return Ok(Some(Presence::Joined(id)));
        };
        let alive = p.present && now.saturating_sub(p.heard_us) <= self.silence_us;
        if p.source != source {
            if alive {
                return Err(Refused::SourceMismatch);
            }
            // A new life (the robot restarted): its sequence starts over.
            *p = fresh;
            return Ok(Some(Presence::Restarted(id)));
        }
        if seq <= p.last_seq && stamp_us <= p.last_stamp_us {
            return Err(Refused::Replayed);
        }
        let back = !alive;
        *p = Peer {
            last_seq: seq.max(p.last_seq),
            last_stamp_us: stamp_us.max(p.last_stamp_us),
            ..fresh
        };
        Ok(back.then_some(Presence::Joined(id)))
    }

    /// Teammates that fell silent since the last call: gone now (they rejoin with their next
    /// datagram).
    pub fn expire(&mut self, now: Micros) -> Vec<Presence> {
        let silence = self.silence_us;
        let mut gone = Vec::new();
        for (id, p) in self.peers.iter_mut() {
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
}
