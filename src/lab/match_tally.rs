//! Push attempts and successes over a whole match, from the world's events: every kick by the
//! passer opens an attempt, judged by the lab's own `OutcomeTracker`, so a match and the lab
//! count success the same way (the ball enters the goal after touching a push face).

use serde::Serialize;

use super::{Outcome, OutcomeTracker};
use crate::brain::Role;
use crate::field::GoalSide;
use crate::scenario::Scenario;
use crate::world::{Event, EventKind};

/// Names ("A2") of the pusher and the passer, and the goal the pusher attacks.
pub fn push_roles(scn: &Scenario) -> (Option<String>, Option<String>, GoalSide) {
    let name = |role: Role| {
        scn.robots
            .iter()
            .find(|r| r.role == role)
            .map(|r| format!("{}{}", r.team, r.id))
    };
    let goal = match scn
        .robots
        .iter()
        .find(|r| r.role == Role::AttackerAssist)
        .map(|r| r.team)
    {
        Some(dynpush_proto::Team::B) => GoalSide::MinusY,
        _ => GoalSide::PlusY,
    };
    (name(Role::AttackerAssist), name(Role::AttackerMain), goal)
}

#[derive(Debug, Clone)]
pub struct MatchTally {
    pusher: Option<String>,
    passer: Option<String>,
    goal: GoalSide,
    current: Option<OutcomeTracker>,
    pub attempts: u32,
    pub successes: u32,
    pub goals_a: u32,
    pub goals_b: u32,
    pub outcomes: Vec<Outcome>,
    /// Per attempt: when the pass was kicked and when its verdict came (sim seconds).
    pub decisions: Vec<Decision>,
    open_kick_s: Option<f64>,
    last_t_s: f64,
    /// When the first robot moved: under the referee, play's START.
    pub play_started_s: Option<f64>,
}

/// One push attempt's timing, sim seconds.
#[derive(Debug, Clone, Copy, Serialize, serde::Deserialize, PartialEq, schemars::JsonSchema)]
pub struct Decision {
    /// The pass (`None`: a scenario that rolls the ball itself).
    pub kick_s: Option<f64>,
    pub verdict_s: f64,
}

#[derive(Debug, Clone, Default, Serialize, serde::Deserialize, PartialEq, schemars::JsonSchema)]
pub struct TallyReport {
    pub goals: u32,
    pub goals_a: u32,
    pub goals_b: u32,
    pub push_attempts: u32,
    pub push_successes: u32,
    pub outcomes: Vec<String>,
    pub decisions: Vec<Decision>,
    pub play_started_s: Option<f64>,
}

impl MatchTally {
    pub fn new(scn: &Scenario) -> Self {
        let (pusher, passer, goal) = push_roles(scn);
        // A scenario without a passer sets the ball rolling itself: that is the one attempt.
        let current = match (&pusher, &passer) {
            (Some(p), None) => Some(OutcomeTracker::new(p.clone(), None, goal)),
            _ => None,
        };
        MatchTally {
            attempts: u32::from(current.is_some()),
            pusher,
            passer,
            goal,
            current,
            successes: 0,
            goals_a: 0,
            goals_b: 0,
            outcomes: Vec::new(),
            decisions: Vec::new(),
            open_kick_s: None,
            last_t_s: 0.0,
            play_started_s: None,
        }
    }

    /// A robot was commanded to move at `t_s`: the first time is when play started.
    pub fn robot_moved(&mut self, t_s: f64) {
        self.play_started_s.get_or_insert(t_s);
    }

    pub fn observe(&mut self, events: &[Event]) {
        for e in events {
            self.last_t_s = e.t;
            if e.kind == EventKind::Goal {
                match e.team {
                    Some(dynpush_proto::Team::B) => self.goals_b += 1,
                    _ => self.goals_a += 1,
                }
            }
            let passer_kick = e.kind == EventKind::Kick
                && self.passer.is_some()
                && e.robot.as_deref() == self.passer.as_deref();
            if passer_kick && self.current.is_none() {
                if let Some(p) = &self.pusher {
                    self.attempts += 1;
                    self.open_kick_s = Some(e.t);
                    self.current = Some(OutcomeTracker::new(
                        p.clone(),
                        self.passer.clone(),
                        self.goal,
                    ));
                }
            }
            if let Some(t) = &mut self.current {
                t.observe(std::slice::from_ref(e));
                if let Some(o) = t.decided() {
                    self.close(o);
                }
            }
        }
    }

    fn close(&mut self, o: Outcome) {
        if o == Outcome::Success {
            self.successes += 1;
        }
        self.outcomes.push(o);
        self.decisions.push(Decision {
            kick_s: self.open_kick_s.take(),
            verdict_s: self.last_t_s,
        });
        self.current = None;
    }

    /// True once every attempt begun has its verdict and at least one was made.
    pub fn decided(&self) -> bool {
        self.attempts > 0 && self.current.is_none()
    }

    /// Closes an open attempt at the end of the match, at `now_s`.
    pub fn finish(&mut self, ball_moving: bool, now_s: f64) {
        self.last_t_s = now_s;
        if let Some(t) = self.current.take() {
            let o = t.finish(ball_moving);
            self.current = Some(t);
            self.close(o);
        }
    }

    pub fn report(&self) -> TallyReport {
        TallyReport {
            goals: self.goals_a + self.goals_b,
            goals_a: self.goals_a,
            goals_b: self.goals_b,
            push_attempts: self.attempts,
            push_successes: self.successes,
            outcomes: self.outcomes.iter().map(|o| o.name().to_string()).collect(),
            decisions: self.decisions.clone(),
            play_started_s: self.play_started_s,
        }
    }
}
