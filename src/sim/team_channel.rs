//! The team channel in the lab: every share goes to every teammate, each copy lost and delayed
//! by the one fault model of the bus (`bus::Faults`, seeded), as the multicast team bus would.

use dynpush_proto::team::TeamShare;
use dynpush_proto::{RobotId, Team};

use crate::brain::BrainInput;
use crate::bus::Faults;
use crate::clock::Micros;
use crate::delay_line::DelayLine;
use crate::rng::{SimRng, Stream};

#[derive(Debug, Clone)]
pub struct TeamChannel {
    faults: Faults,
    rng: SimRng,
    members: Vec<(Team, RobotId)>,
    /// (receiver index, sender id, share).
    in_flight: DelayLine<(usize, RobotId, TeamShare)>,
    /// Per (sender, receiver) link: its last copy was lost (the burst state of `Faults`).
    in_loss: std::collections::BTreeMap<(usize, usize), bool>,
    pub sent: u64,
    pub dropped: u64,
}

impl TeamChannel {
    pub fn new(faults: Faults, members: Vec<(Team, RobotId)>, seed: u64) -> Self {
        TeamChannel {
            faults,
            rng: SimRng::new(seed, Stream::Team, 0),
            members,
            in_flight: DelayLine::default(),
            in_loss: Default::default(),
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
            let in_loss = self.in_loss.entry((from, to)).or_default();
            match self.faults.draw(&mut self.rng, now, in_loss) {
                Some(at) => self.in_flight.push(at, (to, id, share.clone())),
                None => self.dropped += 1,
            }
        }
    }

    /// Copies due by `now`, in delivery order, handed to `f(receiver index, input)`.
    pub fn deliver(&mut self, now: Micros, mut f: impl FnMut(usize, BrainInput)) {
        self.in_flight.deliver(now, |(to, from, share)| {
            f(to, BrainInput::Share(from, share))
        });
    }
}
