//! The keeper: on its line between the ball and the goal centre, and onto the ball's predicted
//! path when a shot comes (the ball filter's constant-deceleration prediction). A slow ball in
//! its box that no opponent is on, or the ball in its handler, it plays itself (a pass out).

use super::ball_player::play_ball;
use super::{Planners, RoleContext};
use crate::field::Field;
use crate::fusion::BallEstimate;
use crate::geom::{Pose2, Vec2};
use crate::play::PlayOutput;
use crate::strategy::action::TeamAction;
use crate::strategy::TeamFrame;

/// The keeper's line, this far in front of the goal line.
const LINE_M: f64 = 0.45;
/// A ball this fast toward our goal line is a shot to stop.
const SHOT_SPEED_MPS: f64 = 0.8;

/// The box the keeper plays the ball in: this deep from the goal line, this wide beside the
/// posts.
const BOX_DEPTH_M: f64 = 2.0;
const BOX_BESIDE_POSTS_M: f64 = 0.8;
/// A ball slower than this in the box is the keeper's to play.
const PLAYABLE_MPS: f64 = 0.6;

pub fn plan(x: &RoleContext, s: &mut Planners) -> TeamAction {
    let c = x.c;
    let field = &c.cfg.field;
    let in_box = c.ball_pos().is_some_and(|b| {
        let t = x.frame.to_team(b);
        t.y < -field.half_length() + BOX_DEPTH_M
            && t.x.abs() < field.goal_width_m / 2.0 + BOX_BESIDE_POSTS_M
    });
    let slow = c.ball.is_some_and(|b| b.vel.norm() < PLAYABLE_MPS);
    if x.ball_free_play() && (c.held || (in_box && slow && !x.read.opponent_on_ball)) {
        return TeamAction::play(play_ball(x, s, true, false, 0.0).0);
    }
    let t = keeper_target(x.frame, field, c.ball.as_ref());
    s.target = Some(t.pos);
    TeamAction::play(PlayOutput::goto(t, c.cfg.robot.v_max_mps, false))
}

/// Where the keeper stands, facing the ball; `ball` in the field frame.
pub fn keeper_target(frame: TeamFrame, field: &Field, ball: Option<&BallEstimate>) -> Pose2 {
    let hl = field.half_length();
    let line_y = -hl + LINE_M;
    let reach = field.goal_width_m / 2.0 - 0.15;
    let home = Vec2::new(0.0, line_y);
    let Some(b) = ball else {
        return Pose2 {
            pos: frame.to_field(home),
            heading_rad: frame.heading_to_field(std::f64::consts::FRAC_PI_2),
        };
    };
    let p = frame.to_team(b.pos);
    let v = frame.to_team(b.vel);
    let x = if v.y < -SHOT_SPEED_MPS && p.y > line_y {
        // Where the ball crosses our line (rolling straight; it slows, it does not turn).
        let t_line = (line_y - p.y) / v.y;
        (p.x + v.x * t_line).clamp(-reach - 0.3, reach + 0.3)
    } else {
        // On the line from the ball to the goal centre, cut by the keeper's line.
        let goal = Vec2::new(0.0, -hl);
        let d = p - goal;
        if d.y > 1e-3 {
            (goal.x + d.x * (LINE_M / d.y)).clamp(-reach, reach)
        } else {
            p.x.clamp(-reach, reach)
        }
    };
    let pos = Vec2::new(x, line_y);
    let facing = (p - pos).angle();
    Pose2 {
        pos: frame.to_field(pos),
        heading_rad: frame.heading_to_field(facing),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynpush_proto::Team;

    fn ball(p: Vec2, v: Vec2) -> BallEstimate {
        BallEstimate {
            pos: p,
            vel: v,
            decel_mps2: 0.6,
            pos_sigma_m: 0.02,
            vel_sigma_mps: 0.05,
            t_us: 0,
        }
    }

    #[test]
    fn covers_the_angle_and_meets_the_shot() {
        let f = Field::MSL2014;
        let a = TeamFrame::of(Team::A);
        let t = keeper_target(a, &f, Some(&ball(Vec2::new(3.0, -5.0), Vec2::ZERO)));
        assert!(t.pos.x > 0.0 && t.pos.x < 1.0 && (t.pos.y + 8.55).abs() < 1e-9);
        // A shot from the right toward the left post: the keeper goes left.
        let shot = ball(Vec2::new(3.0, -5.0), Vec2::new(-3.8, -4.0) * 0.8);
        let t = keeper_target(a, &f, Some(&shot));
        assert!(t.pos.x < 0.0, "{t:?}");
        // Team B defends +y: the same picture turned.
        let b = TeamFrame::of(Team::B);
        let t = keeper_target(b, &f, Some(&ball(Vec2::new(-3.0, 5.0), Vec2::ZERO)));
        assert!(t.pos.x < 0.0 && (t.pos.y - 8.55).abs() < 1e-9, "{t:?}");
    }
}
