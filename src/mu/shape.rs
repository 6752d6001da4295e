//! The primitives mu-fields are made of, each valued in [0, 1].

use crate::geom::Vec2;

#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Gaussian bell (report Figure 2.5).
    Gauss { centre: Vec2, sigma_m: f64 },
    /// 1 inside an ellipse, fading to 0 over `edge_m` beyond it.
    Ellipse {
        centre: Vec2,
        major_dir: Vec2,
        a_m: f64,
        b_m: f64,
        edge_m: f64,
    },
    /// 1 on the side `normal` points to, 0 on the other, over a soft edge.
    HalfPlane {
        point: Vec2,
        normal: Vec2,
        edge_m: f64,
    },
    /// 1 inside a rotated rectangle, fading over `edge_m`.
    Rect {
        centre: Vec2,
        major_dir: Vec2,
        half_len_m: f64,
        half_width_m: f64,
        edge_m: f64,
    },
}

/// Smooth step from 0 (x ≪ 0) to 1 (x ≫ 0) over about `edge`.
fn soft_step(x: f64, edge: f64) -> f64 {
    let e = edge.max(1e-6);
    1.0 / (1.0 + (-x / e).exp())
}

impl Shape {
    pub fn value(&self, p: Vec2) -> f64 {
        match *self {
            Shape::Gauss { centre, sigma_m } => {
                let s = sigma_m.max(1e-6);
                (-(p - centre).norm_sq() / (2.0 * s * s)).exp()
            }
            Shape::Ellipse {
                centre,
                major_dir,
                a_m,
                b_m,
                edge_m,
            } => {
                let d = p - centre;
                let u = d.dot(major_dir) / a_m.max(1e-6);
                let v = d.dot(major_dir.perp()) / b_m.max(1e-6);
                // Outside distance in units of the minor axis, so the edge is in metres.
                let rho = (u * u + v * v).sqrt();
                soft_step((1.0 - rho) * b_m, edge_m)
            }
            Shape::HalfPlane {
                point,
                normal,
                edge_m,
            } => soft_step((p - point).dot(normal), edge_m),
            Shape::Rect {
                centre,
                major_dir,
                half_len_m,
                half_width_m,
                edge_m,
            } => {
                let d = p - centre;
                let u = d.dot(major_dir).abs();
                let v = d.dot(major_dir.perp()).abs();
                soft_step(half_len_m - u, edge_m) * soft_step(half_width_m - v, edge_m)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_have_the_right_shape() {
        let g = Shape::Gauss {
            centre: Vec2::ZERO,
            sigma_m: 1.0,
        };
        assert!((g.value(Vec2::ZERO) - 1.0).abs() < 1e-12);
        assert!((g.value(Vec2::new(1.0, 0.0)) - (-0.5f64).exp()).abs() < 1e-12);
        let e = Shape::Ellipse {
            centre: Vec2::ZERO,
            major_dir: Vec2::new(0.0, 1.0),
            a_m: 3.0,
            b_m: 1.0,
            edge_m: 0.05,
        };
        assert!(e.value(Vec2::new(0.0, 2.0)) > 0.99);
        assert!(e.value(Vec2::new(1.5, 0.0)) < 0.01);
        assert!((e.value(Vec2::new(1.0, 0.0)) - 0.5).abs() < 1e-9);
        let h = Shape::HalfPlane {
            point: Vec2::ZERO,
            normal: Vec2::new(0.0, 1.0),
            edge_m: 0.1,
        };
        assert!(h.value(Vec2::new(0.0, 1.0)) > 0.99 && h.value(Vec2::new(0.0, -1.0)) < 0.01);
        let r = Shape::Rect {
            centre: Vec2::ZERO,
            major_dir: Vec2::new(1.0, 0.0),
            half_len_m: 2.0,
            half_width_m: 0.5,
            edge_m: 0.02,
        };
        assert!(r.value(Vec2::new(1.9, 0.4)) > 0.9);
        assert!(r.value(Vec2::new(2.2, 0.0)) < 0.01);
    }
}
