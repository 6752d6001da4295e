//! A team's motion with the ball in play, as a worldstate log shows it: its robots' speeds and
//! accelerations (from the velocities the team reported and from the differences of its poses,
//! both: a team may report no velocities, or filtered ones), the distance each robot covered,
//! the time one of them had the ball. Kept as histograms at a fixed resolution, so the motion
//! of many games adds up exactly (`TeamMotion::merge`) without keeping every sample: the lab
//! sums thousands of games' motion into its report this way, and a real game's log goes
//! through the same counting.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{WsFrame, WsRobotPose};

/// Pose differences are taken over at least this long: a frame's stamp is when it reached the
/// RefBox, not when its poses were measured, and the network's few tens of ms of jitter would
/// be most of a shorter step (Water's base station sends in bursts ms apart) ...
const MIN_DT_S: f64 = 0.1;
/// ... and at most this long (longer: a gap, not a motion).
const MAX_DT_S: f64 = 0.5;
/// A pose that moved faster than this between frames jumped (a localisation flip, a robot
/// put back on the field): counted, not taken as motion. MSL robots reach 3–4 m/s.
const JUMP_MPS: f64 = 8.0;
/// Speeds are counted to 1 cm/s, accelerations to 0.05 m/s²: finer than any log's figures
/// mean (poses jitter by centimetres over 100 ms).
const SPEED_PER_UNIT: u32 = 100;
const ACCEL_PER_UNIT: u32 = 20;

/// How a set of samples spreads: nearest-rank percentiles, and the largest sample exactly.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Spread {
    pub samples: usize,
    pub p50: f64,
    pub p90: f64,
    pub p99: f64,
    pub max: f64,
}

/// Samples counted in bins of `1 / per_unit` (each sample rounded to the nearest bin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    pub per_unit: u32,
    /// Bin (the sample × `per_unit`, rounded) and how many samples fell in it.
    pub counts: BTreeMap<u32, u64>,
    pub max: f64,
}

impl Histogram {
    pub fn new(per_unit: u32) -> Self {
        Histogram {
            per_unit,
            counts: BTreeMap::new(),
            max: 0.0,
        }
    }

    /// Counts `x` (a finite sample at least 0; anything else is left out).
    pub fn add(&mut self, x: f64) {
        if !(x.is_finite() && x >= 0.0) {
            return;
        }
        let bin = (x * f64::from(self.per_unit))
            .round()
            .min(f64::from(u32::MAX)) as u32;
        *self.counts.entry(bin).or_default() += 1;
        self.max = self.max.max(x);
    }

    pub fn samples(&self) -> u64 {
        self.counts.values().sum()
    }

    /// Adds `other`'s samples (of the same resolution; another's are refused).
    pub fn merge(&mut self, other: &Histogram) -> Result<(), String> {
        if other.per_unit != self.per_unit && other.samples() > 0 {
            return Err(format!(
                "histograms of 1/{} and 1/{} do not add up",
                self.per_unit, other.per_unit
            ));
        }
        for (b, n) in &other.counts {
            *self.counts.entry(*b).or_default() += n;
        }
        self.max = self.max.max(other.max);
        Ok(())
    }

    pub fn spread(&self) -> Spread {
        let n = self.samples();
        if n == 0 {
            return Spread::default();
        }
        // Nearest rank: the smallest bin with at least ceil(q·n) samples at or below it.
        let at = |q: f64| {
            let rank = ((q * n as f64).ceil() as u64).clamp(1, n);
            let mut seen = 0;
            for (b, c) in &self.counts {
                seen += c;
                if seen >= rank {
                    return f64::from(*b) / f64::from(self.per_unit);
                }
            }
            self.max
        };
        Spread {
            samples: n as usize,
            p50: at(0.5),
            p90: at(0.9),
            p99: at(0.99),
            max: self.max,
        }
    }
}

/// A team's motion in play, over one game or many.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TeamMotion {
    /// Robot speed from the reported velocities (m/s).
    pub speed_reported_mps: Histogram,
    /// ... and from the differences of successive poses (m/s).
    pub speed_from_poses_mps: Histogram,
    /// Acceleration from successive reported velocities (m/s²).
    pub accel_reported_mps2: Histogram,
    /// ... and from successive pose-difference velocities (m/s²).
    pub accel_from_poses_mps2: Histogram,
    /// Distance covered in play per robot id (m).
    pub distance_m: BTreeMap<u32, f64>,
    /// Time in play with one of its robots reporting the ball engaged (s).
    pub ball_engaged_s: f64,
    /// Pose differences faster than a robot moves (not taken as motion).
    pub pose_jumps: usize,
}

impl Default for TeamMotion {
    fn default() -> Self {
        TeamMotion {
            speed_reported_mps: Histogram::new(SPEED_PER_UNIT),
            speed_from_poses_mps: Histogram::new(SPEED_PER_UNIT),
            accel_reported_mps2: Histogram::new(ACCEL_PER_UNIT),
            accel_from_poses_mps2: Histogram::new(ACCEL_PER_UNIT),
            distance_m: BTreeMap::new(),
            ball_engaged_s: 0.0,
            pose_jumps: 0,
        }
    }
}

impl TeamMotion {
    /// Adds another game's motion of this team.
    pub fn merge(&mut self, o: &TeamMotion) -> Result<(), String> {
        self.speed_reported_mps.merge(&o.speed_reported_mps)?;
        self.speed_from_poses_mps.merge(&o.speed_from_poses_mps)?;
        self.accel_reported_mps2.merge(&o.accel_reported_mps2)?;
        self.accel_from_poses_mps2.merge(&o.accel_from_poses_mps2)?;
        for (id, d) in &o.distance_m {
            *self.distance_m.entry(*id).or_default() += d;
        }
        self.ball_engaged_s += o.ball_engaged_s;
        self.pose_jumps += o.pose_jumps;
        Ok(())
    }
}

/// One robot's last sample in play: when, in which stretch, where, its reported and its
/// pose-difference velocity.
#[derive(Debug, Clone, Copy)]
struct Last {
    t_ms: u64,
    stretch: usize,
    pos: Option<[f64; 2]>,
    vel: Option<[f64; 2]>,
    pose_vel: Option<[f64; 2]>,
}

/// Follows a team's worldstate frames one by one into its `TeamMotion`.
#[derive(Debug, Clone, Default)]
pub struct MotionCounter {
    lasts: BTreeMap<u32, Last>,
    /// The last frame in play: when, its stretch of play, whether it had the ball engaged.
    prev_frame: Option<(u64, usize, bool)>,
}

impl MotionCounter {
    /// The team's next frame; `stretch`: which stretch of play it falls in (numbered in the
    /// order play resumed), `None` when the ball is out of play (not counted).
    pub fn frame(&mut self, m: &mut TeamMotion, f: &WsFrame, stretch: Option<usize>) {
        let Some(stretch) = stretch else {
            self.prev_frame = None;
            return;
        };
        let engaged = f.robots.iter().any(|r| r.ball_engaged);
        // The ball engaged from one frame to the next of the same stretch of play.
        if let Some((t0, _, true)) = self.prev_frame.filter(|p| p.1 == stretch) {
            let dt = f.t_ms.saturating_sub(t0) as f64 * 1e-3;
            if dt <= MAX_DT_S {
                m.ball_engaged_s += dt;
            }
        }
        self.prev_frame = Some((f.t_ms, stretch, engaged));
        for r in &f.robots {
            if let Some(v) = r.vel {
                m.speed_reported_mps.add(v[0].hypot(v[1]));
            }
            let prev = self
                .lasts
                .get(&r.id)
                .copied()
                .filter(|l| l.stretch == stretch);
            if let Some(next) = step(m, prev, r, f.t_ms, stretch) {
                self.lasts.insert(r.id, next);
            }
        }
    }
}

/// One robot's new frame after `prev` (its last kept sample in this stretch of play): the
/// samples it gives, and the sample to keep (`None`: keep `prev`, for a frame with no position
/// or one of a burst, under `MIN_DT_S` after it).
fn step(
    m: &mut TeamMotion,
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
        m.pose_jumps += 1;
        return Some(next);
    }
    m.speed_from_poses_mps.add(speed);
    *m.distance_m.entry(r.id).or_default() += speed * dt;
    let v = [d[0] / dt, d[1] / dt];
    if let Some(u) = l.pose_vel {
        m.accel_from_poses_mps2
            .add((v[0] - u[0]).hypot(v[1] - u[1]) / dt);
    }
    next.pose_vel = Some(v);
    if let (Some(u), Some(w)) = (l.vel, r.vel) {
        m.accel_reported_mps2
            .add((w[0] - u[0]).hypot(w[1] - u[1]) / dt);
    }
    Some(next)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spreads_take_the_nearest_rank() {
        let mut h = Histogram::new(1);
        for x in 1..=100 {
            h.add(f64::from(x));
        }
        let s = h.spread();
        assert_eq!(
            (s.p50, s.p90, s.p99, s.max, s.samples),
            (50.0, 90.0, 99.0, 100.0, 100)
        );
        assert_eq!(Histogram::new(1).spread(), Spread::default());
    }

    #[test]
    fn merged_histograms_spread_as_one_and_unlike_ones_are_refused() {
        let (mut a, mut b, mut all) = (
            Histogram::new(100),
            Histogram::new(100),
            Histogram::new(100),
        );
        for k in 0..300 {
            let x = f64::from(k) * 0.013;
            if k % 3 == 0 { &mut a } else { &mut b }.add(x);
            all.add(x);
        }
        a.add(f64::NAN);
        a.merge(&b).unwrap();
        assert_eq!(a, all);
        assert_eq!(a.spread().max, 299.0 * 0.013);
        let mut c = Histogram::new(20);
        c.add(1.0);
        assert!(a.merge(&c).is_err());
    }
}
