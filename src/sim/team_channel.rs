//! The team channel in the lab: every share goes to every teammate, each copy lost with
//! probability `loss` and delivered `latency` later (seeded), as the multicast team bus would.

use dynpush_proto::team::TeamShare;
use dynpush_proto::{RobotId, Team};

use crate::clock::Micros;
use crate::rng::{SimRng, Stream};

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChannelFaults {
    /// Fraction of copies dropped, 0..=1.
    pub loss: f64,
    /// Fixed delay of every copy.
    pub latency_us: Micros,
    /// Extra uniform random delay on top (0 for none).
    pub jitter_us: Micros,
}

#[derive(Debug, Clone)]
struct InFlight {
    deliver_at_us: Micros,
    to: usize,
    from_id: RobotId,
    share: TeamShare,
}

#[derive(Debug, Clone)]
pub struct TeamChannel {
    faults: ChannelFaults,
    rng: SimRng,
    members: Vec<(Team, RobotId)>,
    in_flight: Vec<InFlight>,
    pub sent: u64,
    pub dropped: u64,
}

impl TeamChannel {
    pub fn new(faults: ChannelFaults, members: Vec<(Team, RobotId)>, seed: u64) -> Self {
        TeamChannel {
            faults,
            rng: SimRng::new(seed, Stream::Team, 0),
            members,
            in_flight: Vec::new(),
            sent: 0,
            dropped: 0,
        }
    }

    pub fn send(&mut self, now: Micros, from: usize, share: &TeamShare) {
        let (team, id) = self.members[from];
        for to in 0..self.members.len() {
            if to == from || self.members[to].0 != team {
                continue;
            }
            self.sent += 1;
            if self.rng.chance(self.faults.loss) {
                self.dropped += 1;
                continue;
            }
            let jitter = (self.rng.uniform() * self.faults.jitter_us as f64) as Micros;
            self.in_flight.push(InFlight {
                deliver_at_us: now + self.faults.latency_us + jitter,
                to,
                from_id: id,
                share: share.clone(),
            });
        }
    }

    /// Copies due by `now` for each member, in delivery order.
    pub fn deliver(&mut self, now: Micros, out: &mut [Vec<(RobotId, TeamShare)>]) {
        let mut due: Vec<InFlight> = Vec::new();
        self.in_flight.retain(|m| {
            if m.deliver_at_us <= now {
                due.push(m.clone());
                false
            } else {
                true
            }
        });
        due.sort_by_key(|m| m.deliver_at_us);
        for m in due {
            out[m.to].push((m.from_id, m.share));
        }
    }
}
