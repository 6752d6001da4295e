//! Running a scenario headless: the world and every robot's brain in lockstep, one process, as
//! fast as the CPU allows.

mod lockstep;
mod report;
mod team_channel;

pub use lockstep::{brain_config, build_world, Lockstep, RunOptions};
pub use report::{FinalBall, FinalRobot, FinalState, Report};
pub use team_channel::{ChannelFaults, TeamChannel};
