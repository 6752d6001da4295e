//! A lab game's motion as the official RefBox's worldstate logs would show it: every
//! `SAMPLE_S` of play, each team's frame of what its base station reports (each robot's last
//! team share: its own pose and velocity estimates, and whether it holds the ball), counted by
//! the very `MotionCounter` a real game's log goes through. The report keeps the sums, not the
//! frames, so thousands of games add up exactly (`dynpush stats EVAL.json`).

use dynpush_proto::Team;

use crate::msl_log::{MotionCounter, TeamMotion, WsFrame, WsRobotPose};
use crate::sim::Lockstep;

#[derive(Debug, Clone, Default)]
pub struct GameMotion {
    counters: [MotionCounter; 2],
    pub teams: [TeamMotion; 2],
    /// Stretches of play begun so far; whether the last sample was in play.
    stretches: usize,
    in_play: bool,
}

impl GameMotion {
    /// A sample at `t_s` (sim seconds): in play or not.
    pub fn sample(&mut self, ls: &Lockstep, t_s: f64, in_play: bool) {
        if in_play && !self.in_play {
            self.stretches += 1;
        }
        self.in_play = in_play;
        let stretch = in_play.then_some(self.stretches);
        for (k, team) in [Team::A, Team::B].into_iter().enumerate() {
            let robots = (ls.brains.iter().zip(&ls.last_shares))
                .filter(|(b, _)| b.config().team == team)
                .filter_map(|(b, s)| {
                    let s = s.as_ref()?;
                    Some(WsRobotPose {
                        id: u32::from(b.config().id),
                        pos: Some([s.pose[0], s.pose[1]]),
                        heading_rad: Some(s.pose[2]),
                        vel: Some(s.vel),
                        ball_engaged: s.ball.as_ref().is_some_and(|b| b.held),
                    })
                })
                .collect();
            let frame = WsFrame {
                t_ms: (t_s * 1000.0).round() as u64,
                robots,
                balls: Vec::new(),
                obstacles: Vec::new(),
            };
            self.counters[k].frame(&mut self.teams[k], &frame, stretch);
        }
    }
}
