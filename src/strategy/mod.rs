//! Team play (DESIGN §11, report §2.2): strategy → roles → skills → actions, for a whole team.
//!
//! Every robot runs all of it on its own merged worldmodel, so the team agrees without a leader
//! and survives lost messages: the game situation from the referee and the ball, a formation per
//! situation, dynamic role assignment (the ball player by the motion planner's time to the ball,
//! the rest by an optimal assignment, with hysteresis), mu-field positioning per role (report
//! §2.3), the keeper on its line, and at the ball player the skill selector over shoot, pass,
//! dribble and depth pass + dynamic push (report §2.2.2.1). Pure: no clock but `now`, no I/O.

mod ball_play;
mod formation;
mod keeper;
mod positioning;
mod restart;
mod role_agreement;
mod role_assignment;
mod set_play;
mod team_frame;
mod team_play;
mod team_role;

pub use crate::lanes::{best_pass, lane_clearance, shot_aim, PassOption, ShotAim};
pub use ball_play::{BallContext, BallDecision, BallPlay, BallSkill, DRIBBLE_LIMIT_M};
pub use formation::{anchors, outside, Anchors, Situation, RESTART_DISTANCE_M};
pub use keeper::keeper_target;
pub use positioning::{position_target, PositionField, PositionPlan};
pub use restart::{Restart, SetPiece, RESTART_TAKE_US};
pub use role_agreement::RoleAgreement;
pub use role_assignment::{intercept, Intercept, Member, RoleAssigner};
pub use set_play::{is_set_play, SetPlay, SetPlaySearch, SET_PLAY_PERIOD_US};
pub use team_frame::TeamFrame;
pub use team_play::{MateInfo, TeamAction, TeamPlay, TeamPlayInput, TeamPlayStatus};
pub use team_role::TeamRole;
