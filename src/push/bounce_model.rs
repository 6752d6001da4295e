//! What a planner believes a push does to the ball.
//!
//! `report`: the report's superposition (eq. 3.2–3.4): the static mirror scaled by the COR on
//! both components, plus COR·|v_t|·cos ϑ along the face normal. `physics`: the world's own law
//! (restitution on the relative normal velocity, Coulomb friction), which is what `dynpush` plans
//! with. They differ: the report under-counts the face's contribution by u_n and shrinks the
//! sliding part by the COR.

use crate::geom::Vec2;
use crate::physics::bounce::{bounce, Surface};

/// Eq. 3.4 in the field frame: n is the face's outward normal (toward the incoming ball),
/// t = n rotated −90°, and v_out = COR·[(v_in·t)·t + (v_t·n − v_in·n)·n].
pub fn report_model(v_in: Vec2, normal: Vec2, v_turtle: Vec2, cor: f64) -> Vec2 {
    let t = normal.perp();
    (t * v_in.dot(t) + normal * (v_turtle.dot(normal) - v_in.dot(normal))) * cor
}

/// Eq. 3.5: the outgoing angle β from the face normal, atan(v_out,y / v_out,x) in the face frame,
/// as the report writes it (relative to the face's tangent axis).
pub fn report_beta(v_in_speed: f64, alpha: f64, v_t_speed: f64, theta: f64) -> f64 {
    ((v_in_speed * alpha.cos() + v_t_speed * theta.cos()) / (v_in_speed * alpha.sin())).atan()
}

/// The world's law, for a face translating at `v_turtle` without spin. A ball not approaching
/// the face is not touched.
pub fn physics_model(
    v_in: Vec2,
    normal: Vec2,
    v_turtle: Vec2,
    restitution: f64,
    friction_mu: f64,
) -> Vec2 {
    bounce(
        v_in,
        Surface {
            velocity: v_turtle,
            normal,
        },
        restitution,
        friction_mu,
    )
    .unwrap_or(v_in)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_3_2_static_mirror_scales_both_components() {
        // Ball at 2 m/s, 30° from the normal, onto a still face with normal +y.
        let a = 30f64.to_radians();
        let v_in = Vec2::new(2.0 * a.sin(), -2.0 * a.cos());
        let out = report_model(v_in, Vec2::new(0.0, 1.0), Vec2::ZERO, 0.71);
        // COR·[|v| sin α, |v| cos α] with the tangential sign kept.
        assert!((out.x - 0.71 * 2.0 * a.sin()).abs() < 1e-12, "{out:?}");
        assert!((out.y - 0.71 * 2.0 * a.cos()).abs() < 1e-12);
    }

    #[test]
    fn eq_3_3_3_4_add_cor_times_turtle_speed_along_the_normal() {
        // A still ball (Fig. 3.3) pushed by a turtle moving 1.5 m/s at ϑ = 20° from the normal.
        let th = 20f64.to_radians();
        let n = Vec2::new(0.0, 1.0);
        let v_t = Vec2::new(1.5 * th.sin(), 1.5 * th.cos());
        let out = report_model(Vec2::ZERO, n, v_t, 0.71);
        // v_e = COR·[0, cos ϑ·|v_t|]: straight off the face, whatever ϑ.
        assert!(out.x.abs() < 1e-12);
        assert!((out.y - 0.71 * th.cos() * 1.5).abs() < 1e-12);
        // The real law adds (1 + e)·u_n instead.
        let real = physics_model(Vec2::new(0.0, -1e-9), n, v_t, 0.71, 0.0);
        assert!((real.y - 1.71 * 1.5 * th.cos()).abs() < 1e-6);
    }

    #[test]
    fn eq_3_5_angle_matches_the_vector() {
        let (a, th) = (40f64.to_radians(), 10f64.to_radians());
        let n = Vec2::new(0.0, 1.0);
        let v_in = Vec2::new(3.0 * a.sin(), -3.0 * a.cos());
        let v_t = Vec2::new(1.0 * th.sin(), 1.0 * th.cos());
        let out = report_model(v_in, n, v_t, 0.71);
        let beta = report_beta(3.0, a, 1.0, th);
        assert!((beta - (out.y / out.x).atan()).abs() < 1e-12);
    }
}
