//! How long a team takes to agree again when a robot comes back: a daemon restarted by hand
//! between plays, or one cut off and heard again. The base station watches the team channel:
//! a robot's new life shows as its sequence numbers starting over (or as shares after a
//! silence longer than the merge keeps a teammate), and the team agrees again at the first
//! look where the robot holds one of the five roles and no role is claimed twice.

use std::collections::BTreeMap;

use dynpush_proto::team::RoleTag;
use dynpush_proto::RobotId;
use serde::{Deserialize, Serialize};

use crate::clock::Micros;
use crate::team::MATE_EXPIRE_US;

/// One robot's return.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Rejoin {
    pub robot: RobotId,
    /// When its new life was first heard, seconds on the team clock.
    pub heard_s: f64,
    /// From then until the team agreed on the roles again; `None`: it never did.
    pub agreed_after_ms: Option<f64>,
}

#[derive(Debug, Clone, Copy)]
struct Heard {
    seq: u32,
    at: Micros,
}

#[derive(Debug, Clone, Default)]
pub struct RejoinWatch {
    last: BTreeMap<RobotId, Heard>,
    /// Index into `rejoins` of each return not yet agreed on, with when it was heard.
    pending: BTreeMap<RobotId, (usize, Micros)>,
    pub rejoins: Vec<Rejoin>,
}

impl RejoinWatch {
    /// A share of `robot` with sequence number `seq` arrived at `now`.
    pub fn heard(&mut self, robot: RobotId, seq: u32, now: Micros) {
        let back = self.last.get(&robot).is_some_and(|h| {
            // Sequence numbers start over with the process; a robot silent for longer than the
            // merge keeps it was gone for the team even if the same process speaks again.
            seq <= h.seq || now.saturating_sub(h.at) > MATE_EXPIRE_US
        });
        self.last.insert(robot, Heard { seq, at: now });
        if back {
            self.rejoins.push(Rejoin {
                robot,
                heard_s: now as f64 * 1e-6,
                agreed_after_ms: None,
            });
            self.pending.insert(robot, (self.rejoins.len() - 1, now));
        }
    }

    /// One look at the roles the team's fresh robots claim, at `now`.
    pub fn look(&mut self, now: Micros, claims: &[(RobotId, RoleTag)]) {
        if self.pending.is_empty() {
            return;
        }
        let mut held: Vec<RoleTag> = claims
            .iter()
            .map(|(_, r)| *r)
            .filter(|r| *r != RoleTag::Other)
            .collect();
        let n = held.len();
        held.sort_by_key(|r| *r as u8);
        held.dedup();
        if held.len() != n {
            return;
        }
        let rejoins = &mut self.rejoins;
        self.pending.retain(|robot, (i, since)| {
            let placed = claims
                .iter()
                .any(|(id, r)| id == robot && *r != RoleTag::Other);
            if placed {
                rejoins[*i].agreed_after_ms = Some(now.saturating_sub(*since) as f64 * 1e-3);
            }
            !placed
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use RoleTag::*;

    const MS: Micros = 1_000;

    #[test]
    fn a_restart_is_timed_from_its_first_share_to_the_first_agreement() {
        let mut w = RejoinWatch::default();
        for i in 0..20u32 {
            let t = Micros::from(i) * 100 * MS;
            w.heard(3, i, t);
        }
        assert!(w.rejoins.is_empty(), "a steady robot never rejoins");
        // The new process counts from 1 again.
        w.heard(3, 1, 3_000 * MS);
        assert_eq!(w.rejoins.len(), 1);
        // It still claims what the two others hold: no agreement yet.
        w.look(
            3_100 * MS,
            &[(1, Keeper), (2, AttackerMain), (3, AttackerMain)],
        );
        assert_eq!(w.rejoins[0].agreed_after_ms, None);
        // Placed, but not yet in a role of the five.
        w.look(3_200 * MS, &[(1, Keeper), (2, AttackerMain), (3, Other)]);
        assert_eq!(w.rejoins[0].agreed_after_ms, None);
        w.look(
            3_400 * MS,
            &[(1, Keeper), (2, AttackerMain), (3, DefenderMain)],
        );
        assert_eq!(w.rejoins[0].agreed_after_ms, Some(400.0));
        // Counted once.
        w.look(
            3_500 * MS,
            &[(1, Keeper), (2, AttackerMain), (3, DefenderMain)],
        );
        assert_eq!(w.rejoins[0].agreed_after_ms, Some(400.0));
    }

    #[test]
    fn a_long_silence_is_a_return_even_from_the_same_process() {
        let mut w = RejoinWatch::default();
        w.heard(2, 10, 0);
        w.heard(2, 11, MATE_EXPIRE_US);
        assert!(w.rejoins.is_empty());
        w.heard(2, 12, 2 * MATE_EXPIRE_US + MS);
        assert_eq!(w.rejoins.len(), 1);
        assert_eq!(w.rejoins[0].robot, 2);
    }
}
