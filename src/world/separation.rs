//! Robots never overlap robots, obstacles, goals, or leave the floor. Each robot's collision
//! shape is the circle around its footprint, so footprints cannot overlap either.

use super::World;
use crate::field::GoalSide;
use crate::geom::Vec2;
use crate::physics::separation::{circle_box, circle_circle, remove_approach};

pub(super) fn keep_apart(w: &mut World) {
    let rb = w.params.robot.body_radius_m();
    let n = w.robots.len();
    for i in 0..n {
        for j in (i + 1)..n {
            let (pi, pj) = (w.robots[i].pose.pos, w.robots[j].pose.pos);
            if let Some((dir, depth)) = circle_circle(pi, rb, pj, rb) {
                w.robots[i].pose.pos += dir * (depth / 2.0);
                w.robots[j].pose.pos -= dir * (depth / 2.0);
                w.robots[i].vel.v_mps = remove_approach(w.robots[i].vel.v_mps, dir);
                w.robots[j].vel.v_mps = remove_approach(w.robots[j].vel.v_mps, -dir);
            }
        }
    }
    let boxes = [
        w.field.goal_box(GoalSide::PlusY),
        w.field.goal_box(GoalSide::MinusY),
    ];
    let hx = w.field.half_width() + w.field.runoff_m - rb;
    let hy = w.field.half_length() + w.field.runoff_m - rb;
    for r in &mut w.robots {
        for o in &w.obstacles {
            if let Some((dir, depth)) = circle_circle(r.pose.pos, rb, o.pos, o.radius_m) {
                r.pose.pos += dir * depth;
                r.vel.v_mps = remove_approach(r.vel.v_mps - o.vel, dir) + o.vel;
            }
        }
        for (min, max) in boxes {
            if let Some((dir, depth)) = circle_box(r.pose.pos, rb, min, max) {
                r.pose.pos += dir * depth;
                r.vel.v_mps = remove_approach(r.vel.v_mps, dir);
            }
        }
        let clamped = Vec2::new(r.pose.pos.x.clamp(-hx, hx), r.pose.pos.y.clamp(-hy, hy));
        if clamped != r.pose.pos {
            if clamped.x != r.pose.pos.x {
                r.vel.v_mps.x = 0.0;
            }
            if clamped.y != r.pose.pos.y {
                r.vel.v_mps.y = 0.0;
            }
            r.pose.pos = clamped;
        }
    }
}
