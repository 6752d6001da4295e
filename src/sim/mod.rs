//! Running a scenario headless: the world and every robot's brain in lockstep, one process, as
//! fast as the CPU allows.

mod lockstep;
mod report;
mod team_channel;
mod watchdog;
mod world_side;

pub use lockstep::{Lockstep, RobotHardware, RunOptions, TickRecord, TickRecording};
pub use report::{FinalBall, FinalRobot, FinalState, Report};
pub use team_channel::TeamChannel;
pub use watchdog::{Watchdog, COMMAND_TIMEOUT_US};
pub use world_side::{build_world, WorldSide};
