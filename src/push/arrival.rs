//! When a ball rolling with constant deceleration reaches a point (report eq. 3.6).

/// Eq. 3.6: t_b = −(|v| − √(|v|² − 2·d_b·s_b)) / d_b with d_b = −`decel_mps2` < 0.
/// `None` when the ball stops before covering `distance_m`.
pub fn arrival_time(speed_mps: f64, decel_mps2: f64, distance_m: f64) -> Option<f64> {
    if distance_m <= 0.0 {
        return Some(0.0);
    }
    if speed_mps <= 0.0 {
        return None;
    }
    if decel_mps2 <= 1e-9 {
        return Some(distance_m / speed_mps);
    }
    let disc = speed_mps * speed_mps - 2.0 * decel_mps2 * distance_m;
    (disc >= 0.0).then(|| (speed_mps - disc.sqrt()) / decel_mps2)
}

/// Eq. 3.7: the pusher's speed |v_t| = s / t_b so it covers `distance_m` as the ball arrives.
/// (`report2013` measures s from the robot's centre, `report2014` from its push face, §3.3.)
pub fn pusher_speed(distance_m: f64, t_b_s: f64) -> f64 {
    distance_m.max(0.0) / t_b_s.max(0.05)
}

/// Speed left after rolling `distance_m`; 0 if it stops first.
pub fn speed_after(speed_mps: f64, decel_mps2: f64, distance_m: f64) -> f64 {
    (speed_mps * speed_mps - 2.0 * decel_mps2 * distance_m)
        .max(0.0)
        .sqrt()
}

/// The start speed that leaves `arrival_mps` after `distance_m` (the inverse of `speed_after`).
pub fn start_speed_for(arrival_mps: f64, decel_mps2: f64, distance_m: f64) -> f64 {
    (arrival_mps * arrival_mps + 2.0 * decel_mps2 * distance_m.max(0.0)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_3_6_hand_worked() {
        // v = 3 m/s, a = 0.6 m/s², s = 4 m: √(9 − 4.8) = 2.049390, t = 0.950610 / 0.6.
        let t = arrival_time(3.0, 0.6, 4.0).unwrap();
        assert!((t - 1.584350).abs() < 1e-6, "{t}");
        // Without deceleration it is distance over speed.
        assert!((arrival_time(2.0, 0.0, 3.0).unwrap() - 1.5).abs() < 1e-12);
        // 2 m/s stops after 3.33 m at 0.6 m/s²: never reaches 4 m.
        assert!(arrival_time(2.0, 0.6, 4.0).is_none());
    }

    #[test]
    fn eq_3_7_hand_worked() {
        // The face 1.2 m from its target, the ball there in 1.584350 s (eq. 3.6 above).
        assert!((pusher_speed(1.2, 1.584350) - 0.757408).abs() < 1e-6);
        // A ball about to arrive does not ask for infinite speed.
        assert!(pusher_speed(1.0, 0.0).is_finite());
    }

    #[test]
    fn speeds_invert() {
        let v = start_speed_for(2.0, 0.6, 4.0);
        assert!((v - (4.0f64 + 4.8).sqrt()).abs() < 1e-12);
        assert!((speed_after(v, 0.6, 4.0) - 2.0).abs() < 1e-12);
    }
}
