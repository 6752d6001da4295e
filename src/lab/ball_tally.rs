//! What the world alone says about who plays the ball (the sim server's part of a game's
//! figures, where the brains' intents are not known): kicks per team, kicks the next holder of
//! which was a teammate of the kicker, and possession (the ball held, or last held, by a team)
//! during play.

use dynpush_proto::Team;
use serde::Serialize;

use crate::world::{Event, EventKind, World};

#[derive(
    Debug, Clone, Copy, Default, Serialize, serde::Deserialize, PartialEq, schemars::JsonSchema,
)]
pub struct TeamBallFigures {
    pub kicks: u32,
    /// Kicks taken next by a teammate of the kicker (passes that arrived, push passes
    /// included).
    pub kicks_to_a_mate: u32,
    pub possession_s: f64,
    pub possession_share: f64,
}

#[derive(Debug, Clone, Default)]
pub struct BallTally {
    pub teams: [TeamBallFigures; 2],
    last_holder: Option<usize>,
    last_possessor: Option<Team>,
    open_kick: Option<(Team, usize)>,
}

impl BallTally {
    /// One step's events; `dt_s` of possession counts when `running` (the referee's play).
    pub fn observe(&mut self, world: &World, events: &[Event], running: bool, dt_s: f64) {
        for e in events {
            match e.kind {
                EventKind::Kick => {
                    let kicker = world.robots.iter().position(|r| Some(r.name()) == e.robot);
                    if let Some(i) = kicker {
                        let team = world.robots[i].team;
                        self.teams[team.index()].kicks += 1;
                        self.open_kick = Some((team, i));
                    }
                }
                EventKind::Goal | EventKind::Out => self.open_kick = None,
                EventKind::Contact => {}
            }
        }
        let holder = world.ball.held_by;
        if holder != self.last_holder {
            if let Some(h) = holder {
                let team = world.robots[h].team;
                self.last_possessor = Some(team);
                if let Some((kt, k)) = self.open_kick.take() {
                    if kt == team && k != h {
                        self.teams[team.index()].kicks_to_a_mate += 1;
                    }
                }
            }
            self.last_holder = holder;
        }
        if running {
            if let Some(t) = self.last_possessor {
                self.teams[t.index()].possession_s += dt_s;
            }
        }
    }

    pub fn report(&self) -> [TeamBallFigures; 2] {
        let total: f64 = self.teams.iter().map(|t| t.possession_s).sum();
        let mut out = self.teams;
        for t in &mut out {
            t.possession_share = if total > 0.0 {
                t.possession_s / total
            } else {
                0.0
            };
        }
        out
    }
}
