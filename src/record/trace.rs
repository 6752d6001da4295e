//! What a robot's brain consumed and produced, tick by tick, and what it was built from: the
//! record `dynpush replay --rerun` feeds a fresh brain to check that the brain is a function of
//! its inputs (copper-rs checks record = replay the same way).

use dynpush_proto::plausible::{Implausible, Plausible};
use dynpush_proto::robot_to_sim::RobotCommand;
use dynpush_proto::team::TeamShare;
use dynpush_proto::{RobotId, Team};
use serde::{Deserialize, Serialize};

use crate::brain::{Brain, BrainInput};
use crate::clock::{s_to_micros, Micros};
use crate::config::Planner;
use crate::scenario::{ScenarioError, ScenarioFile};

/// Everything a robot's brain is made from, published once on `dynpush/team/{t}/{id}/boot`
/// before its first tick: the scenario's text (not its path, so a recording replays on another
/// machine) and the daemon's choices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BootSpec {
    pub team: Team,
    pub id: RobotId,
    /// Where the scenario came from (for people; the text below is what counts).
    pub scenario_source: String,
    pub scenario_toml: String,
    pub seed: u64,
    pub planner: Planner,
    pub push_skill: bool,
    pub share_hz: f64,
    pub wait_for_start: bool,
    /// The robot's calibration file's text, if it runs with one (a rerun applies it too).
    pub calibration_toml: Option<String>,
}

impl BootSpec {
    /// The brain this spec describes, built exactly as the daemon builds it; also returns the
    /// robot's index in the scenario.
    pub fn brain(&self) -> Result<(usize, Brain), ScenarioError> {
        let file = ScenarioFile::parse(&self.scenario_source, &self.scenario_toml)?;
        let scn = file.resolve(self.seed);
        let (index, setup) = scn.robot(self.team, self.id).ok_or_else(|| {
            ScenarioError::new(
                &self.scenario_source,
                "robots",
                format!("no robot {}{}", self.team, self.id),
            )
        })?;
        let mut cfg = scn.brain_config(setup, self.planner);
        cfg.play.share_period_us = s_to_micros(1.0 / self.share_hz);
        cfg.play.team.push_skill = self.push_skill;
        let mut brain = Brain::new(cfg, setup.role.clone());
        if self.wait_for_start {
            brain.wait_for_start();
        }
        if let Some(text) = &self.calibration_toml {
            let cal = crate::calibration::Calibration::parse("the boot record's calibration", text)
                .map_err(|e| ScenarioError::new(&self.scenario_source, "calibration", e))?;
            brain.calibrate(cal);
        }
        Ok((index, brain))
    }
}

/// One tick: its number from the loop's start, the brain's clock, the inputs it took (in the
/// order they arrived) and what came out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct TickRecord {
    pub tick: u64,
    pub now_us: Micros,
    pub inputs: Vec<BrainInput>,
    pub cmd: RobotCommand,
    pub share: Option<TeamShare>,
}

impl TickRecord {
    /// A bound on the record's encoded size, cheap enough for every tick: batches stay far
    /// below the frame limit.
    pub fn approx_bytes(&self) -> usize {
        let input = |i: &BrainInput| match i {
            BrainInput::Vision(v) => 80 + 24 * v.obstacles.len(),
            BrainInput::Odometry(_) => 48,
            BrainInput::Share(_, s) => 200 + 20 * s.obstacles.len(),
            BrainInput::PeerGone(_) => 8,
            BrainInput::Referee(_) => 16,
        };
        let share = self
            .share
            .as_ref()
            .map_or(0, |s| 200 + 20 * s.obstacles.len());
        64 + share + self.inputs.iter().map(input).sum::<usize>()
    }
}

/// Consecutive ticks, published on `dynpush/team/{t}/{id}/trace` (about 20 a second).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct TraceBatch {
    pub ticks: Vec<TickRecord>,
}

/// A batch is flushed at this many ticks or this many (approximate) bytes.
pub const BATCH_TICKS: usize = 50;
pub const BATCH_BYTES: usize = 10 * 1024;

impl Plausible for TraceBatch {
    /// Introspection, not control: nothing acts on a trace but a replay, which checks ticks
    /// follow each other.
    fn check(&self, _stamp_us: u64) -> Result<(), Implausible> {
        Ok(())
    }
}

impl Plausible for BootSpec {
    fn check(&self, _stamp_us: u64) -> Result<(), Implausible> {
        Ok(())
    }
}
