//! The automatic referee (DESIGN §9): what a person at a real RefBox does, decided from the sim's
//! ground truth. Kick-off flow; a goal → STOP, GOAL, KICKOFF for the other team, START; ball out
//! → STOP, THROWIN / CORNER / GOALKICK, START; halves of a configurable length, then END_GAME.
//! Pure: fed the ball and robot positions with the time, it returns the changes to apply.
//! Team A attacks the +y goal.

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;

use super::game::Change;
use crate::field::{Field, GoalSide};
use crate::geom::Vec2;

/// Time between a set piece and its START, and before the first kick-off.
pub const SET_PIECE_S: f64 = 2.0;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    BeforeGame,
    /// A set piece was given at `since_s`; START follows after `SET_PIECE_S`.
    SetPiece {
        since_s: f64,
    },
    Playing,
    HalfTime {
        since_s: f64,
    },
    Over,
}

#[derive(Debug, Clone)]
pub struct AutoRef {
    field: Field,
    half_s: f64,
    stage: Stage,
    second_half: bool,
    half_started_s: f64,
    /// The ball was in a goal at the last look: a goal counts on entering, once.
    ball_in_goal: bool,
}

fn cmd(c: Command) -> Change {
    Change::cmd(c)
}

impl AutoRef {
    pub fn new(field: Field, half_s: f64) -> Self {
        AutoRef {
            field,
            half_s,
            stage: Stage::BeforeGame,
            second_half: false,
            half_started_s: 0.0,
            ball_in_goal: false,
        }
    }

    fn goal_side(&self, b: Vec2) -> Option<GoalSide> {
        if b.x.abs() > self.field.goal_width_m / 2.0 {
            return None;
        }
        if b.y > self.field.half_length() {
            Some(GoalSide::PlusY)
        } else if b.y < -self.field.half_length() {
            Some(GoalSide::MinusY)
        } else {
            None
        }
    }

    /// One look at the world at `t_s`: the ball, and every robot's team and position (the nearest
    /// robot stands in for the last to touch the ball).
    pub fn observe(&mut self, t_s: f64, ball: Vec2, robots: &[(Team, Vec2)]) -> Vec<Change> {
        let last_touch = robots
            .iter()
            .min_by(|a, b| a.1.distance(ball).total_cmp(&b.1.distance(ball)))
            .map(|r| r.0);
        let in_goal = self.goal_side(ball);
        let entered_goal = in_goal.is_some() && !self.ball_in_goal;
        self.ball_in_goal = in_goal.is_some();
        match self.stage {
            Stage::BeforeGame if t_s >= 1.0 => {
                self.stage = Stage::SetPiece { since_s: t_s };
                self.half_started_s = t_s;
                vec![
                    cmd(Command::FirstHalf),
                    Change::team(Command::Kickoff, Team::A),
                ]
            }
            Stage::SetPiece { since_s } if t_s - since_s >= SET_PIECE_S => {
                self.stage = Stage::Playing;
                vec![cmd(Command::Start)]
            }
            Stage::HalfTime { since_s } if t_s - since_s >= SET_PIECE_S => {
                self.second_half = true;
                self.half_started_s = t_s;
                self.stage = Stage::SetPiece { since_s: t_s };
                vec![
                    cmd(Command::SecondHalf),
                    Change::team(Command::Kickoff, Team::B),
                ]
            }
            Stage::Playing => {
                if t_s - self.half_started_s >= self.half_s {
                    if self.second_half {
                        self.stage = Stage::Over;
                        return vec![cmd(Command::Stop), cmd(Command::EndGame)];
                    }
                    self.stage = Stage::HalfTime { since_s: t_s };
                    return vec![cmd(Command::Stop), cmd(Command::HalfTime)];
                }
                if entered_goal {
                    let scorer = match in_goal {
                        Some(GoalSide::PlusY) => Team::A,
                        _ => Team::B,
                    };
                    self.stage = Stage::SetPiece { since_s: t_s };
                    return vec![
                        cmd(Command::Stop),
                        Change::team(Command::Goal, scorer),
                        Change::team(Command::Kickoff, scorer.other()),
                    ];
                }
                if in_goal.is_some() {
                    return Vec::new();
                }
                let out_side = ball.x.abs() > self.field.half_width();
                let out_end = ball.y.abs() > self.field.half_length();
                if !(out_side || out_end) {
                    return Vec::new();
                }
                let toucher = last_touch.unwrap_or(Team::A);
                let restart = if out_side {
                    Change::team(Command::Throwin, toucher.other())
                } else {
                    // Over the goal line: the defender of that end restarts when an attacker
                    // touched last (goal kick), the attacker when a defender did (corner).
                    let defender = if ball.y > 0.0 { Team::B } else { Team::A };
                    if toucher == defender {
                        Change::team(Command::Corner, defender.other())
                    } else {
                        Change::team(Command::Goalkick, defender)
                    }
                };
                self.stage = Stage::SetPiece { since_s: t_s };
                vec![cmd(Command::Stop), restart]
            }
            _ => Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[Change]) -> Vec<String> {
        v.iter()
            .map(|c| match c {
                Change::Command { command, team, .. } => match team {
                    Some(t) => format!("{} {t}", command.wire()),
                    None => command.wire(),
                },
                Change::Tick { .. } => "tick".into(),
            })
            .collect()
    }

    #[test]
    fn kickoff_goal_restart_and_halves() {
        let mut r = AutoRef::new(Field::MSL2014, 60.0);
        let centre = Vec2::new(0.0, 0.0);
        let robots = [(Team::A, Vec2::new(0.0, -1.0))];
        assert!(r.observe(0.5, centre, &robots).is_empty());
        assert_eq!(
            names(&r.observe(1.0, centre, &robots)),
            ["FIRST_HALF", "KICKOFF A"]
        );
        assert!(r.observe(2.9, centre, &robots).is_empty());
        assert_eq!(names(&r.observe(3.0, centre, &robots)), ["START"]);
        let in_goal = Vec2::new(0.2, 9.2);
        assert_eq!(
            names(&r.observe(10.0, in_goal, &robots)),
            ["STOP", "GOAL A", "KICKOFF B"]
        );
        assert_eq!(names(&r.observe(12.0, in_goal, &robots)), ["START"]);
        assert!(
            r.observe(12.1, in_goal, &robots).is_empty(),
            "a ball left in the goal counts once"
        );
        assert_eq!(
            names(&r.observe(61.0, centre, &robots)),
            ["STOP", "HALF_TIME"]
        );
        assert_eq!(
            names(&r.observe(63.0, centre, &robots)),
            ["SECOND_HALF", "KICKOFF B"]
        );
        assert_eq!(names(&r.observe(65.0, centre, &robots)), ["START"]);
        assert_eq!(
            names(&r.observe(123.0, centre, &robots)),
            ["STOP", "END_GAME"]
        );
        assert!(r.observe(200.0, in_goal, &robots).is_empty());
    }

    #[test]
    fn outs_give_the_restart_to_the_right_team() {
        let mut r = AutoRef::new(Field::MSL2014, 600.0);
        let c = Vec2::new(0.0, 0.0);
        r.observe(1.0, c, &[]);
        r.observe(3.0, c, &[]);
        // Over the side line, A nearest: throw-in B.
        let side = Vec2::new(6.3, 1.0);
        let a_near = [
            (Team::A, Vec2::new(5.8, 1.0)),
            (Team::B, Vec2::new(0.0, 0.0)),
        ];
        assert_eq!(names(&r.observe(5.0, side, &a_near)), ["STOP", "THROWIN B"]);
        r.observe(7.0, c, &a_near);
        // Over B's goal line beside the goal, A (attacker) nearest: goal kick B.
        let end = Vec2::new(3.0, 9.3);
        let a_near = [(Team::A, Vec2::new(3.0, 8.8))];
        assert_eq!(names(&r.observe(9.0, end, &a_near)), ["STOP", "GOALKICK B"]);
        r.observe(11.0, c, &a_near);
        // Same line, B (defender) nearest: corner A.
        let b_near = [(Team::B, Vec2::new(3.0, 8.8))];
        assert_eq!(names(&r.observe(13.0, end, &b_near)), ["STOP", "CORNER A"]);
    }
}
