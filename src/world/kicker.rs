//! Kicker and ball handler.

use super::{Event, EventKind, World};
use crate::clock::micros_to_s;
use crate::geom::Vec2;

/// Fires the kicker of a robot that holds the ball and was told to kick, once per charge.
pub(super) fn handle_commands(w: &mut World, events: &mut Vec<Event>) {
    let t = w.t_us;
    let Some(i) = w.ball.held_by else {
        return;
    };
    let (handler_on, effort, ready) = {
        let r = &w.robots[i];
        (
            r.active.handler_on,
            r.active.kick_effort,
            t >= r.kick_ready_at_us,
        )
    };
    let p = &w.params;
    // The kicker is the robot's team's (its profile); the mouth and the ball are the world's.
    let kicker = &w.team_hw[w.robots[i].team.index()].kicker;
    let block_us = (p.handler.release_block_s * 1e6) as u64;
    if effort > 0.0 && ready {
        let speed = (kicker.speed_for_effort(effort)
            * (1.0 + w.kick_rng.normal(kicker.speed_sigma_rel)))
        .max(0.0);
        let dir = w.robots[i].pose.heading_rad
            + w.kick_rng.normal(kicker.direction_sigma_deg.to_radians());
        let r = &mut w.robots[i];
        // The ball leaves from just in front of the mouth, so it does not start in contact.
        let start = r.pose.robot_to_field(Vec2::new(
            p.robot.face_distance_m + p.ball.radius_m + 1e-3,
            0.0,
        ));
        let v_in = w.ball.vel;
        w.ball.vel = r.point_velocity(start) + Vec2::from_angle(dir) * speed;
        w.ball.pos = start;
        w.ball.held_by = None;
        w.ball.last_touch = Some(i);
        r.kick_ready_at_us = t + (kicker.recharge_s * 1e6) as u64;
        r.handler_blocked_until_us = t + block_us;
        let mut e = Event::new(micros_to_s(t), EventKind::Kick, start);
        e.robot = Some(r.name());
        e.ball_vel_in = Some(v_in.to_array());
        e.ball_vel_out = Some(w.ball.vel.to_array());
        events.push(e);
    } else if !handler_on {
        w.ball.held_by = None;
        w.robots[i].handler_blocked_until_us = t + block_us / 3;
    }
}

/// A robot with its handler on catches a ball that is in its mouth and slow relative to it.
pub(super) fn handler_capture(w: &mut World) {
    if w.ball.held_by.is_some() || !w.ball.in_play {
        return;
    }
    let p = &w.params;
    let front = p.robot.face_distance_m + p.ball.radius_m;
    for (i, r) in w.robots.iter().enumerate() {
        if !r.active.handler_on || w.t_us < r.handler_blocked_until_us {
            continue;
        }
        let q = r.pose.field_to_robot(w.ball.pos);
        let in_mouth = q.x >= front - p.robot.mouth_depth_m - 0.01
            && q.x <= front + p.handler.capture_reach_m
            && q.y.abs() <= p.robot.mouth_half_width_m;
        if in_mouth
            && (w.ball.vel - r.point_velocity(w.ball.pos)).norm() <= p.handler.capture_speed_mps
        {
            w.ball.held_by = Some(i);
            w.ball.last_touch = Some(i);
            return;
        }
    }
}
