//! Goal and out, as the laws of the game define them: the whole ball over the line.

use super::{Event, EventKind, World};
use crate::clock::micros_to_s;
use crate::field::GoalSide;
use dynpush_proto::Team;

pub(super) fn goal_and_out(w: &mut World, events: &mut Vec<Event>) {
    if !w.ball.in_play {
        return;
    }
    let r = w.params.ball.radius_m;
    let p = w.ball.pos;
    let f = &w.field;
    let over_goal_line = p.y.abs() >= f.half_length() + r;
    let between_posts = p.x.abs() < f.goal_width_m / 2.0;
    let t_s = micros_to_s(w.t_us);
    if over_goal_line && between_posts {
        let side = if p.y > 0.0 {
            GoalSide::PlusY
        } else {
            GoalSide::MinusY
        };
        let mut e = Event::new(t_s, EventKind::Goal, p);
        e.goal = Some(side);
        // Scenarios put team A attacking +y.
        e.team = Some(match side {
            GoalSide::PlusY => Team::A,
            GoalSide::MinusY => Team::B,
        });
        events.push(e);
        w.ball.in_play = false;
    } else if over_goal_line || p.x.abs() >= f.half_width() + r {
        events.push(Event::new(t_s, EventKind::Out, p));
        w.ball.in_play = false;
    }
}
