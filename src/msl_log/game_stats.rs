//! One set of statistics for a game from its RefBox logs: the flow (time in play, restarts,
//! goals) from the event log, and per team from its worldstate log, with the ball in play, its
//! robots' speeds and accelerations (from the velocities the team reported and from the
//! differences of its poses, both: a team may report no velocities, or filtered ones), the
//! distance each robot covered, the time a robot of it had the ball, and the worldstate's rate
//! and gaps.

use std::collections::BTreeMap;

use serde::Serialize;

use super::{GameFlow, Oddities, WsLog, WsRobotPose};

/// Frames further apart than this are a gap in the worldstate.
const GAP_S: f64 = 1.0;
/// Pose differences are taken over at least this long: a frame's stamp is when it reached the
/// RefBox, not when its poses were measured, and the network's few tens of ms of jitter would
/// be most of a shorter step (Water's base station sends in bursts ms apart) ...
const MIN_DT_S: f64 = 0.1;
/// ... and at most this long (longer: a gap, not a motion).
const MAX_DT_S: f64 = 0.5;
/// A pose that moved faster than this between frames jumped (a localisation flip, a robot
/// put back on the field): counted, not taken as motion. MSL robots reach 3–4 m/s.
const JUMP_MPS: f64 = 8.0;

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Spread {
    pub samples: usize,
    pub p50: f64,
    pub p90: f64,
    pub p99: f64,
    pub max: f64,
}

impl Spread {
    pub fn of(mut v: Vec<f64>) -> Spread {
        v.retain(|x| x.is_finite());
        if v.is_empty() {
            return Spread::default();
        }
        v.sort_by(f64::total_cmp);
        // Nearest rank.
        let at = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Spread {
            samples: v.len(),
            p50: at(0.5),
            p90: at(0.9),
            p99: at(0.99),
            max: v[v.len() - 1],
        }
    }
}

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

/// One robot's last sample in play: when, in which stretch, where, its reported and its
/// pose-difference velocity.
#[derive(Clone, Copy)]
struct Last {
    t_ms: u64,
    stretch: usize,
    pos: Option<[f64; 2]>,
    vel: Option<[f64; 2]>,
    pose_vel: Option<[f64; 2]>,
}

/// A team's motion samples in play.
#[derive(Default)]
struct Motion {
    v_rep: Vec<f64>,
    v_pose: Vec<f64>,
    a_rep: Vec<f64>,
    a_pose: Vec<f64>,
    distance_m: BTreeMap<u32, f64>,
    jumps: usize,
}

impl Motion {
    /// One robot's new frame after `prev` (its last kept sample in this stretch of play): the
    /// samples it gives, and the sample to keep (`None`: keep `prev`, for a frame with no
    /// position or one of a burst, under `MIN_DT_S` after it).
    fn step(
        &mut self,
        prev: Option<Last>,
        r: &WsRobotPose,
        t_ms: u64,
        stretch: usize,
    ) -> Option<Last> {
        let p = r.pos?;
        let mut next = Last {
            t_ms,
            stretch,
            pos: Some(p),
            vel: r.vel,
            pose_vel: None,
        };
        let Some(l) = prev else {
            return Some(next);
        };
        let dt = t_ms.saturating_sub(l.t_ms) as f64 * 1e-3;
        if dt < MIN_DT_S {
            return None;
        }
        let Some(q) = l.pos.filter(|_| dt <= MAX_DT_S) else {
            return Some(next);
        };
        let d = [p[0] - q[0], p[1] - q[1]];
        let speed = d[0].hypot(d[1]) / dt;
        if speed > JUMP_MPS {
            self.jumps += 1;
            return Some(next);
        }
        self.v_pose.push(speed);
        *self.distance_m.entry(r.id).or_default() += speed * dt;
        let v = [d[0] / dt, d[1] / dt];
        if let Some(u) = l.pose_vel {
            self.a_pose.push((v[0] - u[0]).hypot(v[1] - u[1]) / dt);
        }
        next.pose_vel = Some(v);
        if let (Some(u), Some(w)) = (l.vel, r.vel) {
            self.a_rep.push((w[0] - u[0]).hypot(w[1] - u[1]) / dt);
        }
        Some(next)
    }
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
    let mut m = Motion::default();
    let mut lasts: BTreeMap<u32, Last> = BTreeMap::new();
    let mut prev_frame: Option<(u64, usize, bool)> = None;
    for f in &log.frames {
        let Some(stretch) = in_play(f.t_ms, play) else {
            prev_frame = None;
            continue;
        };
        let engaged = f.robots.iter().any(|r| r.ball_engaged);
        // The ball engaged from one frame to the next of the same stretch of play.
        if let Some((t0, _, true)) = prev_frame.filter(|p| p.1 == stretch) {
            let dt = f.t_ms.saturating_sub(t0) as f64 * 1e-3;
            if dt <= MAX_DT_S {
                s.ball_engaged_s += dt;
            }
        }
        prev_frame = Some((f.t_ms, stretch, engaged));
        for r in &f.robots {
            if let Some(v) = r.vel {
                m.v_rep.push(v[0].hypot(v[1]));
            }
            let prev = lasts.get(&r.id).copied().filter(|l| l.stretch == stretch);
            if let Some(next) = m.step(prev, r, f.t_ms, stretch) {
                lasts.insert(r.id, next);
            }
        }
    }
    s.pose_jumps = m.jumps;
    s.distance_m = m.distance_m;
    s.speed_reported_mps = Spread::of(m.v_rep);
    s.speed_from_poses_mps = Spread::of(m.v_pose);
    s.accel_reported_mps2 = Spread::of(m.a_rep);
    s.accel_from_poses_mps2 = Spread::of(m.a_pose);
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::msl_log::{EventLog, WsFrame};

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

    #[test]
    fn spreads_take_the_nearest_rank() {
        let s = Spread::of((1..=100).map(f64::from).collect());
        assert_eq!(
            (s.p50, s.p90, s.p99, s.max, s.samples),
            (50.0, 90.0, 99.0, 100.0, 100)
        );
        assert_eq!(Spread::of(vec![]), Spread::default());
    }
}
