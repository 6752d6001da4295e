//! Impulse of a ball on a rigid surface that is far heavier than the ball (docs/src/architecture/world.md).
//!
//! Relative to the surface's velocity `u` at the contact point, the normal part of the ball's
//! velocity is reversed and scaled by the restitution `e`; in the field frame that is
//! `v_n' = (1 + e)·u_n − e·v_n`. The tangential part loses at most `μ·J_n` (Coulomb friction with
//! the normal impulse per unit mass `J_n`), never changing sign. The report's own model (eq. 3.4)
//! instead scales the surface velocity by `e` and the tangential part by `e`: that is a planner
//! model, kept in the push planner, not physics.

use crate::geom::Vec2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// Velocity of the surface at the contact point (translation + ω × r), field frame.
    pub velocity: Vec2,
    /// Unit normal pointing from the surface toward the ball.
    pub normal: Vec2,
}

/// Ball velocity after the impact, or `None` when the ball is not approaching the surface.
pub fn bounce(v_ball: Vec2, surface: Surface, restitution: f64, friction_mu: f64) -> Option<Vec2> {
    let n = surface.normal;
    let rel = v_ball - surface.velocity;
    let rel_n = rel.dot(n);
    if rel_n >= 0.0 {
        return None;
    }
    let t = n.perp();
    let rel_t = rel.dot(t);
    let j_n = (1.0 + restitution) * -rel_n;
    let rel_n_out = -restitution * rel_n;
    let rel_t_out = rel_t.signum() * (rel_t.abs() - friction_mu * j_n).max(0.0);
    Some(surface.velocity + n * rel_n_out + t * rel_t_out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const E: f64 = 0.71;

    fn still(normal: Vec2) -> Surface {
        Surface {
            velocity: Vec2::ZERO,
            normal,
        }
    }

    #[test]
    fn still_face_mirrors_with_normal_speed_times_e() {
        let v = bounce(Vec2::new(1.0, -3.0), still(Vec2::new(0.0, 1.0)), E, 0.0).unwrap();
        assert!((v - Vec2::new(1.0, 3.0 * E)).norm() < 1e-12);
    }

    #[test]
    fn moving_face_adds_one_plus_e_times_its_speed() {
        let u = Vec2::new(0.0, 1.5);
        let vin = Vec2::new(0.7, -2.0);
        let v = bounce(
            vin,
            Surface {
                velocity: u,
                normal: Vec2::new(0.0, 1.0),
            },
            E,
            0.0,
        )
        .unwrap();
        assert!((v.y - ((1.0 + E) * u.y - E * vin.y)).abs() < 1e-12);
        assert!((v.x - vin.x).abs() < 1e-12);
    }

    #[test]
    fn friction_is_bounded_and_never_reverses_sliding() {
        let vin = Vec2::new(2.0, -1.0);
        let v = bounce(vin, still(Vec2::new(0.0, 1.0)), E, 0.1).unwrap();
        let loss = vin.x - v.x;
        assert!(loss > 0.0 && loss <= 0.1 * (1.0 + E) * 1.0 + 1e-12);
        // Huge friction stops the sliding but does not reverse it.
        let v = bounce(vin, still(Vec2::new(0.0, 1.0)), E, 100.0).unwrap();
        assert_eq!(v.x, 0.0);
    }

    #[test]
    fn separating_ball_is_left_alone() {
        assert!(bounce(Vec2::new(0.0, 1.0), still(Vec2::new(0.0, 1.0)), E, 0.1).is_none());
    }
}
