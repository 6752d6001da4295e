//! The push maths of report chapter 3, as pure functions: arrival time (eq. 3.6), pusher speed
//! (eq. 3.7), kick effort (eq. 3.8), the bounce models (eq. 3.2–3.5 and real physics), the
//! static and dynamic push angles, and the depth-pass mu-field (§3.5) with its check (§3.5.1).

pub mod arrival;
pub mod bounce_model;
pub mod depth_pass;
pub mod kick_effort;
pub mod push_angle;

use crate::geom::{wrap_angle, Vec2};

/// The two flat sides a robot can push with (report Figure 1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PushFace {
    Left,
    Right,
}

impl PushFace {
    /// Robot heading that turns this face's outward normal to `normal` (field frame).
    pub fn heading_for_normal(self, normal: Vec2) -> f64 {
        match self {
            // Left face normal is robot +y: normal = heading + 90°.
            PushFace::Left => wrap_angle(normal.angle() - std::f64::consts::FRAC_PI_2),
            PushFace::Right => wrap_angle(normal.angle() + std::f64::consts::FRAC_PI_2),
        }
    }

    /// The face whose heading is nearer the current one.
    pub fn nearest(current_heading: f64, normal: Vec2) -> PushFace {
        let l = wrap_angle(PushFace::Left.heading_for_normal(normal) - current_heading).abs();
        let r = wrap_angle(PushFace::Right.heading_for_normal(normal) - current_heading).abs();
        if l <= r {
            PushFace::Left
        } else {
            PushFace::Right
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_headings() {
        // Normal along +y: the left face looks there at heading 0.
        let n = Vec2::new(0.0, 1.0);
        assert!(PushFace::Left.heading_for_normal(n).abs() < 1e-12);
        assert!((PushFace::Right.heading_for_normal(n) - std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(PushFace::nearest(0.1, n), PushFace::Left);
        assert_eq!(PushFace::nearest(3.0, n), PushFace::Right);
    }
}
