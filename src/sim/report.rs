//! The scenario report (contract: at least these fields).

use serde::Serialize;

use crate::brain::BrainStatus;
use crate::world::{Event, EventKind};

#[derive(Debug, Clone, Serialize)]
pub struct Report {
    pub scenario: String,
    pub seed: u64,
    pub field: &'static str,
    pub sim_time_s: f64,
    /// The one field that differs between runs of the same seed.
    pub wall_time_s: f64,
    /// The run's true rolling deceleration (the robots estimate it; here for comparison).
    pub a_roll_mps2: f64,
    pub events: Vec<Event>,
    #[serde(rename = "final")]
    pub final_state: FinalState,
}

#[derive(Debug, Clone, Serialize)]
pub struct FinalState {
    pub ball: FinalBall,
    pub robots: Vec<FinalRobot>,
}

#[derive(Debug, Clone, Serialize)]
pub struct FinalBall {
    pub pos: [f64; 2],
    pub vel: [f64; 2],
}

#[derive(Debug, Clone, Serialize)]
pub struct FinalRobot {
    pub name: String,
    /// x, y (m), heading (rad), field frame.
    pub pose: [f64; 3],
    /// vx, vy (m/s) field frame, ω (rad/s).
    pub vel: [f64; 3],
    /// What the robot's brain believed at the end.
    pub status: BrainStatus,
}

impl Report {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report is plain data")
    }

    /// A few lines for a person at a terminal.
    pub fn to_text(&self) -> String {
        let mut s = format!(
            "scenario {} (seed {}, field {}): {:.3} s simulated in {:.3} s wall ({:.0}× real time)\n",
            self.scenario,
            self.seed,
            self.field,
            self.sim_time_s,
            self.wall_time_s,
            self.sim_time_s / self.wall_time_s.max(1e-9)
        );
        for e in &self.events {
            let what = match e.kind {
                EventKind::Contact => format!(
                    "contact {} {}",
                    e.robot.as_deref().or(e.object).unwrap_or("?"),
                    e.face
                        .map(|f| format!("{f:?}").to_lowercase())
                        .unwrap_or_default()
                ),
                EventKind::Kick => format!("kick by {}", e.robot.as_deref().unwrap_or("?")),
                EventKind::Goal => format!(
                    "GOAL in the {} goal for team {}",
                    e.goal.map_or("?", |g| match g {
                        crate::field::GoalSide::PlusY => "+y",
                        crate::field::GoalSide::MinusY => "-y",
                    }),
                    e.team.map_or("?", |t| t.as_str())
                ),
                EventKind::Out => "ball out".to_string(),
            };
            let speeds = match (e.ball_vel_in, e.ball_vel_out) {
                (Some(a), Some(b)) => format!(
                    "  ball {:.2} → {:.2} m/s",
                    a[0].hypot(a[1]),
                    b[0].hypot(b[1])
                ),
                _ => String::new(),
            };
            s += &format!("  t={:7.3} s  {what}{speeds}\n", e.t);
        }
        let b = &self.final_state.ball;
        s += &format!(
            "  final ball at ({:.2}, {:.2}) moving ({:.2}, {:.2}) m/s\n",
            b.pos[0], b.pos[1], b.vel[0], b.vel[1]
        );
        for r in &self.final_state.robots {
            s += &format!(
                "  final {} at ({:.2}, {:.2}, {:.1}°), {} / {}\n",
                r.name,
                r.pose[0],
                r.pose[1],
                r.pose[2].to_degrees(),
                r.status.role,
                r.status.phase
            );
        }
        s
    }
}
