//! The team's own frame: the attacked goal at +y for either team. Team A plays in the field
//! frame as it is (docs/src/architecture/world.md); team B's frame is the field turned half a turn, so one formation
//! and one set of mu-fields serve both sides, and handedness (left flank, right flank) is kept.

use dynpush_proto::Team;

use crate::field::GoalSide;
use crate::geom::Vec2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeamFrame {
    /// +1 for the team attacking +y, −1 for the other.
    sign: f64,
}

impl TeamFrame {
    pub fn of(team: Team) -> Self {
        TeamFrame {
            sign: if team == Team::A { 1.0 } else { -1.0 },
        }
    }

    /// The goal this team attacks (its team frame's +y).
    pub fn attacked_goal(self) -> GoalSide {
        if self.sign > 0.0 {
            GoalSide::PlusY
        } else {
            GoalSide::MinusY
        }
    }

    /// A field-frame point in the team frame (and back: the turn is its own inverse).
    pub fn to_team(self, p: Vec2) -> Vec2 {
        p * self.sign
    }

    pub fn to_field(self, p: Vec2) -> Vec2 {
        p * self.sign
    }

    /// A heading in the team frame as a field heading.
    pub fn heading_to_field(self, h: f64) -> f64 {
        if self.sign > 0.0 {
            h
        } else {
            crate::geom::wrap_angle(h + std::f64::consts::PI)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn team_b_sees_the_field_turned() {
        let b = TeamFrame::of(Team::B);
        let p = Vec2::new(1.0, 2.0);
        assert_eq!(b.to_team(p), Vec2::new(-1.0, -2.0));
        assert_eq!(b.to_field(b.to_team(p)), p);
        assert_eq!(TeamFrame::of(Team::A).to_team(p), p);
    }
}
