//! What the referee lets a robot do (docs/src/architecture/referee.md, MSL rules): play; stand (STOP, and our own set
//! piece until START); keep clear of the ball (the other team's set piece, a dropped ball); park
//! beside the field (PARK); leave the field (SUBSTITUTION of this robot; REPAIR until
//! REPAIR_END — the official wire names no robot for REPAIR, so the base station picks one).

use dynpush_proto::refbox::Command;
use dynpush_proto::{RobotId, Team};
use serde::Serialize;

use crate::field::Field;
use crate::geom::{Pose2, Vec2};

/// MSL: opponents keep 3 m from the ball at a set piece; 1 m at a dropped ball.
pub const SET_PIECE_CLEARANCE_M: f64 = 3.0;
pub const DROP_BALL_CLEARANCE_M: f64 = 1.0;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RefereeMode {
    Play,
    Stand,
    KeepClear {
        radius_m: f64,
    },
    Park,
    LeaveField,
    /// Off the field for repair until REPAIR_END.
    Repair,
}

impl RefereeMode {
    /// The mode after a referee command; `for_us` when `targetTeam` names our team (or both).
    pub fn after(
        self,
        command: Command,
        for_us: bool,
        robot: Option<RobotId>,
        me: RobotId,
    ) -> Self {
        use Command::*;
        if self == RefereeMode::LeaveField && !matches!(command, Reset) {
            // Off the field until the match is reset (a substituted robot stays out).
            return self;
        }
        if self == RefereeMode::Repair {
            return match command {
                // REPAIR_END comes after 20 s of play: the game is on.
                RepairEnd if for_us => RefereeMode::Play,
                Reset => RefereeMode::Stand,
                _ => self,
            };
        }
        match command {
            Start => RefereeMode::Play,
            Stop | HalfTime | EndGame | GameOver | FirstHalf | SecondHalf | FirstHalfOvertime
            | SecondHalfOvertime | Reset => RefereeMode::Stand,
            Park => RefereeMode::Park,
            DropBall => RefereeMode::KeepClear {
                radius_m: DROP_BALL_CLEARANCE_M,
            },
            Kickoff | Freekick | Goalkick | Throwin | Corner | Penalty => {
                if for_us {
                    RefereeMode::Stand
                } else {
                    RefereeMode::KeepClear {
                        radius_m: SET_PIECE_CLEARANCE_M,
                    }
                }
            }
            Substitution if for_us && robot == Some(me) => RefereeMode::LeaveField,
            Repair if for_us && robot == Some(me) => RefereeMode::Repair,
            _ => self,
        }
    }

    /// Where to drive in this mode; `None`: stand still (or play, for `Play`).
    pub fn target(
        self,
        field: &Field,
        team: Team,
        id: RobotId,
        pose: Pose2,
        ball: Option<Vec2>,
    ) -> Option<Pose2> {
        // Team A defends the −y half; park and leave on the −x side line of our own half.
        let own = if team == Team::A { -1.0 } else { 1.0 };
        let beside = -(field.half_width() + 0.7);
        match self {
            RefereeMode::Play | RefereeMode::Stand => None,
            RefereeMode::KeepClear { radius_m } => {
                let b = ball?;
                let away = pose.pos - b;
                let d = away.norm();
                if d >= radius_m {
                    return None;
                }
                let dir = if d > 1e-3 {
                    away * (1.0 / d)
                } else {
                    Vec2::new(0.0, own)
                };
                Some(Pose2 {
                    pos: b + dir * (radius_m + 0.3),
                    heading_rad: pose.heading_rad,
                })
            }
            RefereeMode::Park => Some(Pose2::new(beside, own * (1.0 + f64::from(id)), 0.0)),
            RefereeMode::LeaveField | RefereeMode::Repair => {
                Some(Pose2::new(beside, pose.pos.y, 0.0))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Command::*;

    #[test]
    fn commands_move_the_mode() {
        let m = RefereeMode::Play;
        assert_eq!(m.after(Stop, true, None, 2), RefereeMode::Stand);
        assert_eq!(m.after(Kickoff, true, None, 2), RefereeMode::Stand);
        assert_eq!(
            m.after(Kickoff, false, None, 2),
            RefereeMode::KeepClear { radius_m: 3.0 }
        );
        assert_eq!(m.after(Park, true, None, 2), RefereeMode::Park);
        assert_eq!(m.after(Substitution, true, Some(3), 2), RefereeMode::Play);
        let out = m.after(Substitution, true, Some(2), 2);
        assert_eq!(out, RefereeMode::LeaveField);
        assert_eq!(out.after(Start, true, None, 2), RefereeMode::LeaveField);
        assert_eq!(out.after(Reset, true, None, 2), RefereeMode::Stand);
        assert_eq!(
            RefereeMode::Stand.after(Start, true, None, 2),
            RefereeMode::Play
        );
    }

    #[test]
    fn keeping_clear_moves_out_along_the_line_from_the_ball() {
        let f = Field::MSL2014;
        let pose = Pose2::new(1.0, 0.0, 0.5);
        let m = RefereeMode::KeepClear { radius_m: 3.0 };
        let t = m
            .target(&f, Team::A, 1, pose, Some(Vec2::new(0.0, 0.0)))
            .unwrap();
        assert!((t.pos.x - 3.3).abs() < 1e-9 && t.pos.y.abs() < 1e-9);
        let far = Pose2::new(5.0, 0.0, 0.0);
        assert!(m
            .target(&f, Team::A, 1, far, Some(Vec2::new(0.0, 0.0)))
            .is_none());
        let park = RefereeMode::Park
            .target(&f, Team::A, 2, pose, None)
            .unwrap();
        assert!(park.pos.x < -f.half_width() && park.pos.y < 0.0);
    }
}
