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
///
/// The candidates are compared by −cos of their error (the same order as the error itself, on
/// [0, π]) and stepped by rotating the last one: no atan2, no angle wrap and no sine per
/// candidate, which were two thirds of the solo pusher's time in the lab (callgrind on the
/// slow-ball drill); only the winner's error is measured as an angle.
pub fn dynamic_push_normal(
    v_in: Vec2,
    out_dir: Vec2,
    model: impl Fn(Vec2) -> Vec2,
    coarse_step_rad: f64,
) -> Option<PushAngle> {
    let back = (-v_in).normalized()?;
    let want = out_dir.angle();
    let want_dir = Vec2::from_angle(want);
    // −cos(error): smaller is nearer; ∞ for a ball the model leaves still.
    let key = |out: Vec2| {
        let len = (out.x * out.x + out.y * out.y).sqrt();
        if len < 1e-6 {
            f64::INFINITY
        } else {
            -out.dot(want_dir) / len
        }
    };
    // The normals `from + k·step` for k in 0..=steps, best first by `key`.
    let scan = |from: f64, step: f64, steps: usize| {
        let rot = Vec2::from_angle(step);
        let mut n = Vec2::from_angle(from);
        let mut best = (0usize, f64::INFINITY);
        for k in 0..=steps {
            let e = key(model(n));
            if e < best.1 {
                best = (k, e);
            }
            n = Vec2::new(rot.x * n.x - rot.y * n.y, rot.y * n.x + rot.x * n.y);
        }
        best
    };
    let base = back.angle();
    let half = 89f64.to_radians();
    let steps = (2.0 * half / coarse_step_rad).ceil() as usize;
    let (k, e) = scan(base - half, coarse_step_rad, steps);
    if !e.is_finite() {
        return None;
    }
    let coarse = base - half + k as f64 * coarse_step_rad;
    // Refine by a fine scan around the coarse winner.
    let fine = coarse_step_rad / 20.0;
    let (kf, _) = scan(coarse - 20.0 * fine, fine, 40);
    let phi_best = coarse + (kf as f64 - 20.0) * fine;
    let normal = Vec2::from_angle(phi_best);
    let ball_out = model(normal);
    let error_rad = if ball_out.norm() < 1e-6 {
        f64::INFINITY
    } else {
        wrap_angle(ball_out.angle() - want).abs()
    };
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
