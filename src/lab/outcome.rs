//! What happened in a trial, from the world's events (ground truth, never a robot's belief).
//!
//! A trial succeeds when the ball, after touching a push face of the pusher, enters the attacked
//! goal within the scenario's time. Otherwise the first thing that went wrong names the failure.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::field::GoalSide;
use crate::physics::footprint::Face;
use crate::world::{Event, EventKind};

#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Serialize,
    serde::Deserialize,
    strum::IntoStaticStr,
    strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum FailureClass {
    /// The passer never kicked.
    NoPass,
    /// The pass hit an obstacle (or another robot) before the pusher.
    PassBlocked,
    /// The ball went by (or stopped) without the pusher touching it.
    PusherLate,
    /// The pusher touched it first with its front, back or a corner.
    WrongFace,
    /// Pushed with a push face, but not into the goal.
    Wide,
    /// Time ran out with the ball still on its way.
    Timeout,
}

impl FailureClass {
    pub const ALL: &'static [FailureClass] = <FailureClass as strum::VariantArray>::VARIANTS;

    pub fn name(self) -> &'static str {
        self.into()
    }

    /// Every class with a zero count, so reports always carry the same keys.
    pub fn zero_counts() -> BTreeMap<&'static str, u64> {
        FailureClass::ALL.iter().map(|c| (c.name(), 0)).collect()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Success,
    Failure(FailureClass),
    /// The passer gave the push up before passing: no feasible depth pass (issue 14). Neither a
    /// success nor a failure of the push; the one outcome that is the brain's word, not the
    /// world's (the passer's `declined`).
    Declined,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Success => "success",
            Outcome::Failure(c) => c.name(),
            Outcome::Declined => "declined",
        }
    }
}

/// Follows the events of one trial.
#[derive(Debug, Clone)]
pub struct OutcomeTracker {
    pusher: String,
    passer: Option<String>,
    goal: GoalSide,
    kicked: bool,
    pushed: Option<Face>,
    blocked: bool,
    result: Option<Outcome>,
    /// Time of the push contact, for reports.
    pub push_t: Option<f64>,
}

impl OutcomeTracker {
    /// `passer: None` when the scenario sets the ball rolling itself (no pass to wait for).
    pub fn new(pusher: String, passer: Option<String>, goal: GoalSide) -> Self {
        OutcomeTracker {
            kicked: passer.is_none(),
            pusher,
            passer,
            goal,
            pushed: None,
            blocked: false,
            result: None,
            push_t: None,
        }
    }

    pub fn decided(&self) -> Option<Outcome> {
        self.result
    }

    /// The passer declined: the trial ends there unless the pass was already given (then the
    /// pass decides).
    pub fn passer_declined(&mut self) {
        if self.result.is_none() && !self.kicked {
            self.result = Some(Outcome::Declined);
        }
    }

    pub fn observe(&mut self, events: &[Event]) {
        for e in events {
            if self.result.is_some() {
                return;
            }
            match e.kind {
                EventKind::Kick if e.robot.as_deref() == self.passer.as_deref() => {
                    self.kicked = true
                }
                EventKind::Contact if self.kicked && self.pushed.is_none() => {
                    if e.robot.as_deref() == Some(self.pusher.as_str()) {
                        let face = e.face.unwrap_or(Face::Corner);
                        self.pushed = Some(face);
                        self.push_t = Some(e.t);
                        if !face.is_push_face() {
                            self.result = Some(Outcome::Failure(FailureClass::WrongFace));
                        }
                    } else if e.robot.as_deref() != self.passer.as_deref() || e.object.is_some() {
                        // An obstacle, a post, the net or another robot got there first.
                        self.blocked = true;
                        self.result = Some(Outcome::Failure(FailureClass::PassBlocked));
                    }
                }
                EventKind::Goal => {
                    self.result = Some(match (self.pushed, e.goal == Some(self.goal)) {
                        (Some(f), true) if f.is_push_face() => Outcome::Success,
                        (Some(_), _) => Outcome::Failure(FailureClass::Wide),
                        (None, _) if self.kicked => Outcome::Failure(FailureClass::PusherLate),
                        (None, _) => Outcome::Failure(FailureClass::NoPass),
                    });
                }
                EventKind::Out => {
                    self.result = Some(Outcome::Failure(match (self.kicked, self.pushed) {
                        (false, _) => FailureClass::NoPass,
                        (true, None) => FailureClass::PusherLate,
                        (true, Some(_)) => FailureClass::Wide,
                    }));
                }
                _ => {}
            }
        }
    }

    /// The verdict when time is up; `ball_moving` tells a ball still on its way from one that
    /// stopped.
    pub fn finish(&self, ball_moving: bool) -> Outcome {
        if let Some(r) = self.result {
            return r;
        }
        Outcome::Failure(match (self.kicked, self.pushed, ball_moving) {
            (false, _, _) => FailureClass::NoPass,
            (true, None, true) => FailureClass::Timeout,
            (true, None, false) => FailureClass::PusherLate,
            (true, Some(_), true) => FailureClass::Timeout,
            (true, Some(_), false) => FailureClass::Wide,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Vec2;

    fn ev(kind: EventKind, robot: Option<&str>, face: Option<Face>) -> Event {
        let mut e = Event::new(1.0, kind, Vec2::ZERO);
        e.robot = robot.map(String::from);
        e.face = face;
        e
    }

    fn goal(side: GoalSide) -> Event {
        let mut e = ev(EventKind::Goal, None, None);
        e.goal = Some(side);
        e
    }

    fn tracker() -> OutcomeTracker {
        OutcomeTracker::new("A2".into(), Some("A1".into()), GoalSide::PlusY)
    }

    #[test]
    fn classifies_each_way_a_push_can_go() {
        let kick = ev(EventKind::Kick, Some("A1"), None);
        let push = ev(EventKind::Contact, Some("A2"), Some(Face::Left));
        let mut t = tracker();
        t.observe(&[kick.clone(), push.clone(), goal(GoalSide::PlusY)]);
        assert_eq!(t.decided(), Some(Outcome::Success));

        let mut t = tracker();
        t.observe(&[
            kick.clone(),
            ev(EventKind::Contact, Some("A2"), Some(Face::Corner)),
        ]);
        assert_eq!(t.decided(), Some(Outcome::Failure(FailureClass::WrongFace)));

        let mut t = tracker();
        let mut obstacle = ev(EventKind::Contact, None, None);
        obstacle.object = Some("obstacle");
        t.observe(&[kick.clone(), obstacle, push.clone()]);
        assert_eq!(
            t.decided(),
            Some(Outcome::Failure(FailureClass::PassBlocked))
        );

        let mut t = tracker();
        t.observe(&[kick.clone(), push.clone(), ev(EventKind::Out, None, None)]);
        assert_eq!(t.decided(), Some(Outcome::Failure(FailureClass::Wide)));

        let mut t = tracker();
        t.observe(&[kick.clone(), goal(GoalSide::PlusY)]);
        assert_eq!(
            t.decided(),
            Some(Outcome::Failure(FailureClass::PusherLate))
        );

        let t = tracker();
        assert_eq!(t.finish(false), Outcome::Failure(FailureClass::NoPass));

        let mut t = tracker();
        t.observe(&[kick, push]);
        assert_eq!(t.finish(true), Outcome::Failure(FailureClass::Timeout));
        assert_eq!(t.finish(false), Outcome::Failure(FailureClass::Wide));
    }

    #[test]
    fn the_passers_own_touch_before_the_kick_does_not_count() {
        let mut t = tracker();
        t.observe(&[
            ev(EventKind::Contact, Some("A1"), Some(Face::Front)),
            ev(EventKind::Kick, Some("A1"), None),
        ]);
        assert_eq!(t.decided(), None);
    }
}
