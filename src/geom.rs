//! Plane geometry with the frame in the type where it matters.
//!
//! `Vec2` is plain maths. A `Pose2` is always a robot's pose in the *field* frame (origin at the
//! centre spot, y toward the goal the team named in a scenario attacks). Velocities that live in
//! the robot frame (x forward, y left) are `RobotVel`; those in the field frame are `FieldVel`.
//! Converting between them needs a heading and is always explicit.

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl Vec2 {
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }

    pub fn from_angle(angle_rad: f64) -> Self {
        Vec2::new(angle_rad.cos(), angle_rad.sin())
    }

    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }

    /// z of the 3-D cross product.
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }

    /// √(x² + y²) directly: field vectors (metres, m/s) are nowhere near where `hypot`'s
    /// guard against overflow matters, and glibc's `hypot` was a sixth of the lab's time.
    pub fn norm(self) -> f64 {
        self.norm_sq().sqrt()
    }

    pub fn norm_sq(self) -> f64 {
        self.dot(self)
    }

    /// Unit vector, or `None` for a (near) zero vector: never a NaN.
    pub fn normalized(self) -> Option<Vec2> {
        let n = self.norm();
        (n > 1e-12).then(|| self * (1.0 / n))
    }

    /// Rotated +90° (counter-clockwise).
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }

    pub fn rotated(self, angle_rad: f64) -> Vec2 {
        let (s, c) = angle_rad.sin_cos();
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }

    pub fn angle(self) -> f64 {
        self.y.atan2(self.x)
    }

    pub fn distance(self, o: Vec2) -> f64 {
        (self - o).norm()
    }

    /// Same direction, length at most `max`.
    pub fn clamp_norm(self, max: f64) -> Vec2 {
        let n = self.norm();
        if n > max && n > 0.0 {
            self * (max / n)
        } else {
            self
        }
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }

    pub fn to_array(self) -> [f64; 2] {
        [self.x, self.y]
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}

impl AddAssign for Vec2 {
    fn add_assign(&mut self, o: Vec2) {
        *self = *self + o;
    }
}

impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}

impl SubAssign for Vec2 {
    fn sub_assign(&mut self, o: Vec2) {
        *self = *self - o;
    }
}

impl Mul<f64> for Vec2 {
    type Output = Vec2;
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}

impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

/// Wraps an angle to (-π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let mut r = a.rem_euclid(std::f64::consts::TAU);
    if r > std::f64::consts::PI {
        r -= std::f64::consts::TAU;
    }
    r
}

/// A robot's pose in the field frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose2 {
    pub pos: Vec2,
    pub heading_rad: f64,
}

impl Pose2 {
    pub fn new(x: f64, y: f64, heading_rad: f64) -> Self {
        Pose2 {
            pos: Vec2::new(x, y),
            heading_rad,
        }
    }

    /// A point given in this robot's frame, expressed in the field frame.
    pub fn robot_to_field(&self, p_robot: Vec2) -> Vec2 {
        self.pos + p_robot.rotated(self.heading_rad)
    }

    /// A field-frame point, expressed in this robot's frame.
    pub fn field_to_robot(&self, p_field: Vec2) -> Vec2 {
        (p_field - self.pos).rotated(-self.heading_rad)
    }

    /// Unit vector of the robot's front (kicker, ball handler) in the field frame.
    pub fn forward(&self) -> Vec2 {
        Vec2::from_angle(self.heading_rad)
    }

    pub fn to_array(self) -> [f64; 3] {
        [self.pos.x, self.pos.y, self.heading_rad]
    }
}

/// Velocity in the robot frame: what the wheels and the velocity command speak.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RobotVel {
    pub v_mps: Vec2,
    pub omega_radps: f64,
}

/// Velocity in the field frame: what planners and the world integrate.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FieldVel {
    pub v_mps: Vec2,
    pub omega_radps: f64,
}

impl FieldVel {
    pub fn to_robot(self, heading_rad: f64) -> RobotVel {
        RobotVel {
            v_mps: self.v_mps.rotated(-heading_rad),
            omega_radps: self.omega_radps,
        }
    }
}

impl RobotVel {
    pub fn to_field(self, heading_rad: f64) -> FieldVel {
        FieldVel {
            v_mps: self.v_mps.rotated(heading_rad),
            omega_radps: self.omega_radps,
        }
    }
}

/// A disc in the field frame: an obstacle as the robots see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    pub centre: Vec2,
    pub radius_m: f64,
}

/// Closest point to `p` on the segment `a`–`b`, and where along it (0 at `a`, 1 at `b`).
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> (Vec2, f64) {
    let ab = b - a;
    let len_sq = ab.norm_sq();
    if len_sq < 1e-18 {
        return (a, 0.0);
    }
    let t = ((p - a).dot(ab) / len_sq).clamp(0.0, 1.0);
    (a + ab * t, t)
}

/// Distance from `p` to the segment `a`–`b`.
pub fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    closest_on_segment(p, a, b).0.distance(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn frames_roundtrip() {
        let pose = Pose2::new(1.0, 2.0, FRAC_PI_2);
        let p = pose.robot_to_field(Vec2::new(1.0, 0.0));
        assert!((p - Vec2::new(1.0, 3.0)).norm() < 1e-12);
        assert!((pose.field_to_robot(p) - Vec2::new(1.0, 0.0)).norm() < 1e-12);
        let fv = FieldVel {
            v_mps: Vec2::new(0.0, 2.0),
            omega_radps: 1.0,
        };
        let rv = fv.to_robot(FRAC_PI_2);
        assert!((rv.v_mps - Vec2::new(2.0, 0.0)).norm() < 1e-12);
        assert!((rv.to_field(FRAC_PI_2).v_mps - fv.v_mps).norm() < 1e-12);
    }

    #[test]
    fn wrap_angle_stays_in_range() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(0.5) - 0.5).abs() < 1e-12);
        assert!((wrap_angle(-0.5 - 2.0 * PI) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn zero_vector_has_no_direction() {
        assert!(Vec2::ZERO.normalized().is_none());
        assert!(Vec2::new(1e-20, 0.0).normalized().is_none());
    }
}
