//! Which way the push face must look (report §3.2.1 getStaticPushAngle, §3.2.2
//! getDynamicPushAngleBF).

use crate::geom::{wrap_angle, Vec2};

/// Static push (eq. 3.1, α_in = α_out): the face normal bisects the reversed incoming direction
/// and the wanted outgoing direction. `None` for a degenerate geometry.
pub fn static_push_normal(ball_dir: Vec2, out_dir: Vec2) -> Option<Vec2> {
    let bisector = out_dir.normalized()? - ball_dir.normalized()?;
    bisector.normalized()
}

/// The face normal a dynamic push search found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushAngle {
    pub normal: Vec2,
    /// The ball's velocity after the push, by the model searched with.
    pub ball_out: Vec2,
    /// The angle between that and the wanted direction (rad).
    pub error_rad: f64,
}

/// Brute-force search over face-normal angles (getDynamicPushAngleBF): for each candidate normal
/// the model gives the outgoing ball velocity; the normal whose outgoing direction is nearest
/// to `out_dir` wins, then a fine pass around it. Only normals facing the incoming ball are
/// tried.
pub fn dynamic_push_normal(
    v_in: Vec2,
    out_dir: Vec2,
    model: impl Fn(Vec2) -> Vec2,
    coarse_step_rad: f64,
) -> Option<PushAngle> {
    let back = (-v_in).normalized()?;
    let want = out_dir.angle();
    let eval = |phi: f64| {
        let n = Vec2::from_angle(phi);
        let out = model(n);
        let err = if out.norm() < 1e-6 {
            f64::INFINITY
        } else {
            wrap_angle(out.angle() - want).abs()
        };
        (n, out, err)
    };
    let base = back.angle();
    let half = 89f64.to_radians();
    let steps = (2.0 * half / coarse_step_rad).ceil() as usize;
    let mut best = (base, f64::INFINITY);
    for k in 0..=steps {
        let phi = base - half + k as f64 * coarse_step_rad;
        let (_, _, err) = eval(phi);
        if err < best.1 {
            best = (phi, err);
        }
    }
    if !best.1.is_finite() {
        return None;
    }
    // Refine by a fine scan around the coarse winner.
    let fine = coarse_step_rad / 20.0;
    let mut phi_best = best.0;
    let mut err_best = best.1;
    for k in -20..=20 {
        let phi = best.0 + k as f64 * fine;
        let (_, _, err) = eval(phi);
        if err < err_best {
            phi_best = phi;
            err_best = err;
        }
    }
    let (normal, ball_out, error_rad) = eval(phi_best);
    Some(PushAngle {
        normal,
        ball_out,
        error_rad,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::push::bounce_model::{physics_model, report_model};

    #[test]
    fn static_normal_bisects() {
        // Ball moving +x, wanted out +y: the normal points to (−1, 1)/√2.
        let n = static_push_normal(Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)).unwrap();
        assert!((n - Vec2::new(-1.0, 1.0) * (0.5f64).sqrt()).norm() < 1e-12);
    }

    #[test]
    fn report_model_search_finds_the_static_angle_for_a_still_turtle() {
        let v_in = Vec2::new(2.0, 0.0);
        let out_dir = Vec2::new(0.0, 1.0);
        let PushAngle {
            normal: n,
            ball_out: out,
            error_rad: err,
        } = dynamic_push_normal(
            v_in,
            out_dir,
            |n| report_model(v_in, n, Vec2::ZERO, 0.71),
            1f64.to_radians(),
        )
        .unwrap();
        assert!(err < 1e-3, "{err}");
        assert!((n.angle() - 135f64.to_radians()).abs() < 1e-3);
        assert!(out.y > 0.0);
    }

    #[test]
    fn physics_search_hits_the_direction_in_the_true_law() {
        let v_in = Vec2::new(2.5, 1.0);
        let out_dir = Vec2::new(-0.3, 1.0).normalized().unwrap();
        // The face moves along its own normal at 1.2 m/s.
        let model = |n: Vec2| physics_model(v_in, n, n * 1.2, 0.71, 0.1);
        let PushAngle {
            normal: n,
            ball_out: out,
            error_rad: err,
        } = dynamic_push_normal(v_in, out_dir, model, 1f64.to_radians()).unwrap();
        assert!(err < 1e-3, "{err}");
        let check = physics_model(v_in, n, n * 1.2, 0.71, 0.1);
        assert!((check - out).norm() < 1e-12);
        assert!((check.angle() - out_dir.angle()).abs() < 1e-3);
    }
}
