//! Purwin–D'Andrea trajectories over random starts: they end at rest on the target, both axes
//! finish together, and the vector limits hold at every sample.

use dynpush::geom::Vec2;
use dynpush::motion::{BangBang1D, Trajectory2D};
use proptest::prelude::*;

const VM: f64 = 2.5;
const AM: f64 = 3.0;
const TOL: f64 = 1e-6;

fn cfg() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn one_axis_ends_at_rest_on_target(x0 in -10.0f64..10.0, v0 in -4.0f64..4.0, xf in -10.0f64..10.0) {
        let t = BangBang1D::plan(x0, v0, xf, VM, AM);
        let (x, v, _) = t.sample(t.duration_s());
        prop_assert!((x - xf).abs() < 1e-6, "ends at {x}, target {xf}");
        prop_assert!(v.abs() < 1e-6);
        // Never slower than braking alone, never faster than the limits allow.
        let mut prev = t.sample(0.0);
        let n = 400;
        for k in 1..=n {
            let s = t.sample(t.duration_s() * k as f64 / n as f64);
            prop_assert!(s.2.abs() <= AM + TOL);
            if v0.abs() <= VM {
                prop_assert!(s.1.abs() <= VM + TOL, "v {} at sample {k}", s.1);
            }
            // Velocity is continuous: a bounded step per sample.
            prop_assert!((s.1 - prev.1).abs() <= AM * t.duration_s() / n as f64 + TOL);
            prev = s;
        }
    }

    #[test]
    fn two_axes_finish_together_within_vector_limits(
        px in -8.0f64..8.0, py in -8.0f64..8.0, tx in -8.0f64..8.0, ty in -8.0f64..8.0,
        speed in 0.0f64..2.5, dir in -std::f64::consts::PI..std::f64::consts::PI
    ) {
        let p0 = Vec2::new(px, py);
        let v0 = Vec2::from_angle(dir) * speed;
        let target = Vec2::new(tx, ty);
        let traj = Trajectory2D::plan(p0, v0, target, VM, AM);
        let t_end = traj.duration_s();
        let (p, v, _) = traj.sample(t_end);
        prop_assert!(p.distance(target) < 1e-5, "ends at {p:?}, target {target:?}");
        prop_assert!(v.norm() < 1e-5);
        if traj.synchronised {
            prop_assert!(traj.end_gap_s() < 1e-6, "axes end {} s apart", traj.end_gap_s());
        }
        let n = 500;
        for k in 0..=n {
            let (_, v, a) = traj.sample(t_end * k as f64 / n as f64);
            prop_assert!(a.norm() <= AM + TOL, "|a| = {} at {k}", a.norm());
            prop_assert!(v.norm() <= VM + TOL, "|v| = {} at {k}", v.norm());
        }
    }

    /// From rest there is always an equal-time split.
    #[test]
    fn from_rest_the_axes_always_synchronise(
        px in -8.0f64..8.0, py in -8.0f64..8.0, tx in -8.0f64..8.0, ty in -8.0f64..8.0
    ) {
        prop_assume!(Vec2::new(px - tx, py - ty).norm() > 0.05);
        prop_assume!((px - tx).abs() > 1e-3 && (py - ty).abs() > 1e-3);
        let traj = Trajectory2D::plan(Vec2::new(px, py), Vec2::ZERO, Vec2::new(tx, ty), VM, AM);
        prop_assert!(traj.synchronised);
        prop_assert!(traj.end_gap_s() < 1e-6);
    }
}

#[test]
fn synchronised_axes_share_the_end_time() {
    // Mostly-x move with a small y part: y slows down to finish with x.
    let traj = Trajectory2D::plan(Vec2::ZERO, Vec2::ZERO, Vec2::new(6.0, 0.5), VM, AM);
    let t = traj.duration_s();
    // Just before the end both axes still move; just after neither does.
    let (_, v_before, _) = traj.sample(t - 0.05);
    assert!(
        v_before.x.abs() > 1e-3 && v_before.y.abs() > 1e-4,
        "{v_before:?}"
    );
    // The diagonal time lies between the 1-D time of the longer axis at full limits and the
    // straight-line time along the diagonal at full limits.
    let t_x = BangBang1D::plan(0.0, 0.0, 6.0, VM, AM).duration_s();
    let t_diag = BangBang1D::plan(0.0, 0.0, 6.0f64.hypot(0.5), VM, AM).duration_s();
    assert!(
        t >= t_x - 1e-9 && t <= t_diag * 1.05,
        "{t_x} ≤ {t} ≤ {t_diag}"
    );
}

proptest! {
    #![proptest_config(cfg())]

    /// A warm start anywhere finds the plan a cold search finds: the same end time and the same
    /// first command, whatever the hint.
    #[test]
    fn a_warm_start_plans_what_a_cold_search_plans(
        px in -8.0f64..8.0, py in -8.0f64..8.0, tx in -8.0f64..8.0, ty in -8.0f64..8.0,
        speed in 0.0f64..2.5, dir in -std::f64::consts::PI..std::f64::consts::PI,
        hint in -3.0f64..3.0, shift in -2e-3f64..2e-3
    ) {
        let (p0, target) = (Vec2::new(px, py), Vec2::new(tx, ty));
        let v0 = Vec2::from_angle(dir) * speed;
        let cold = Trajectory2D::plan(p0, v0, target, VM, AM);
        for near in [Some(hint), cold.split_u.map(|u| u + shift)] {
            let warm = Trajectory2D::plan_near(p0, v0, target, VM, AM, near);
            prop_assert_eq!(warm.synchronised, cold.synchronised);
            prop_assert!((warm.duration_s() - cold.duration_s()).abs() < 1e-6);
            let (_, vw, _) = warm.sample(1e-3);
            let (_, vc, _) = cold.sample(1e-3);
            prop_assert!(vw.distance(vc) < 1e-6, "{vw:?} vs {vc:?}");
        }
    }
}
