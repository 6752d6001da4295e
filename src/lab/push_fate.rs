//! What became of each depth pass of a game's push (issue 12): in the drills a push fails by a
//! class the judge names (`outcome.rs`), in a game nobody judges, and "3 scored of 58 tried"
//! says nothing of where the other 55 went. Followed from the world's touches: the pass is
//! either met by a teammate (the push) or first touched by an opponent; a pushed ball either
//! scores, or is next touched by the opponents' keeper or another opponent, or leaves the field.

use std::collections::BTreeMap;

use dynpush_proto::Team;
use serde::Serialize;

use super::push_reaction::Reaction;
use crate::geom::Vec2;

/// How long a push is followed after its depth pass (the same window `pushes_scored` uses).
pub const PUSH_FOLLOW_S: f64 = 8.0;

/// One push's fate, named as the game's JSON counts it.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Serialize,
    serde::Deserialize,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum PushFate {
    /// An opponent touched the depth pass before any teammate did.
    Intercepted,
    /// The pass left the field before anyone met it.
    PassLost,
    /// Nobody met the pass within the window (it rolled on, or the passer took it back), or
    /// play stopped first (a referee's whistle, the game's end).
    NotMet,
    /// Pushed, and in the goal before anyone else touched it.
    Scored,
    /// Pushed, and next touched by the opponents' keeper.
    Saved,
    /// Pushed, and next touched by an opponent other than the keeper.
    Blocked,
    /// Pushed, and out of the field (wide of the goal or over the line beside it).
    PushedOut,
    /// Pushed, and nothing more within the window, or play stopped (a referee's whistle).
    PushedLost,
}

impl PushFate {
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// The world at a push's touch (its depth pass met by a teammate), field frame, with the fate
/// it came to: where the pushed ball went and where the other side's keeper stood, so that why
/// a push was saved can be read off a game's JSON (README, *Five against five*, step 16).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct PushTouch {
    pub t_s: f64,
    /// Since the depth pass was kicked.
    pub after_pass_s: f64,
    pub ball: [f64; 2],
    pub pushed_mps: f64,
    /// Where the pushed ball's straight path crosses the attacked goal line, and how far that
    /// is from the touch; `None` when it does not head for the line.
    pub line_x_m: Option<f64>,
    pub to_line_m: Option<f64>,
    /// The other side's keeper: how far down the pushed ball's path it stood, and how far
    /// beside it (centre to path).
    pub keeper_along_m: Option<f64>,
    pub keeper_beside_m: Option<f64>,
    /// The push's fate (`None` until it has one; every touch a game reports has one).
    pub fate: Option<PushFate>,
    /// How the other side's keeper and its defender nearest the path answered the push
    /// (`push_reaction.rs`; reports written before it was measured read as none).
    #[serde(default)]
    pub keeper_reaction: Option<Reaction>,
    #[serde(default)]
    pub defender_reaction: Option<Reaction>,
}

/// Where `p` lies against a pushed ball's straight path from `from` along the unit `dir`: how far
/// down it, and how far beside it (either side).
pub(super) fn along_beside(from: Vec2, dir: Vec2, p: Vec2) -> (f64, f64) {
    ((p - from).dot(dir), (p - from).dot(dir.perp()).abs())
}

impl PushTouch {
    /// The ball at `ball` moving `vel` just after the touch, the attacked goal line at
    /// `line_y_m`, the other side's keeper at `keeper`.
    pub fn at(
        t_s: f64,
        after_pass_s: f64,
        ball: Vec2,
        vel: Vec2,
        line_y_m: f64,
        keeper: Option<Vec2>,
    ) -> Self {
        let dir = vel.normalized();
        let to_line = dir
            .filter(|d| d.y * (line_y_m - ball.y) > 1e-9)
            .map(|d| (line_y_m - ball.y) / d.y);
        let k = keeper.zip(dir).map(|(k, d)| along_beside(ball, d, k));
        PushTouch {
            t_s,
            after_pass_s,
            ball: ball.to_array(),
            pushed_mps: vel.norm(),
            line_x_m: to_line.zip(dir).map(|(s, d)| ball.x + d.x * s),
            to_line_m: to_line,
            keeper_along_m: k.map(|k| k.0),
            keeper_beside_m: k.map(|k| k.1),
            fate: None,
            keeper_reaction: None,
            defender_reaction: None,
        }
    }
}

/// A touch of the ball as the follower needs it: who, of which team, keeper or not.
#[derive(Debug, Clone, Copy)]
pub struct Touch {
    pub robot: usize,
    pub team: Team,
    pub keeper: bool,
}

#[derive(Debug, Clone, Copy)]
struct Open {
    team: Team,
    passer: usize,
    kicked_s: f64,
    pushed: bool,
}

/// Follows at most one push at a time (a team's next depth pass ends the one before).
#[derive(Debug, Clone, Default)]
pub struct PushFollower {
    open: Option<Open>,
    /// The last depth pass, for `pushes_scored`: a goal of its team within `PUSH_FOLLOW_S`
    /// counts whatever touched the ball between (a rebound off the keeper too), where the
    /// fate (`open`) ends at the first opponent's touch. `goal` checks its age.
    window: Option<(Team, f64)>,
}

impl PushFollower {
    /// The depth pass of a push, kicked by `passer` of `team` at `t_s`. Returns the fate of a
    /// push still followed, which this one ends.
    pub fn kicked(&mut self, team: Team, passer: usize, t_s: f64) -> Option<(Team, PushFate)> {
        let before = self.open.take().map(|o| (o.team, lost(o)));
        self.window = Some((team, t_s));
        self.open = Some(Open {
            team,
            passer,
            kicked_s: t_s,
            pushed: false,
        });
        before
    }

    /// Some robot touched the ball (a contact, a kick, or it took hold of it).
    pub fn touched(&mut self, t: Touch) -> Option<(Team, PushFate)> {
        let o = self.open.as_mut()?;
        if t.team == o.team {
            if t.robot != o.passer {
                o.pushed = true;
            }
            return None;
        }
        let fate = match (o.pushed, t.keeper) {
            (false, _) => PushFate::Intercepted,
            (true, true) => PushFate::Saved,
            (true, false) => PushFate::Blocked,
        };
        let team = o.team;
        self.open = None;
        Some((team, fate))
    }

    /// The push followed, once its pass has been met by a teammate: its team and when its
    /// pass was kicked.
    pub fn pushed(&self) -> Option<(Team, f64)> {
        self.open.filter(|o| o.pushed).map(|o| (o.team, o.kicked_s))
    }

    /// A goal for `team` at `t_s`: the fate of a push still followed, and whether the goal
    /// counts for the last push (its team's, within the window).
    pub fn goal(&mut self, team: Team, t_s: f64) -> (Option<(Team, PushFate)>, bool) {
        let push_goal = self
            .window
            .take()
            .is_some_and(|(pt, t0)| pt == team && t_s - t0 <= PUSH_FOLLOW_S);
        let fate = self.open.take().map(|o| {
            if o.team == team && o.pushed {
                (o.team, PushFate::Scored)
            } else {
                (o.team, lost(o))
            }
        });
        (fate, push_goal)
    }

    /// The ball left the field.
    pub fn out(&mut self) -> Option<(Team, PushFate)> {
        self.window = None;
        let o = self.open.take()?;
        Some((
            o.team,
            if o.pushed {
                PushFate::PushedOut
            } else {
                PushFate::PassLost
            },
        ))
    }

    /// The game is over: a push still followed ends as lost (so every push tried has a fate).
    pub fn end(&mut self) -> Option<(Team, PushFate)> {
        self.open.take().map(|o| (o.team, lost(o)))
    }

    /// Called every step: ends a push whose window ran out or whose play was stopped.
    pub fn tick(&mut self, t_s: f64, in_play: bool) -> Option<(Team, PushFate)> {
        let o = self.open?;
        if in_play && t_s - o.kicked_s <= PUSH_FOLLOW_S {
            return None;
        }
        self.open = None;
        Some((o.team, lost(o)))
    }
}

fn lost(o: Open) -> PushFate {
    if o.pushed {
        PushFate::PushedLost
    } else {
        PushFate::NotMet
    }
}

/// The fates counted by name, as `TeamFigures` carries them.
pub fn count(into: &mut BTreeMap<String, u32>, fate: PushFate) {
    *into.entry(fate.name().to_string()).or_insert(0) += 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn touch(robot: usize, team: Team, keeper: bool) -> Touch {
        Touch {
            robot,
            team,
            keeper,
        }
    }

    #[test]
    fn a_pushed_ball_in_the_goal_scored_and_one_the_keeper_met_saved() {
        let mut f = PushFollower::default();
        assert!(f.kicked(Team::A, 2, 1.0).is_none());
        assert!(
            f.touched(touch(2, Team::A, false)).is_none(),
            "the passer's own touch"
        );
        assert!(f.touched(touch(3, Team::A, false)).is_none(), "the push");
        assert_eq!(
            f.goal(Team::A, 2.0),
            (Some((Team::A, PushFate::Scored)), true)
        );
        f.kicked(Team::A, 2, 10.0);
        f.touched(touch(3, Team::A, false));
        assert_eq!(
            f.touched(touch(6, Team::B, true)),
            Some((Team::A, PushFate::Saved))
        );
        assert_eq!(
            f.goal(Team::A, 12.0),
            (None, true),
            "the fate is the save; the rebound's goal still counts for the push"
        );
    }

    #[test]
    fn an_opponent_first_on_the_pass_intercepted_it() {
        let mut f = PushFollower::default();
        f.kicked(Team::B, 7, 0.0);
        assert_eq!(
            f.touched(touch(1, Team::A, false)),
            Some((Team::B, PushFate::Intercepted))
        );
    }

    #[test]
    fn the_window_and_the_lines_end_a_push() {
        let mut f = PushFollower::default();
        f.kicked(Team::A, 2, 0.0);
        assert!(f.tick(PUSH_FOLLOW_S, true).is_none());
        assert_eq!(
            f.tick(PUSH_FOLLOW_S + 0.001, true),
            Some((Team::A, PushFate::NotMet))
        );
        f.kicked(Team::A, 2, 0.0);
        f.touched(touch(4, Team::A, false));
        assert_eq!(f.out(), Some((Team::A, PushFate::PushedOut)));
        f.kicked(Team::A, 2, 0.0);
        assert_eq!(f.out(), Some((Team::A, PushFate::PassLost)));
        f.kicked(Team::A, 2, 0.0);
        f.touched(touch(4, Team::A, false));
        assert_eq!(f.tick(1.0, false), Some((Team::A, PushFate::PushedLost)));
        f.kicked(Team::A, 2, 0.0);
        f.touched(touch(4, Team::A, false));
        assert_eq!(
            f.kicked(Team::A, 2, 3.0),
            Some((Team::A, PushFate::PushedLost)),
            "a second depth pass ends the first push"
        );
        assert_eq!(
            f.goal(Team::B, 3.5),
            (Some((Team::A, PushFate::NotMet)), false),
            "their goal is not ours"
        );
        f.kicked(Team::B, 7, 0.0);
        assert_eq!(f.end(), Some((Team::B, PushFate::NotMet)));
        assert!(f.end().is_none());
    }

    #[test]
    fn a_goal_counts_for_the_push_only_within_the_window_and_with_the_ball_kept_in() {
        let mut f = PushFollower::default();
        f.kicked(Team::A, 2, 0.0);
        assert_eq!(
            f.touched(touch(6, Team::B, false)),
            Some((Team::A, PushFate::Intercepted))
        );
        assert!(f.tick(PUSH_FOLLOW_S, true).is_none());
        assert_eq!(
            f.goal(Team::A, PUSH_FOLLOW_S),
            (None, true),
            "at the window's end"
        );
        f.kicked(Team::A, 2, 0.0);
        f.touched(touch(6, Team::B, false));
        f.tick(PUSH_FOLLOW_S + 0.001, true);
        assert_eq!(
            f.goal(Team::A, PUSH_FOLLOW_S + 0.001),
            (None, false),
            "past it"
        );
        f.kicked(Team::A, 2, 0.0);
        f.touched(touch(6, Team::B, false));
        f.out();
        assert_eq!(
            f.goal(Team::A, 1.0),
            (None, false),
            "the ball went out between"
        );
    }

    #[test]
    fn a_touch_says_where_the_pushed_ball_goes_and_where_the_keeper_stood() {
        // Pushed from (1, 6) toward (−1, 9) at 5 m/s; the keeper 0.5 m beside that path.
        let d = Vec2::new(-2.0, 3.0).normalized().unwrap();
        let keeper = Vec2::new(1.0, 6.0) + d * 2.5 + d.perp() * 0.5;
        let t = PushTouch::at(3.0, 1.5, Vec2::new(1.0, 6.0), d * 5.0, 9.0, Some(keeper));
        assert!((t.pushed_mps - 5.0).abs() < 1e-9);
        assert!((t.line_x_m.unwrap() + 1.0).abs() < 1e-9, "{t:?}");
        assert!((t.to_line_m.unwrap() - 13f64.sqrt()).abs() < 1e-9);
        assert!((t.keeper_along_m.unwrap() - 2.5).abs() < 1e-9);
        assert!((t.keeper_beside_m.unwrap() - 0.5).abs() < 1e-9);
        // Heading away from the line: no crossing.
        let back = PushTouch::at(3.0, 1.5, Vec2::new(1.0, 6.0), -d * 5.0, 9.0, None);
        assert!(back.line_x_m.is_none() && back.to_line_m.is_none());
        assert!(back.keeper_along_m.is_none());
    }
}
