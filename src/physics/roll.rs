//! A rolling ball slows at a constant rate along its velocity and stops; it never reverses.

use crate::geom::Vec2;

pub fn roll(v: Vec2, decel_mps2: f64, dt_s: f64) -> Vec2 {
    let speed = v.norm();
    let dv = decel_mps2 * dt_s;
    if speed <= dv {
        Vec2::ZERO
    } else {
        v * ((speed - dv) / speed)
    }
}

/// Distance a ball at `speed` rolls before it stops.
pub fn stopping_distance(speed_mps: f64, decel_mps2: f64) -> f64 {
    if decel_mps2 <= 0.0 {
        f64::INFINITY
    } else {
        speed_mps * speed_mps / (2.0 * decel_mps2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stops_where_the_closed_form_says() {
        let mut p = Vec2::ZERO;
        let mut v = Vec2::new(3.0, 0.0);
        let dt = 0.001;
        while v.norm() > 0.0 {
            v = roll(v, 0.6, dt);
            p += v * dt;
        }
        assert!((p.x - stopping_distance(3.0, 0.6)).abs() < 0.01, "{}", p.x);
    }
}
