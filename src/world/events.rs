//! What the world reports happened in a step (report contract: `events` entries).

use dynpush_proto::Team;
use serde::Serialize;

use crate::field::GoalSide;
use crate::geom::Vec2;
use crate::physics::footprint::Face;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    Contact,
    Kick,
    Goal,
    Out,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub face: Option<Face>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ball_vel_in: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ball_vel_out: Option<[f64; 2]>,
    /// Velocity of the touched surface at the contact point (contacts only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub face_vel: Option<[f64; 2]>,
    /// Unit normal of the touched surface toward the ball (contacts only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f64; 2]>,
    /// Ball position at the event.
    pub ball_pos: [f64; 2],
    /// Which goal the ball entered.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<GoalSide>,
    /// The team credited with the goal (the one attacking it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub team: Option<Team>,
    /// What was touched when it was not a robot: "obstacle", "post", "net".
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object: Option<&'static str>,
}

impl Event {
    pub fn new(t: f64, kind: EventKind, ball_pos: Vec2) -> Self {
        Event {
            t,
            kind,
            robot: None,
            face: None,
            ball_vel_in: None,
            ball_vel_out: None,
            face_vel: None,
            normal: None,
            ball_pos: ball_pos.to_array(),
            goal: None,
            team: None,
            object: None,
        }
    }
}
