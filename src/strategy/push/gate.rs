//! Whether a depth pass + dynamic push may work from here, and how good a chance it is.

use super::super::{TeamFrame, TeamPlayInput, TeamRole};
use crate::play::{PassRace, SpotQuery};

/// Whether a depth pass + dynamic push may work from here (the lab's drill family: 97–98 % of
/// the pushes tried with the passer in its own half or midfield, the pusher ahead, up to three
/// defenders about): the ball in the passer's region, the assist in or near the attacking half
/// and not marked. Gives how free the assist is (0–1) and the query of the spot search that
/// must also find a spot the passer's own search would take (`push_spots`: a lane past the
/// opponents standing now, a turn the push can make, an open part of the goal from it; run
/// beside the ticks by `PushChance`). `restart`: our restart, prepared as a set play.
pub fn push_gate<'a>(
    c: &TeamPlayInput<'a>,
    frame: TeamFrame,
    restart: bool,
) -> Option<(f64, SpotQuery<'a>)> {
    let b = c.ball?;
    let field = &c.cfg.field;
    let hl = field.half_length();
    let bt = frame.to_team(b.pos);
    // A throw-in is taken on the side line; in open play a ball that near the line is pressed
    // against it.
    let line_m = if restart { 0.0 } else { 1.0 };
    let far_y = if restart { hl } else { hl * 0.25 };
    if !(-hl * 0.7..=far_y).contains(&bt.y) || bt.x.abs() > field.half_width() - line_m {
        return None;
    }
    let assist = c.mate_in(TeamRole::AttackerAssist)?;
    // The passer plans a spot the pusher reaches in time: it need not be there yet, only on its
    // way up (the family's pushers start anywhere in the attacking half, level with the ball).
    let at = frame.to_team(assist.pos);
    if !restart && (at.y < -1.0 || at.y - bt.y < 1.0) {
        return None;
    }
    let marked = c
        .obstacles
        .iter()
        .map(|o| o.centre.distance(assist.pos) - o.radius_m)
        .fold(f64::INFINITY, f64::min);
    let free = ((marked - 0.4) / 1.0).clamp(0.0, 1.0);
    if free == 0.0 {
        return None;
    }
    let q = SpotQuery {
        field,
        params: &c.cfg.play.depth_pass,
        ball: b.pos,
        pusher: assist.pos,
        push_target: field.goal_centre(frame.attacked_goal()),
        aim_open_goal: true,
        obstacles: c.obstacles,
        ball_radius_m: c.cfg.ball_radius_m,
        race: Some(PassRace::of(c.cfg)),
    };
    Some((free, q))
}

/// The push's chance, 0.9 · free · (0.6 + 0.4 · the spot's value), for an assist `free` (from
/// `push_gate`) and the best spot the search found. Without such a spot the passer declines
/// after its budget and the ball has waited for nothing: in games the ball player is pressed,
/// and of the pushes chosen on lanes to the assist alone 18 of 19 were declined.
pub fn chance_of(free: f64, best_spot_value: Option<f64>) -> f64 {
    best_spot_value.map_or(0.0, |v| 0.9 * free * (0.6 + 0.4 * v.clamp(0.0, 1.0)))
}
