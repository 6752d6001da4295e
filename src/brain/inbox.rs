//! What reaches a brain between two ticks, and the one way it is handed over. The lockstep
//! driver and the daemon's motion task both queue their inputs here and call `Inbox::tick`, so
//! the brain takes its frames, shares, presence changes and referee commands in the same order
//! whoever drives it (docs/src/architecture/overview.md: one code path, two drivers).

use dynpush_proto::refbox::RefereeFrame;
use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};
use dynpush_proto::team::TeamShare;
use dynpush_proto::RobotId;

use super::{Brain, BrainInputs, BrainOutput};
use crate::clock::Micros;

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize, schemars::JsonSchema)]
pub enum BrainInput {
    Vision(VisionFrame),
    Odometry(OdometryFrame),
    /// A teammate's share (sender id, share).
    Share(RobotId, TeamShare),
    /// A teammate left the team (its presence token went).
    PeerGone(RobotId),
    Referee(RefereeFrame),
}

#[derive(Debug, Clone, Default)]
pub struct Inbox {
    vision: Vec<VisionFrame>,
    odometry: Vec<OdometryFrame>,
    team: Vec<(RobotId, TeamShare)>,
    gone: Vec<RobotId>,
    referee: Vec<RefereeFrame>,
}

impl Inbox {
    pub fn push(&mut self, m: BrainInput) {
        match m {
            BrainInput::Vision(f) => self.vision.push(f),
            BrainInput::Odometry(f) => self.odometry.push(f),
            BrainInput::Share(id, s) => self.team.push((id, s)),
            BrainInput::PeerGone(id) => self.gone.push(id),
            BrainInput::Referee(f) => self.referee.push(f),
        }
    }

    /// One tick of `brain` at `now` on everything queued since the last: referee commands
    /// first (a STOP holds this very tick), then departures, then the frames and shares.
    pub fn tick(&mut self, brain: &mut Brain, now: Micros) -> BrainOutput {
        for f in self.referee.drain(..) {
            brain.referee(now, f.command, f.for_us, f.robot_id);
        }
        for id in self.gone.drain(..) {
            brain.peer_vanished(now, id);
        }
        let out = brain.tick(
            now,
            &BrainInputs {
                vision: &self.vision,
                odometry: &self.odometry,
                team: &self.team,
            },
        );
        self.vision.clear();
        self.odometry.clear();
        self.team.clear();
        out
    }
}
