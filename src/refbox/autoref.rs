//! The automatic referee (docs/src/architecture/referee.md): what a person at a real RefBox does, decided from the sim's
//! ground truth. Kick-off flow; a goal → STOP, GOAL, KICKOFF for the other team, START; ball out
//! → STOP, THROWIN / CORNER / GOALKICK, START; halves of a configurable length, then END_GAME.
//! Pure: fed the ball and robot positions with the time, it returns the changes to apply.
//! Team A attacks the +y goal.
//!
//! For a whole game (`AutoRef::for_game`) it also does what the referee's hands do: it places
//! the ball for every restart (the kick-off spot, the throw-in on the line where the ball left,
//! the goal-area corner for a goal kick, the corner, the spot of a foul), starts a restart only
//! once the other team keeps its distance (3 m, 1 m at a dropped ball) and the taker is at the
//! ball, or after `SET_PIECE_MAX_S` at the latest; gives a dropped ball when a restart is not
//! taken within `RESTART_TAKE_S` or play is stuck (the ball still for `STUCK_S`); and
//! whistles the one foul the sim sees unambiguously: dribbling the ball more than 3 m (MSL
//! rules), a free kick to the other team where the dribble ended. Contact fouls (pushing,
//! charging) and the keeper's area rules are not judged.

use dynpush_proto::refbox::Command;
use dynpush_proto::Team;
use serde::Serialize;

use super::game::Change;
use crate::field::{Field, GoalSide};
use crate::geom::Vec2;

/// Time between a set piece and its START, and before the first kick-off.
pub const SET_PIECE_S: f64 = 2.0;
/// A whole game's restart starts by this long after it was given, ready or not.
pub const SET_PIECE_MAX_S: f64 = 10.0;
/// A restart not taken (the ball not moved) this long after START becomes a dropped ball.
pub const RESTART_TAKE_S: f64 = 7.0;
/// Open play with the ball this still for this long is stuck: a dropped ball.
pub const STUCK_S: f64 = 15.0;
/// MSL: no robot dribbles the ball farther than this.
pub const DRIBBLE_MAX_M: f64 = 3.0;
/// Distances at restarts: the other team from the ball; a dropped ball, everyone.
pub const RESTART_DISTANCE_M: f64 = 3.0;
pub const DROP_BALL_DISTANCE_M: f64 = 1.0;
/// The MSL ball's radius (docs/src/architecture/world.md): a ball is out or in the goal when wholly over the line.
const BALL_RADIUS_M: f64 = 0.11;
/// The ball has been played once it moved this far from where it was placed.
const MOVED_M: f64 = 0.3;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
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

/// One look at the world: the ball, every robot, and what the sim knows of who has the ball.
#[derive(Debug, Clone, Copy)]
pub struct Look<'a> {
    pub t_s: f64,
    pub ball: Vec2,
    pub robots: &'a [(Team, Vec2)],
    /// Index into `robots` of the robot whose handler holds the ball.
    pub holder: Option<usize>,
    /// The team that touched the ball last (contacts, kicks, the handler), when the sim knows.
    pub last_touch: Option<Team>,
}

/// The referee's decision at one look: the changes, and where to put the ball.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Whistle {
    pub changes: Vec<Change>,
    pub place_ball: Option<Vec2>,
}

/// What the referee had to step in for, over a game.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, serde::Deserialize)]
pub struct AutoRefStats {
    pub goals: u32,
    pub outs: u32,
    /// Restarts started late because the distances were not kept (or the taker not there).
    pub restart_waits: u32,
    /// Restarts started at `SET_PIECE_MAX_S` with the distances still not kept.
    pub restarts_forced: u32,
    /// Restarts not taken in time.
    pub restarts_late: u32,
    pub stuck_drop_balls: u32,
    pub dribble_fouls: u32,
}

/// The restart waiting for its START: who takes it, how far the others keep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
struct Pending {
    taker: Option<Team>,
    distance_m: f64,
    /// Where the ball is put and held until START (a robot driving through the spot does not
    /// carry it off: the referee puts it back).
    spot: Vec2,
}

#[derive(Debug, Clone)]
pub struct AutoRef {
    field: Field,
    half_s: f64,
    /// A whole game: place the ball, wait for the distances, drop balls, dribble fouls.
    game: bool,
    /// Where the game stands (all a restarted emulator needs to go on: `state`, `resume`).
    s: AutoRefState,
    /// Started again from a kept state (`AutoRef::resume`): the next look stops play and drops
    /// the ball where it is.
    resumed: bool,
}

/// Where an automatic referee's game stands, to go on with after the emulator is restarted
/// (`AutoRef::state`, `AutoRef::resume`): everything but the field, the half's length and
/// whether it referees a whole game, which are its command line's.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct AutoRefState {
    stage: Stage,
    second_half: bool,
    half_started_s: f64,
    /// The ball was in a goal at the last look: a goal counts on entering, once.
    ball_in_goal: bool,
    pending: Option<Pending>,
    /// A restart was started at `t`, with the ball at `at`: taken once it moves.
    started: Option<(f64, Vec2)>,
    /// Where and when the ball last moved (for the stuck rule).
    still_since: (f64, Vec2),
    /// The holder and where it took the ball.
    dribble: Option<(usize, Vec2)>,
    stats: AutoRefStats,
}

fn cmd(c: Command) -> Change {
    Change::cmd(c)
}

impl AutoRef {
    pub fn new(field: Field, half_s: f64) -> Self {
        AutoRef {
            field,
            half_s,
            game: false,
            s: AutoRefState {
                stage: Stage::BeforeGame,
                second_half: false,
                half_started_s: 0.0,
                ball_in_goal: false,
                pending: None,
                started: None,
                still_since: (0.0, Vec2::ZERO),
                dribble: None,
                stats: AutoRefStats::default(),
            },
            resumed: false,
        }
    }

    /// The game as it stands, to resume from.
    pub fn state(&self) -> AutoRefState {
        self.s.clone()
    }

    /// What the referee had to step in for so far.
    pub fn stats(&self) -> AutoRefStats {
        self.s.stats
    }

    /// Goes on with the game `s` (on the same game clock). While the referee was away nobody
    /// judged play, so a game that was being played (or waiting for a restart's START) stops
    /// at the first look and goes on with a dropped ball where the ball is, as a referee does
    /// after any stoppage that is no team's fault; half time and the end stay as they were.
    pub fn resume(&mut self, s: &AutoRefState) {
        self.s = s.clone();
        self.resumed = matches!(self.s.stage, Stage::Playing | Stage::SetPiece { .. });
    }

    /// The referee of a whole game: the ball placed for every restart, distances, drop balls.
    pub fn for_game(field: Field, half_s: f64) -> Self {
        AutoRef {
            game: true,
            ..Self::new(field, half_s)
        }
    }

    fn goal_side(&self, b: Vec2) -> Option<GoalSide> {
        if b.x.abs() > self.field.goal_width_m / 2.0 {
            return None;
        }
        // A whole game judges the whole ball over the line, as the world's rules do.
        let over = self.field.half_length() + if self.game { BALL_RADIUS_M } else { 0.0 };
        if b.y > over {
            Some(GoalSide::PlusY)
        } else if b.y < -over {
            Some(GoalSide::MinusY)
        } else {
            None
        }
    }

    /// One look at the world at `t_s`: the ball, and every robot's team and position (the nearest
    /// robot stands in for the last to touch the ball).
    pub fn observe(&mut self, t_s: f64, ball: Vec2, robots: &[(Team, Vec2)]) -> Vec<Change> {
        self.look(&Look {
            t_s,
            ball,
            robots,
            holder: None,
            last_touch: None,
        })
        .changes
    }

    /// A set piece given now: the stage, the restart's distances, and the ball's spot.
    fn give(&mut self, t_s: f64, kind: Command, taker: Option<Team>, spot: Vec2) -> Whistle {
        self.s.stage = Stage::SetPiece { since_s: t_s };
        self.s.pending = Some(Pending {
            taker,
            distance_m: if kind == Command::DropBall {
                DROP_BALL_DISTANCE_M
            } else {
                RESTART_DISTANCE_M
            },
            spot,
        });
        self.s.started = None;
        self.s.dribble = None;
        let restart = match taker {
            Some(t) => Change::team(kind, t),
            None => cmd(kind),
        };
        Whistle {
            changes: vec![restart],
            place_ball: self.game.then_some(spot),
        }
    }

    /// Ready for START: the other team (everyone, at a dropped ball) keeps its distance and a
    /// taker stands at the ball.
    fn ready(&self, l: &Look) -> bool {
        let Some(p) = self.s.pending else {
            return true;
        };
        let kept = l
            .robots
            .iter()
            .filter(|(team, _)| Some(*team) != p.taker)
            .all(|(_, pos)| pos.distance(l.ball) >= p.distance_m - 0.05);
        let taker_there = p.taker.is_none_or(|t| {
            l.robots
                .iter()
                .any(|(team, pos)| *team == t && pos.distance(l.ball) < 1.3)
        });
        kept && taker_there
    }

    /// Where a throw-in is taken: on the side line where the ball left, kept a metre from the
    /// goal lines.
    fn throw_in_spot(&self, b: Vec2) -> Vec2 {
        let hw = self.field.half_width();
        let hl = self.field.half_length();
        Vec2::new(b.x.signum() * (hw - 0.25), b.y.clamp(-hl + 1.0, hl - 1.0))
    }

    fn corner_spot(&self, b: Vec2) -> Vec2 {
        Vec2::new(
            b.x.signum() * (self.field.half_width() - 0.25),
            b.y.signum() * (self.field.half_length() - 0.25),
        )
    }

    /// The goal-area corner on the side the ball went out (MSL: goal kicks from the goal
    /// area's corner, 0.75 m out, at the goal area's edge).
    fn goal_kick_spot(&self, b: Vec2) -> Vec2 {
        Vec2::new(
            b.x.signum().max(-1.0) * (self.field.goal_width_m / 2.0 + 0.75),
            b.y.signum() * (self.field.half_length() - 0.75),
        )
    }

    /// A free kick or a dropped ball where play was, a metre inside the lines.
    fn inside_spot(&self, b: Vec2) -> Vec2 {
        let hw = self.field.half_width() - 1.0;
        let hl = self.field.half_length() - 1.0;
        Vec2::new(b.x.clamp(-hw, hw), b.y.clamp(-hl, hl))
    }

    pub fn look(&mut self, l: &Look) -> Whistle {
        let (t_s, ball) = (l.t_s, l.ball);
        let last_touch = l.last_touch.or_else(|| {
            l.robots
                .iter()
                .min_by(|a, b| a.1.distance(ball).total_cmp(&b.1.distance(ball)))
                .map(|r| r.0)
        });
        let in_goal = self.goal_side(ball);
        let entered_goal = in_goal.is_some() && !self.s.ball_in_goal;
        self.s.ball_in_goal = in_goal.is_some();
        if ball.distance(self.s.still_since.1) > 0.5 {
            self.s.still_since = (t_s, ball);
        }
        let centre = Vec2::ZERO;
        let stop = |mut w: Whistle| {
            w.changes.insert(0, cmd(Command::Stop));
            w
        };
        if std::mem::take(&mut self.resumed) {
            let spot = self.inside_spot(ball);
            return stop(self.give(t_s, Command::DropBall, None, spot));
        }
        if self.game
            && matches!(self.s.stage, Stage::SetPiece { .. })
            && t_s - self.s.half_started_s >= self.half_s
        {
            // A restart given as the half's time ran out is not taken.
            return self.end_half(t_s);
        }
        match self.s.stage {
            Stage::BeforeGame if t_s >= 1.0 => {
                self.s.half_started_s = t_s;
                let mut w = self.give(t_s, Command::Kickoff, Some(Team::A), centre);
                w.changes.insert(0, cmd(Command::FirstHalf));
                w
            }
            Stage::SetPiece { since_s } if t_s - since_s >= SET_PIECE_S => {
                if self.game {
                    let ready = self.ready(l);
                    let waited = t_s - since_s;
                    if !ready && waited < SET_PIECE_MAX_S {
                        return self.hold_ball();
                    }
                    if !ready {
                        self.s.stats.restarts_forced += 1;
                    } else if waited > SET_PIECE_S + 0.05 {
                        self.s.stats.restart_waits += 1;
                    }
                }
                self.s.stage = Stage::Playing;
                self.s.pending = None;
                self.s.started = Some((t_s, ball));
                self.s.still_since = (t_s, ball);
                Whistle {
                    changes: vec![cmd(Command::Start)],
                    place_ball: None,
                }
            }
            Stage::HalfTime { since_s } if t_s - since_s >= SET_PIECE_S => {
                self.s.second_half = true;
                self.s.half_started_s = t_s;
                let mut w = self.give(t_s, Command::Kickoff, Some(Team::B), centre);
                w.changes.insert(0, cmd(Command::SecondHalf));
                w
            }
            Stage::Playing => self.playing(l, last_touch, in_goal, entered_goal, stop),
            Stage::SetPiece { .. } => self.hold_ball(),
            _ => Whistle::default(),
        }
    }

    /// The half's time is up: half time, or the end of the game.
    fn end_half(&mut self, t_s: f64) -> Whistle {
        self.s.pending = None;
        self.s.started = None;
        let end = if self.s.second_half {
            self.s.stage = Stage::Over;
            Command::EndGame
        } else {
            self.s.stage = Stage::HalfTime { since_s: t_s };
            Command::HalfTime
        };
        Whistle {
            changes: vec![cmd(Command::Stop), cmd(end)],
            place_ball: None,
        }
    }

    /// Until START the ball stays on its spot.
    fn hold_ball(&self) -> Whistle {
        Whistle {
            changes: Vec::new(),
            place_ball: self.s.pending.filter(|_| self.game).map(|p| p.spot),
        }
    }

    fn playing(
        &mut self,
        l: &Look,
        last_touch: Option<Team>,
        in_goal: Option<GoalSide>,
        entered_goal: bool,
        stop: impl Fn(Whistle) -> Whistle,
    ) -> Whistle {
        let (t_s, ball) = (l.t_s, l.ball);
        if t_s - self.s.half_started_s >= self.half_s {
            return self.end_half(t_s);
        }
        if entered_goal {
            let scorer = match in_goal {
                Some(GoalSide::PlusY) => Team::A,
                _ => Team::B,
            };
            self.s.stats.goals += 1;
            let mut w = self.give(t_s, Command::Kickoff, Some(scorer.other()), Vec2::ZERO);
            w.changes.insert(0, Change::team(Command::Goal, scorer));
            return stop(w);
        }
        if in_goal.is_some() {
            return Whistle::default();
        }
        let r = if self.game { BALL_RADIUS_M } else { 0.0 };
        let out_side = ball.x.abs() > self.field.half_width() + r;
        let out_end = ball.y.abs() > self.field.half_length() + r;
        if out_side || out_end {
            self.s.stats.outs += 1;
            let toucher = last_touch.unwrap_or(Team::A);
            let w = if out_side {
                let spot = self.throw_in_spot(ball);
                self.give(t_s, Command::Throwin, Some(toucher.other()), spot)
            } else {
                // Over the goal line: the defender of that end restarts when an attacker
                // touched last (goal kick), the attacker when a defender did (corner).
                let defender = if ball.y > 0.0 { Team::B } else { Team::A };
                if toucher == defender {
                    let spot = self.corner_spot(ball);
                    self.give(t_s, Command::Corner, Some(defender.other()), spot)
                } else {
                    let spot = self.goal_kick_spot(ball);
                    self.give(t_s, Command::Goalkick, Some(defender), spot)
                }
            };
            return stop(w);
        }
        if !self.game {
            return Whistle::default();
        }
        // A restart is over once the ball moved; not taken in time, it is dropped.
        if let Some((t0, at)) = self.s.started {
            if ball.distance(at) > MOVED_M {
                self.s.started = None;
            } else if t_s - t0 >= RESTART_TAKE_S {
                self.s.stats.restarts_late += 1;
                let spot = self.inside_spot(ball);
                return stop(self.give(t_s, Command::DropBall, None, spot));
            }
        }
        if t_s - self.s.still_since.0 >= STUCK_S {
            self.s.stats.stuck_drop_balls += 1;
            let spot = self.inside_spot(ball);
            return stop(self.give(t_s, Command::DropBall, None, spot));
        }
        match (l.holder, self.s.dribble) {
            (Some(h), Some((d, from))) if h == d => {
                if ball.distance(from) > DRIBBLE_MAX_M {
                    self.s.stats.dribble_fouls += 1;
                    let offender = l.robots[h].0;
                    let spot = self.inside_spot(ball);
                    return stop(self.give(t_s, Command::Freekick, Some(offender.other()), spot));
                }
            }
            (Some(h), _) => self.s.dribble = Some((h, ball)),
            (None, _) => self.s.dribble = None,
        }
        Whistle::default()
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

    fn look<'a>(
        t_s: f64,
        ball: Vec2,
        robots: &'a [(Team, Vec2)],
        holder: Option<usize>,
    ) -> Look<'a> {
        Look {
            t_s,
            ball,
            robots,
            holder,
            last_touch: None,
        }
    }

    #[test]
    fn a_game_places_the_ball_and_starts_when_the_distances_are_kept() {
        let mut r = AutoRef::for_game(Field::MSL2014, 600.0);
        let c = Vec2::ZERO;
        let near = [
            (Team::A, Vec2::new(0.0, -0.8)),
            (Team::B, Vec2::new(0.0, 1.0)),
        ];
        let w = r.look(&look(1.0, Vec2::new(3.0, 3.0), &near, None));
        assert_eq!(names(&w.changes), ["FIRST_HALF", "KICKOFF A"]);
        assert_eq!(w.place_ball, Some(c));
        // B stands 1 m from the ball: no START, and the ball is held on its spot.
        let w = r.look(&look(4.0, Vec2::new(0.3, 0.0), &near, None));
        assert!(w.changes.is_empty());
        assert_eq!(w.place_ball, Some(c));
        let clear = [
            (Team::A, Vec2::new(0.0, -0.8)),
            (Team::B, Vec2::new(0.0, 3.2)),
        ];
        let w = r.look(&look(5.0, c, &clear, None));
        assert_eq!(names(&w.changes), ["START"]);
        assert_eq!(r.s.stats.restart_waits, 1);
        // Not taken within the limit: a dropped ball where it lies.
        let w = r.look(&look(5.0 + RESTART_TAKE_S, c, &clear, None));
        assert_eq!(names(&w.changes), ["STOP", "DROP_BALL"]);
        assert_eq!(r.s.stats.restarts_late, 1);
    }

    #[test]
    fn dribbling_past_three_metres_is_a_free_kick_for_the_other_team() {
        let mut r = AutoRef::for_game(Field::MSL2014, 600.0);
        let far = [
            (Team::A, Vec2::new(0.0, -0.8)),
            (Team::B, Vec2::new(0.0, 4.0)),
        ];
        r.look(&look(1.0, Vec2::ZERO, &far, None));
        r.look(&look(3.0, Vec2::ZERO, &far, None));
        let mut t = 3.5;
        let mut last = Vec::new();
        for k in 0..=40 {
            let b = Vec2::new(0.0, 0.1 * k as f64);
            last = r.look(&look(t, b, &far, Some(0))).changes;
            t += 0.1;
            if !last.is_empty() {
                break;
            }
        }
        assert_eq!(names(&last), ["STOP", "FREEKICK B"]);
        assert_eq!(r.s.stats.dribble_fouls, 1);
    }
}
