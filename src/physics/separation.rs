//! Keeping bodies apart: circles against circles and against axis-aligned boxes.

use crate::geom::Vec2;

/// How far, and along which unit vector, circle `a` must move to stop overlapping circle `b`.
pub fn circle_circle(a: Vec2, ra: f64, b: Vec2, rb: f64) -> Option<(Vec2, f64)> {
    let d = a - b;
    let dist = d.norm();
    let overlap = ra + rb - dist;
    if overlap <= 0.0 {
        return None;
    }
    // Coincident centres: pick a fixed direction so the result stays deterministic.
    let n = d.normalized().unwrap_or(Vec2::new(1.0, 0.0));
    Some((n, overlap))
}

/// How far, and along which unit vector, a circle must move to leave the box `[min, max]`.
pub fn circle_box(c: Vec2, r: f64, min: Vec2, max: Vec2) -> Option<(Vec2, f64)> {
    let q = Vec2::new(c.x.clamp(min.x, max.x), c.y.clamp(min.y, max.y));
    let d = c - q;
    let dist = d.norm();
    if dist > 1e-12 {
        return (dist < r).then(|| (d * (1.0 / dist), r - dist));
    }
    // Centre inside the box: leave by the nearest side.
    let exits = [
        (Vec2::new(-1.0, 0.0), c.x - min.x),
        (Vec2::new(1.0, 0.0), max.x - c.x),
        (Vec2::new(0.0, -1.0), c.y - min.y),
        (Vec2::new(0.0, 1.0), max.y - c.y),
    ];
    let (n, depth) = exits
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("four sides");
    Some((n, depth + r))
}

/// Removes the part of `v` that moves into a surface with outward normal `n`.
pub fn remove_approach(v: Vec2, n: Vec2) -> Vec2 {
    let vn = v.dot(n);
    if vn < 0.0 {
        v - n * vn
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_circles_separate() {
        let (n, d) = circle_circle(Vec2::new(0.5, 0.0), 0.3, Vec2::ZERO, 0.3).unwrap();
        assert!((n - Vec2::new(1.0, 0.0)).norm() < 1e-12);
        assert!((d - 0.1).abs() < 1e-12);
        assert!(circle_circle(Vec2::new(0.7, 0.0), 0.3, Vec2::ZERO, 0.3).is_none());
    }

    #[test]
    fn circle_leaves_box() {
        let (n, d) = circle_box(
            Vec2::new(0.0, -0.2),
            0.3,
            Vec2::new(-1.0, 0.0),
            Vec2::new(1.0, 1.0),
        )
        .unwrap();
        assert!((n - Vec2::new(0.0, -1.0)).norm() < 1e-12);
        assert!((d - 0.1).abs() < 1e-12);
        let (n, d) = circle_box(
            Vec2::new(0.0, 0.1),
            0.3,
            Vec2::new(-1.0, 0.0),
            Vec2::new(1.0, 1.0),
        )
        .unwrap();
        assert!((n - Vec2::new(0.0, -1.0)).norm() < 1e-12);
        assert!((d - 0.4).abs() < 1e-12);
    }
}
