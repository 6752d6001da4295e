//! The free ball against everything solid: robot housings, obstacles, goal posts and nets.

use super::{Event, EventKind, World};
use crate::clock::micros_to_s;
use crate::field::GoalSide;
use crate::geom::{closest_on_segment, Vec2};
use crate::params::ContactModel;
use crate::physics::bounce::{bounce, Surface};
use crate::physics::footprint::Face;
use crate::push::bounce_model::report_model;

/// Impacts slower than this are resting contact, not events.
const EVENT_MIN_APPROACH_MPS: f64 = 0.05;

/// One impact about to be resolved.
struct Touch {
    surface: Surface,
    restitution: f64,
    /// The robot (index, name) and the face touched, for robots.
    robot: Option<(usize, String, Face)>,
    /// What was touched otherwise.
    object: Option<&'static str>,
    /// Use the report's law instead of physics (robot housings only, when configured).
    report_law: bool,
}

pub(super) fn resolve(w: &mut World, events: &mut Vec<Event>) {
    let r_ball = w.params.ball.radius_m;
    let t_s = micros_to_s(w.t_us);
    let c = w.params.contact.clone();
    // Housings touched (robot, normal, surface velocity), this step and the one before: a
    // ball between two closing housings would take (1 + e) of their closing speed at every
    // bounce, a millisecond apart, and leave at 11 m/s (seen in 5v5 games); pinched, it moves
    // with them instead.
    let mut housings: Vec<(usize, Vec2, Vec2)> = w
        .last_housing
        .filter(|h| w.t_us.saturating_sub(h.3) <= 2 * super::DT_US)
        .map(|(i, n, v, _)| (i, n, v))
        .into_iter()
        .collect();
    let before = housings.len();
    for i in 0..w.robots.len() {
        let robot = &w.robots[i];
        let p_robot = robot.pose.field_to_robot(w.ball.pos);
        let near = w.footprint.nearest(p_robot);
        if near.signed_distance >= r_ball {
            continue;
        }
        let normal = near.normal.rotated(robot.pose.heading_rad);
        let contact = robot.pose.robot_to_field(near.point);
        w.ball.pos += normal * (r_ball - near.signed_distance);
        let touch = Touch {
            surface: Surface {
                velocity: robot.point_velocity(contact),
                normal,
            },
            restitution: c.restitution,
            robot: Some((i, robot.name(), near.face)),
            object: None,
            report_law: c.model == ContactModel::Report,
        };
        housings.push((i, normal, touch.surface.velocity));
        hit(w, events, t_s, touch);
    }
    if housings.len() > before {
        if let Some(v) = pinched(&housings) {
            w.ball.vel = v;
        }
        w.last_housing = housings.last().map(|&(i, n, v)| (i, n, v, w.t_us));
    }
    let solid = |surface: Surface, restitution: f64, object: &'static str| Touch {
        surface,
        restitution,
        robot: None,
        object: Some(object),
        report_law: false,
    };
    for k in 0..w.obstacles.len() {
        let o = &w.obstacles[k];
        if let Some(n) = (w.ball.pos - o.pos).normalized() {
            let overlap = r_ball + o.radius_m - w.ball.pos.distance(o.pos);
            if overlap > 0.0 {
                w.ball.pos += n * overlap;
                let touch = solid(
                    Surface {
                        velocity: o.vel,
                        normal: n,
                    },
                    c.post_restitution,
                    "obstacle",
                );
                hit(w, events, t_s, touch);
            }
        }
    }
    for side in [GoalSide::PlusY, GoalSide::MinusY] {
        for post in w.field.posts(side) {
            let overlap = r_ball + w.field.post_radius_m - w.ball.pos.distance(post);
            if let (true, Some(n)) = (overlap > 0.0, (w.ball.pos - post).normalized()) {
                w.ball.pos += n * overlap;
                let touch = solid(
                    Surface {
                        velocity: Vec2::ZERO,
                        normal: n,
                    },
                    c.post_restitution,
                    "post",
                );
                hit(w, events, t_s, touch);
            }
        }
        for (a, b) in net_segments(w, side) {
            let (q, _) = closest_on_segment(w.ball.pos, a, b);
            let d = w.ball.pos.distance(q);
            if let (true, Some(n)) = (d < r_ball, (w.ball.pos - q).normalized()) {
                w.ball.pos += n * (r_ball - d);
                let touch = solid(
                    Surface {
                        velocity: Vec2::ZERO,
                        normal: n,
                    },
                    c.net_restitution,
                    "net",
                );
                hit(w, events, t_s, touch);
            }
        }
    }
}

/// Two robots' housings pressing on the ball from opposite sides: the ball takes their mean
/// velocity.
fn pinched(housings: &[(usize, Vec2, Vec2)]) -> Option<Vec2> {
    housings.iter().enumerate().find_map(|(k, &(ia, na, va))| {
        housings[k + 1..]
            .iter()
            .find(|(ib, nb, _)| *ib != ia && na.dot(*nb) < PINCH_COS)
            .map(|&(_, _, vb)| (va + vb) * 0.5)
    })
}

/// Normals further apart than this (≈ 107°) press the ball from opposite sides.
const PINCH_COS: f64 = -0.3;

/// The net: two side walls from the posts back, and the back wall.
fn net_segments(w: &World, side: GoalSide) -> [(Vec2, Vec2); 3] {
    let f = &w.field;
    let s = side.sign();
    let x = f.goal_width_m / 2.0 + f.post_radius_m;
    let y0 = s * f.half_length();
    let y1 = s * (f.half_length() + f.goal_depth_m);
    [
        (Vec2::new(-x, y0), Vec2::new(-x, y1)),
        (Vec2::new(x, y0), Vec2::new(x, y1)),
        (Vec2::new(-x, y1), Vec2::new(x, y1)),
    ]
}

fn hit(w: &mut World, events: &mut Vec<Event>, t_s: f64, touch: Touch) {
    let v_in = w.ball.vel;
    let surface = touch.surface;
    let Some(mut v_out) = bounce(
        v_in,
        surface,
        touch.restitution,
        w.params.contact.friction_mu,
    ) else {
        return;
    };
    if touch.report_law {
        v_out = report_model(v_in, surface.normal, surface.velocity, touch.restitution);
    }
    w.ball.vel = v_out;
    let approach = -(v_in - surface.velocity).dot(surface.normal);
    if approach < EVENT_MIN_APPROACH_MPS {
        return;
    }
    let mut e = Event::new(t_s, EventKind::Contact, w.ball.pos);
    e.ball_vel_in = Some(v_in.to_array());
    e.ball_vel_out = Some(v_out.to_array());
    e.face_vel = Some(surface.velocity.to_array());
    e.normal = Some(surface.normal.to_array());
    e.object = touch.object;
    if let Some((i, name, face)) = touch.robot {
        e.robot = Some(name);
        e.face = Some(face);
        w.ball.last_touch = Some(i);
    }
    events.push(e);
}
