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
use crate::field::{Field, GoalSide};
use crate::geom::{Circle, FieldVel, Pose2, Vec2};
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
    /// What the ball can bounce off besides the robots and obstacles of a frame: this robot
    /// (its radius) and the field's posts, each grown by the ball's radius
    /// (`BallFilter::update`).
    own_reach_m: f64,
    ball_radius_m: f64,
    posts: [Circle; 4],
    /// The bodies of the latest frame, kept to reuse its allocation.
    bodies: Vec<Circle>,
}

impl Fusion {
    /// `vision_model` is the robot's calibration of its own camera's noise; `field`,
    /// `own_radius_m` and `ball_radius_m` say where the posts are and how big this robot and
    /// the ball are.
    pub fn new(
        vision_model: VisionParams,
        ball: BallFilterParams,
        field: &Field,
        own_radius_m: f64,
        ball_radius_m: f64,
    ) -> Self {
        let post = |c: Vec2| Circle {
            centre: c,
            radius_m: field.post_radius_m + ball_radius_m,
        };
        let [a, b] = field.posts(GoalSide::PlusY);
        let [c, d] = field.posts(GoalSide::MinusY);
        Fusion {
            self_pose: SelfPoseFilter::default(),
            ball: BallFilter::new(ball),
            obstacles: ObstacleTracker::default(),
            ball_held: false,
            vision_model,
            own_reach_m: own_radius_m + ball_radius_m,
            ball_radius_m,
            posts: [post(a), post(b), post(c), post(d)],
            bodies: Vec::new(),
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
            self.bodies.clear();
            self.bodies.extend(f.obstacles.iter().map(|o| Circle {
                centre: Vec2::new(o.x_m, o.y_m),
                radius_m: o.radius_m + self.ball_radius_m,
            }));
            self.bodies.push(Circle {
                centre: eye,
                radius_m: self.own_reach_m,
            });
            self.bodies.extend_from_slice(&self.posts);
            self.ball
                .update(f.capture_us, z, ray, along, across, &self.bodies);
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
