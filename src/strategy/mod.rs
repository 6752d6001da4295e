//! Team play (report §2.2): for a whole team, a pipeline of small stages in the shape of the MSL
//! reference architecture's components (each a function of its input, its parameters and its
//! state, in its own file with its tests): situation → formation → role assignment → per-role
//! planner → action.
//!
//! Every robot runs all of it on its own merged worldmodel, so the team agrees without a leader
//! and survives lost messages: the game situation from the referee and the ball, a formation per
//! situation, dynamic role assignment (the ball player by the motion planner's time to the ball,
//! the rest by an optimal assignment, with hysteresis), mu-field positioning per role (report
//! §2.3), the keeper on its line, and at the ball player the skill selector over shoot, pass,
//! dribble and depth pass + dynamic push (report §2.2.2.1). The push in the team play has one
//! home, `push`. Pure: no clock but `now`, no I/O.

mod action;
mod assignment;
mod ball_play;
mod formation;
mod input;
mod planners;
mod positioning;
pub mod push;
mod rejoin_watch;
mod restart;
mod role_agreement;
mod role_assignment;
mod situation;
mod team_frame;
mod team_play;
mod team_role;

pub use crate::lanes::{best_pass, lane_clearance, shot_aim, PassOption, ShotAim};
pub use action::{PushDirective, TeamAction, TeamMotion};
pub use assignment::{members, Assignment, ASSIGN_PERIOD_US};
pub use ball_play::{BallContext, BallDecision, BallPlay, BallSkill, DRIBBLE_LIMIT_M};
pub use formation::{anchors, outside, Anchors, LINE_MARGIN_M, RESTART_DISTANCE_M};
pub use input::{MateInfo, TeamPlayInput};
pub use planners::keeper_target;
pub use positioning::{position_target, PositionField, PositionPlan};
pub use push::{is_set_play, SetPlay, SetPlaySearch, TeamPush, SET_PLAY_PERIOD_US};
pub use rejoin_watch::{Rejoin, RejoinWatch};
pub use restart::{Restart, SetPiece, RESTART_TAKE_US};
pub use role_agreement::RoleAgreement;
pub use role_assignment::{intercept, Intercept, Member, RoleAssigner};
pub use situation::{GameRead, Situation};
pub use team_frame::TeamFrame;
pub use team_play::{TeamPlay, TeamPlayStatus};
pub use team_play::{SLICES_PER_DECISION, TEAM_PLAY_PERIOD_US};
pub use team_role::TeamRole;
