//! Omnivision model (docs/src/architecture/worldmodel.md): ≈68 Hz, 10–20 ms latency, self pose from the lines, ball noise
//! growing with distance and worse along the viewing ray than across it, range, occlusion by
//! bodies, and missed detections.

use dynpush_proto::sim_to_robot::{BallSeen, ObstacleSeen, PoseMsg, VisionFrame};

use crate::clock::Micros;
use crate::geom::{segment_distance, Vec2};
use crate::params::VisionParams;
use crate::rng::{SimRng, Stream};
use crate::world::World;

#[derive(Debug, Clone)]
pub struct VisionSensor {
    params: VisionParams,
    rng: SimRng,
    /// Next capture time in fractional microseconds, so 68 Hz does not drift to 1000/15.
    next_capture_us: f64,
}

impl VisionSensor {
    pub fn new(params: &VisionParams, seed: u64, robot: usize) -> Self {
        let mut rng = SimRng::new(seed, Stream::Vision, robot as u64);
        // Cameras of different robots are not in phase.
        let next_capture_us = rng.range(0.0, 1e6 / params.rate_hz);
        VisionSensor {
            params: params.clone(),
            rng,
            next_capture_us,
        }
    }

    pub fn sample(&mut self, w: &World, me: usize) -> Option<(Micros, VisionFrame)> {
        let now = w.now_us();
        if (now as f64) < self.next_capture_us {
            return None;
        }
        self.next_capture_us += 1e6 / self.params.rate_hz;
        let p = &self.params;
        let noise = p.noise;
        let robot = &w.robots[me];
        let eye = robot.pose.pos;
        let rng = &mut self.rng;
        let self_pose = (!noise || !rng.chance(p.pose_miss_rate)).then(|| {
            let (sx, sy, sh) = if noise {
                (
                    rng.normal(p.pose_sigma_m),
                    rng.normal(p.pose_sigma_m),
                    rng.normal(p.pose_sigma_deg.to_radians()),
                )
            } else {
                (0.0, 0.0, 0.0)
            };
            PoseMsg {
                x_m: eye.x + sx,
                y_m: eye.y + sy,
                heading_rad: robot.pose.heading_rad + sh,
            }
        });

        // Bodies that can hide things: other robots and the obstacles.
        let rb = w.params.robot.body_radius_m();
        let blockers: Vec<(Vec2, f64)> = w
            .robots
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != me)
            .map(|(_, r)| (r.pose.pos, rb))
            .chain(w.obstacles.iter().map(|o| (o.pos, o.radius_m)))
            .collect();
        let hidden = |target: Vec2, skip: Option<usize>| {
            let d = eye.distance(target);
            blockers.iter().enumerate().any(|(k, (c, r))| {
                Some(k) != skip
                    && eye.distance(*c) < d
                    && segment_distance(*c, eye, target) < *r * 0.9
            })
        };

        let ball_pos = w.ball.pos;
        let d_ball = eye.distance(ball_pos);
        let held_by_me = w.ball.held_by == Some(me);
        let visible = held_by_me || (d_ball <= p.range_m && !hidden(ball_pos, None));
        let ball = if visible && (!noise || !rng.chance(p.miss_rate)) {
            let m = if noise {
                let (along, across) = p.ball_sigma(d_ball);
                let ray = (ball_pos - eye).normalized().unwrap_or(Vec2::new(1.0, 0.0));
                ball_pos + ray * rng.normal(along) + ray.perp() * rng.normal(across)
            } else {
                ball_pos
            };
            Some(BallSeen { x_m: m.x, y_m: m.y })
        } else {
            None
        };

        let mut obstacles = Vec::new();
        for (k, &(c, r)) in blockers.iter().enumerate() {
            let d = eye.distance(c);
            if d > p.range_m || hidden(c, Some(k)) {
                continue;
            }
            let s = p.obstacle_sigma(d);
            let m = if noise {
                c + Vec2::new(rng.normal(s), rng.normal(s))
            } else {
                c
            };
            obstacles.push(ObstacleSeen {
                x_m: m.x,
                y_m: m.y,
                radius_m: r,
            });
        }

        let latency_ms = if noise {
            rng.range(p.latency_min_ms, p.latency_max_ms)
        } else {
            p.latency_min_ms
        };
        let deliver = now + (latency_ms * 1000.0).round() as Micros;
        Some((
            deliver,
            VisionFrame {
                capture_us: now,
                self_pose,
                ball,
                obstacles,
            },
        ))
    }
}
