//! Motion planning (report §2.2.3): Purwin & D'Andrea time-optimal trajectories, a sub-target
//! planner around obstacles, and the goto action that turns them into a velocity setpoint.

pub mod bang_bang_1d;
pub mod goto;
pub mod run_up;
pub mod sub_target;
pub mod trajectory_2d;

pub use bang_bang_1d::BangBang1D;
pub use goto::{GotoController, MotionLimits};
pub use run_up::{RunUp, RunUpSolution};
pub use trajectory_2d::Trajectory2D;
