//! The team's merged worldmodel (DESIGN §5): each robot's shared ball estimate predicted to
//! "now" and fused by inverse covariance, teammates' poses, stale data expired. Pure: the
//! daemon's worldmodel task feeds it shares and its own estimate and asks it for the picture.

mod merge;

pub use merge::{
    fuse_balls, predict_ball, MateView, TeamWorld, TeamWorldView, BALL_EXPIRE_US, MATE_EXPIRE_US,
};
