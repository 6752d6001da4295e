//! The robot side of perception: sensor frames in, estimates out. Pure: fed frames and `now`.

mod ball_filter;
mod obstacle_tracks;
mod self_pose;

pub use ball_filter::{BallEstimate, BallFilter, BallFilterParams, BallFilterStats};
pub use obstacle_tracks::{
    ObstacleTrack, ObstacleTracker, DRIFT_SIGMA_MPS, EXPIRE_US as OBSTACLE_EXPIRE_US,
};
pub use self_pose::SelfPoseFilter;

use dynpush_proto::sim_to_robot::{OdometryFrame, VisionFrame};

use crate::clock::Micros;
use crate::geom::{FieldVel, Pose2, Vec2};
use crate::params::VisionParams;

/// Everything one robot believes about the world.
#[derive(Debug, Clone)]
pub struct Fusion {
    pub self_pose: SelfPoseFilter,
    pub ball: BallFilter,
    pub obstacles: ObstacleTracker,
    /// The handler's sensor, from the latest odometry frame.
    pub ball_held: bool,
    vision_model: VisionParams,
}

impl Fusion {
    /// `vision_model` is the robot's calibration of its own camera's noise.
    pub fn new(vision_model: VisionParams, ball: BallFilterParams) -> Self {
        Fusion {
            self_pose: SelfPoseFilter::default(),
            ball: BallFilter::new(ball),
            obstacles: ObstacleTracker::default(),
            ball_held: false,
            vision_model,
        }
    }

    pub fn on_odometry(&mut self, f: &OdometryFrame) {
        self.self_pose.on_odometry(f);
        self.ball_held = f.ball_held;
    }

    pub fn on_vision(&mut self, f: &VisionFrame) {
        if let Some(p) = f.self_pose {
            self.self_pose
                .on_vision(f.capture_us, Pose2::new(p.x_m, p.y_m, p.heading_rad));
        }
        let eye = self.self_pose.pose_at(f.capture_us).pos;
        // A ball in our own handler is not rolling: it would teach the filter nonsense about
        // the carpet's deceleration.
        if let (Some(b), false) = (f.ball, self.ball_held) {
            let z = Vec2::new(b.x_m, b.y_m);
            let (along, across) = self.vision_model.ball_sigma(eye.distance(z));
            let ray = (z - eye).normalized().unwrap_or(Vec2::new(1.0, 0.0));
            self.ball.update(f.capture_us, z, ray, along, across);
        }
        let model = &self.vision_model;
        self.obstacles.on_frame(f.capture_us, &f.obstacles, |z| {
            model.obstacle_sigma(eye.distance(z))
        });
    }

    pub fn pose(&self, now: Micros) -> Pose2 {
        self.self_pose.pose_at(now)
    }

    pub fn velocity(&self) -> FieldVel {
        self.self_pose.velocity()
    }

    pub fn ball(&self, now: Micros) -> Option<BallEstimate> {
        self.ball.estimate_at(now)
    }
}
