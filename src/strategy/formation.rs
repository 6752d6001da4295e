//! The formation per game situation (docs/src/architecture/team-play.md; the MRA planner keeps one per game state):
//! where the defenders and the attacker assist stand, as anchors the role assignment measures
//! distances to and the mu-fields start from. Written once in the team frame (attacking +y).

use super::{SetPiece, Situation, TeamFrame};
use crate::field::Field;
use crate::geom::Vec2;

/// Anchors for `TeamRole::FIELD_ORDER` (defender main, attacker assist, defender assist), in the
/// field frame.
pub type Anchors = [Vec2; 3];

/// MSL: at the other team's restart, keep this far from the ball (and 1 m at a dropped ball).
pub const RESTART_DISTANCE_M: f64 = 3.0;
/// Every spot the team play sends a robot to (a formation's anchor, a mu-field's best spot) is
/// this far inside the lines: on the field, with room to turn.
pub const LINE_MARGIN_M: f64 = 0.5;

fn clamp_to_field(field: &Field, p: Vec2) -> Vec2 {
    Vec2::new(
        p.x.clamp(
            -field.half_width() + LINE_MARGIN_M,
            field.half_width() - LINE_MARGIN_M,
        ),
        p.y.clamp(
            -field.half_length() + LINE_MARGIN_M,
            field.half_length() - LINE_MARGIN_M,
        ),
    )
}

/// Moved straight out of a circle around `c`, when inside it.
pub fn outside(p: Vec2, c: Vec2, r: f64) -> Vec2 {
    let d = p - c;
    let n = d.norm();
    if n >= r {
        return p;
    }
    let dir = d.normalized().unwrap_or(Vec2::new(0.0, -1.0));
    c + dir * r
}

pub fn anchors(frame: TeamFrame, field: &Field, s: Situation, ball_field: Vec2) -> Anchors {
    let b = frame.to_team(ball_field);
    spots_in_team_frame(field, s, b).map(|p| frame.to_field(keep_clear(field, s, b, p)))
}

/// The situation's spots in the team frame (attacking +y), `b` the ball there.
fn spots_in_team_frame(field: &Field, s: Situation, b: Vec2) -> Anchors {
    let hl = field.half_length();
    let hw = field.half_width();
    let own_goal = Vec2::new(0.0, -hl);
    // The flank away from the ball: the assist offers width, the second defender the far post.
    let far = if b.x > 0.0 { -1.0 } else { 1.0 };
    match s {
        Situation::Attack | Situation::OurRestart(SetPiece::FreeKick | SetPiece::DropBall) => [
            // Defender main: on the ball–goal line, well behind the ball.
            own_goal + (b - own_goal) * 0.4,
            // Attacker assist: well ahead of the ball, the far side, in their half: where a
            // depth pass can find it (report §3.5).
            Vec2::new(far * 0.3 * hw, (b.y + 5.0).clamp(2.0, hl - 2.5)),
            Vec2::new(-far * 0.35 * hw, (b.y - 3.5).clamp(-hl + 2.0, 1.0)),
        ],
        Situation::Defend | Situation::TheirRestart(SetPiece::FreeKick | SetPiece::DropBall) => {
            [
                own_goal + (b - own_goal) * 0.35,
                // Stays up for the counter, near the centre line.
                Vec2::new(far * 0.3 * hw, (b.y + 3.0).clamp(-1.0, 2.0)),
                Vec2::new(-far * 0.2 * hw, (b.y - 2.5).clamp(-hl + 1.8, -1.0)),
            ]
        }
        Situation::OurRestart(SetPiece::Kickoff) => [
            Vec2::new(-1.5, -hl * 0.55),
            // The receiver of the kick-off pass, in our half beside the circle.
            Vec2::new(-2.5, -0.6),
            Vec2::new(2.0, -hl * 0.35),
        ],
        Situation::TheirRestart(SetPiece::Kickoff) => [
            Vec2::new(0.0, -hl * 0.45),
            Vec2::new(-2.5, -2.6),
            Vec2::new(2.5, -2.6),
        ],
        Situation::OurRestart(SetPiece::GoalKick) => [
            Vec2::new(-far * 2.0, -hl + 3.5),
            // The goal kick is passed out wide to the assist.
            Vec2::new(
                if b.x > 0.0 { 0.55 * hw } else { -0.55 * hw },
                (b.y + 3.5).min(-1.0),
            ),
            Vec2::new(far * 0.5 * hw, -1.0),
        ],
        Situation::OurRestart(SetPiece::ThrowIn | SetPiece::Corner) => {
            // The receiver 2.5 m in from the ball toward the middle and their goal.
            let inward = Vec2::new(-b.x.signum(), 0.0);
            let toward_goal = if b.y > hl - 2.0 { -1.0 } else { 1.0 };
            [
                own_goal + (b - own_goal) * 0.35,
                b + inward * 2.0 + Vec2::new(0.0, toward_goal * 1.2),
                Vec2::new(
                    b.x * 0.2 - b.x.signum() * 2.0,
                    (b.y - 3.0).clamp(-hl + 2.0, hl - 4.0),
                ),
            ]
        }
        Situation::OurRestart(SetPiece::Penalty) => [
            Vec2::new(-2.0, hl - 5.5),
            Vec2::new(2.0, hl - 5.5),
            Vec2::new(0.0, hl - 6.5),
        ],
        Situation::TheirRestart(SetPiece::Penalty) => [
            Vec2::new(-2.0, -hl + 5.5),
            Vec2::new(2.0, -hl + 5.5),
            Vec2::new(0.0, -hl + 6.5),
        ],
        Situation::TheirRestart(_) => [
            // Goal side of the ball, marking the lanes to our goal.
            own_goal + (b - own_goal) * 0.45,
            Vec2::new(far * 0.3 * hw, (b.y + 3.0).clamp(-1.0, 2.0)),
            Vec2::new(-far * 0.25 * hw, (b.y - 2.0).clamp(-hl + 1.8, -1.0)),
        ],
    }
}

/// A spot on the field, and clear of the ball at the other team's restart (its distance and a
/// margin); in our half at a kick-off.
fn keep_clear(field: &Field, s: Situation, b: Vec2, p: Vec2) -> Vec2 {
    let mut p = clamp_to_field(field, p);
    match s {
        Situation::TheirRestart(k) => {
            let r = if k == SetPiece::DropBall {
                1.0
            } else {
                RESTART_DISTANCE_M
            };
            p = clamp_to_field(field, outside(p, b, r + 0.4));
            if k == SetPiece::Kickoff {
                p.y = p.y.min(-0.4);
            }
        }
        Situation::OurRestart(SetPiece::Kickoff) => p.y = p.y.min(-0.4),
        _ => {}
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynpush_proto::Team;

    #[test]
    fn restarts_keep_their_distance_and_sides() {
        let f = Field::MSL2014;
        for team in [Team::A, Team::B] {
            let fr = TeamFrame::of(team);
            let ball = Vec2::new(1.0, 2.0);
            for k in [SetPiece::FreeKick, SetPiece::ThrowIn, SetPiece::Corner] {
                for p in anchors(fr, &f, Situation::TheirRestart(k), ball) {
                    assert!(
                        p.distance(ball) >= RESTART_DISTANCE_M,
                        "{team:?} {k:?} {p:?}"
                    );
                    assert!(f.on_floor(p));
                }
            }
            for s in [
                Situation::OurRestart(SetPiece::Kickoff),
                Situation::TheirRestart(SetPiece::Kickoff),
            ] {
                for p in anchors(fr, &f, s, Vec2::ZERO) {
                    assert!(fr.to_team(p).y < 0.0, "{team:?} {s:?} {p:?} in their half");
                }
            }
        }
    }
}
