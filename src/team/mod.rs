//! The team's merged worldmodel (docs/src/architecture/worldmodel.md): each robot's shared ball estimate predicted to
//! "now" and fused by inverse covariance, everyone's obstacle tracks gated and fused the same
//! way, teammates' poses, stale data expired. Pure: both drivers feed it shares and the robot's
//! own estimates through the brain and ask it for the picture.

mod merge;
mod obstacle_merge;

pub use merge::{
    fuse_balls, predict_ball, MateView, OwnPicture, TeamWorld, TeamWorldView, BALL_EXPIRE_US,
    MATE_EXPIRE_US,
};
pub use obstacle_merge::{
    is_a_robot, merge_obstacles, MergedObstacle, TrackReport, MATE_TRACK_GATE_M,
};
