//! The robot's housing as seen from above: a convex octagon in the robot frame (x forward,
//! y left) with the two flat push faces left and right (report Figure 1.1), the ball-handler
//! mouth on the front face, and cut corners between the faces.

use serde::Serialize;

use crate::geom::{closest_on_segment, Vec2};
use crate::params::RobotParams;

/// Which part of the housing the ball touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Face {
    Front,
    Left,
    Back,
    Right,
    Corner,
}

impl Face {
    pub fn is_push_face(self) -> bool {
        matches!(self, Face::Left | Face::Right)
    }
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    a: Vec2,
    b: Vec2,
    /// Outward unit normal.
    normal: Vec2,
    face: Face,
}

#[derive(Debug, Clone)]
pub struct Footprint {
    edges: Vec<Edge>,
    face_distance_m: f64,
}

/// The point of the housing nearest to a query point, in the robot frame.
#[derive(Debug, Clone, Copy)]
pub struct Nearest {
    pub point: Vec2,
    /// Unit vector from the housing toward the query point (outward).
    pub normal: Vec2,
    /// Distance from the housing; negative when the point is inside.
    pub signed_distance: f64,
    pub face: Face,
}

/// Edges nearer than this to their end count as a corner contact.
const CORNER_EPS_M: f64 = 1e-4;

impl Footprint {
    pub fn new(p: &RobotParams) -> Self {
        let h = p.face_distance_m;
        let s = h - p.chamfer_m;
        // Counter-clockwise from the front-right end of the front face.
        let v = [
            Vec2::new(h, -s),
            Vec2::new(h, s),
            Vec2::new(s, h),
            Vec2::new(-s, h),
            Vec2::new(-h, s),
            Vec2::new(-h, -s),
            Vec2::new(-s, -h),
            Vec2::new(s, -h),
        ];
        let faces = [
            Face::Front,
            Face::Corner,
            Face::Left,
            Face::Corner,
            Face::Back,
            Face::Corner,
            Face::Right,
            Face::Corner,
        ];
        let edges = (0..8)
            .filter_map(|i| {
                let a = v[i];
                let b = v[(i + 1) % 8];
                let d = b - a;
                // A zero chamfer leaves zero-length corner edges: drop them.
                let n = Vec2::new(d.y, -d.x).normalized()?;
                Some(Edge {
                    a,
                    b,
                    normal: n,
                    face: faces[i],
                })
            })
            .collect();
        Footprint {
            edges,
            face_distance_m: h,
        }
    }

    pub fn face_distance_m(&self) -> f64 {
        self.face_distance_m
    }

    /// Vertices in order, robot frame (for plots and tests).
    pub fn vertices(&self) -> Vec<Vec2> {
        self.edges.iter().map(|e| e.a).collect()
    }

    /// Nearest point of the housing to `p` (robot frame).
    pub fn nearest(&self, p: Vec2) -> Nearest {
        let inside = self.edges.iter().all(|e| (p - e.a).dot(e.normal) <= 0.0);
        if inside {
            // The face with the least penetration is the way out.
            let (e, depth) = self
                .edges
                .iter()
                .map(|e| (e, (p - e.a).dot(e.normal)))
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .expect("a footprint has edges");
            return Nearest {
                point: p - e.normal * depth,
                normal: e.normal,
                signed_distance: depth,
                face: e.face,
            };
        }
        let mut best: Option<(Nearest, f64)> = None;
        for e in &self.edges {
            let (q, t) = closest_on_segment(p, e.a, e.b);
            let d = q.distance(p);
            if best.as_ref().is_none_or(|(_, bd)| d < *bd) {
                let len = e.a.distance(e.b);
                let at_end = t * len < CORNER_EPS_M || (1.0 - t) * len < CORNER_EPS_M;
                let normal = if at_end {
                    (p - q).normalized().unwrap_or(e.normal)
                } else {
                    e.normal
                };
                let face = if at_end { Face::Corner } else { e.face };
                best = Some((
                    Nearest {
                        point: q,
                        normal,
                        signed_distance: d,
                        face,
                    },
                    d,
                ));
            }
        }
        best.expect("a footprint has edges").0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fp() -> Footprint {
        Footprint::new(&RobotParams::default())
    }

    #[test]
    fn faces_are_where_the_report_puts_them() {
        let f = fp();
        let n = f.nearest(Vec2::new(0.0, 0.5));
        assert_eq!(n.face, Face::Left);
        assert!((n.signed_distance - 0.25).abs() < 1e-12);
        assert!((n.normal - Vec2::new(0.0, 1.0)).norm() < 1e-12);
        assert_eq!(f.nearest(Vec2::new(0.0, -0.4)).face, Face::Right);
        assert_eq!(f.nearest(Vec2::new(0.4, 0.0)).face, Face::Front);
        assert_eq!(f.nearest(Vec2::new(-0.4, 0.0)).face, Face::Back);
        assert_eq!(f.nearest(Vec2::new(0.4, 0.4)).face, Face::Corner);
    }

    #[test]
    fn fits_in_the_msl_box() {
        for v in fp().vertices() {
            assert!(v.x.abs() <= 0.26 && v.y.abs() <= 0.26);
        }
    }

    #[test]
    fn inside_points_get_a_way_out() {
        let n = fp().nearest(Vec2::new(0.0, 0.2));
        assert_eq!(n.face, Face::Left);
        assert!((n.signed_distance + 0.05).abs() < 1e-12);
    }
}
