//! One set of statistics for a game from its RefBox logs: the flow (time in play, restarts,
//! goals) from the event log, and per team from its worldstate log, with the ball in play, its
//! robots' speeds and accelerations (from the velocities the team reported and from the
//! differences of its poses, both: a team may report no velocities, or filtered ones), the
//! distance each robot covered, the time a robot of it had the ball, and the worldstate's rate
//! and gaps.

use std::collections::BTreeMap;

use serde::Serialize;

use super::motion::{MotionCounter, Spread, TeamMotion};
use super::{GameFlow, Oddities, WsLog};

/// Frames further apart than this are a gap in the worldstate.
const GAP_S: f64 = 1.0;

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TeamStats {
    pub team_name: String,
    pub frames: usize,
    /// Frames a second over the log's span.
    pub rate_hz: f64,
    pub gaps: usize,
    pub longest_gap_s: f64,
    /// With the ball in play: robot speed from the reported velocities (m/s).
    pub speed_reported_mps: Spread,
    /// ... and from the differences of successive poses (m/s).
    pub speed_from_poses_mps: Spread,
    /// ... acceleration from successive reported velocities (m/s²).
    pub accel_reported_mps2: Spread,
    /// ... and from successive pose-difference velocities (m/s²).
    pub accel_from_poses_mps2: Spread,
    /// Distance covered in play per robot id (m).
    pub distance_m: BTreeMap<u32, f64>,
    /// Time in play with one of its robots reporting the ball engaged (s).
    pub ball_engaged_s: f64,
    /// Pose differences faster than a robot moves (not taken as motion).
    pub pose_jumps: usize,
    pub oddities: Oddities,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GameStats {
    pub flow: GameFlow,
    pub restarts_per_min: f64,
    pub goals_per_min: f64,
    /// The event log's oddities.
    pub oddities: Oddities,
    /// Team A (cyan) and team B (magenta), where their worldstate logs were there.
    pub teams: Vec<TeamStats>,
}

impl TeamStats {
    /// The statistics of a team's motion (a worldstate log's, or the lab's sum over games).
    pub fn fill_motion(&mut self, m: &TeamMotion) {
        self.speed_reported_mps = m.speed_reported_mps.spread();
        self.speed_from_poses_mps = m.speed_from_poses_mps.spread();
        self.accel_reported_mps2 = m.accel_reported_mps2.spread();
        self.accel_from_poses_mps2 = m.accel_from_poses_mps2.spread();
        self.distance_m = m.distance_m.clone();
        self.ball_engaged_s = m.ball_engaged_s;
        self.pose_jumps = m.pose_jumps;
    }
}

impl GameStats {
    pub fn of(flow: GameFlow, oddities: Oddities, teams: &[WsLog]) -> GameStats {
        GameStats {
            restarts_per_min: flow.restarts_per_min(),
            goals_per_min: flow.goals_per_min(),
            teams: teams
                .iter()
                .map(|t| team_stats(t, &flow.in_play_ms))
                .collect(),
            flow,
            oddities,
        }
    }
}

fn in_play(t_ms: u64, play: &[(u64, u64)]) -> Option<usize> {
    play.iter().position(|(a, b)| t_ms >= *a && t_ms < *b)
}

fn team_stats(log: &WsLog, play: &[(u64, u64)]) -> TeamStats {
    let mut s = TeamStats {
        team_name: log.team_name.clone(),
        frames: log.frames.len(),
        oddities: log.oddities.clone(),
        ..TeamStats::default()
    };
    let (first, last) = (log.frames[0].t_ms, log.frames[log.frames.len() - 1].t_ms);
    let span_s = last.saturating_sub(first) as f64 * 1e-3;
    s.rate_hz = if span_s > 0.0 {
        s.frames as f64 / span_s
    } else {
        0.0
    };
    for w in log.frames.windows(2) {
        let dt = w[1].t_ms.saturating_sub(w[0].t_ms) as f64 * 1e-3;
        if dt > GAP_S {
            s.gaps += 1;
            s.longest_gap_s = s.longest_gap_s.max(dt);
        }
    }
    let mut m = TeamMotion::default();
    let mut counter = MotionCounter::default();
    for f in &log.frames {
        counter.frame(&mut m, f, in_play(f.t_ms, play));
    }
    s.fill_motion(&m);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msl_log::{EventLog, WsFrame, WsRobotPose};

    fn robot(id: u32, x: f64, vx: f64, engaged: bool) -> WsRobotPose {
        WsRobotPose {
            id,
            pos: Some([x, 0.0]),
            heading_rad: Some(0.0),
            vel: Some([vx, 0.0]),
            ball_engaged: engaged,
        }
    }

    #[test]
    fn speeds_distance_and_the_ball_are_counted_in_play_only() {
        let events = "1000000000000,00:00(00:00),1st Half,s,START\n\
                      1000000001000,00:01(00:01),1st Half - STOP,S,STOP\n";
        let flow = GameFlow::of(&EventLog::parse(events.as_bytes()).unwrap());
        // 1 m/s for a second in play, in frames every 100 ms; then a stop, and frames out of
        // play that move 10 m (not counted).
        let mut frames: Vec<WsFrame> = (0..=10)
            .map(|k| WsFrame {
                t_ms: 1_000_000_000_000 + k * 100,
                robots: vec![robot(3, k as f64 * 0.1, 1.0, k >= 5)],
                balls: vec![],
                obstacles: vec![],
            })
            .collect();
        frames.push(WsFrame {
            t_ms: 1_000_000_002_000,
            robots: vec![robot(3, 11.0, 0.0, false)],
            balls: vec![],
            obstacles: vec![],
        });
        let log = WsLog {
            team_name: "T".into(),
            frames,
            oddities: Oddities::default(),
        };
        let g = GameStats::of(flow, Oddities::default(), &[log]);
        let t = &g.teams[0];
        // The frame at exactly the STOP is out of play: ten in-play frames.
        assert_eq!(t.speed_reported_mps.samples, 10);
        assert!((t.speed_from_poses_mps.p50 - 1.0).abs() < 1e-9, "{t:?}");
        assert!((t.distance_m[&3] - 0.9).abs() < 1e-9, "{t:?}");
        assert!(t.accel_from_poses_mps2.max < 1e-6);
        assert!((t.ball_engaged_s - 0.4).abs() < 1e-9, "{t:?}");
        assert_eq!(t.gaps, 0);
        assert!((t.rate_hz - 12.0 / 2.0).abs() < 1e-9);
    }
}
