//! How the defence answered a push, measured per push touch from the world's truth and the
//! brains' own targets: for the attacked side's keeper and for its defender nearest the pushed
//! ball's path, when its target first moved toward that path, when the robot itself reached
//! it, and when the ball got to where the robot stood. A keeper that reacts in 0.1 s and needs
//! 0.4 s to step into the path saves a push whose ball takes 0.6 s; the same keeper loses one
//! whose ball takes 0.3 s. The reaction is the "assumed 0.1 s", measured.

use serde::{Deserialize, Serialize};

use super::push_fate::along_beside;
use crate::brain::Brain;
use crate::geom::Vec2;
use crate::rt::Percentiles;
use crate::world::World;

/// A target nearer the path than at the touch by this much has moved toward it (the team play's
/// targets wobble by a few cm from one decision to the next).
const MOVED_M: f64 = 0.05;
/// A push is watched this long after its touch (a pushed ball crosses the field in 2 s).
const WATCH_S: f64 = 3.0;

/// One robot's answer to one push, seconds after its touch (`None`: not within the watch).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Reaction {
    /// Its centre's distance from the pushed ball's path at the touch (m).
    pub beside_m: f64,
    /// How far down the path it stood at the touch (m; negative: behind the ball).
    pub along_m: f64,
    /// Its target first `MOVED_M` nearer the path than at the touch (0: already on it).
    pub target_moved_s: Option<f64>,
    /// The robot itself within reach of the path (its body and the ball touching).
    pub reached_s: Option<f64>,
    /// The ball as far down the path as the robot stood at the touch.
    pub ball_there_s: Option<f64>,
}

impl Reaction {
    /// Whether the robot was in the path before the ball got there.
    pub fn in_time(&self) -> bool {
        match (self.reached_s, self.ball_there_s) {
            (Some(r), Some(b)) => r <= b,
            (Some(_), None) => true,
            _ => false,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Watched {
    robot: usize,
    target_beside_m: Option<f64>,
    r: Reaction,
}

/// The keeper and the nearest defender followed from a push's touch.
#[derive(Debug, Clone)]
pub struct ReactionWatch {
    t0_s: f64,
    from: Vec2,
    dir: Vec2,
    reach_m: f64,
    watched: [Option<Watched>; 2],
}

fn target_of(b: &Brain) -> Option<Vec2> {
    b.team_play()
        .and_then(|tp| tp.status().target)
        .map(|[x, y]| Vec2::new(x, y))
}

impl ReactionWatch {
    /// At the touch: the ball at `from` pushed along `vel`; the attacked side's `keeper` and
    /// its other robots, `defenders` (indices into the world's robots).
    pub fn start(
        world: &World,
        brains: &[Brain],
        t_s: f64,
        vel: Vec2,
        keeper: Option<usize>,
        defenders: &[usize],
    ) -> Option<ReactionWatch> {
        let dir = vel.normalized()?;
        let from = world.ball.pos;
        let reach_m = world.params.robot.body_radius_m() + world.params.ball.radius_m;
        let rel = |i: usize| along_beside(from, dir, world.robots[i].pose.pos);
        // The defender nearest the path, of those down it (a robot behind the ball cannot
        // stop it).
        let defender = defenders
            .iter()
            .copied()
            .filter(|&i| rel(i).0 > 0.0)
            .min_by(|&a, &b| rel(a).1.total_cmp(&rel(b).1));
        let watch = |i: usize| {
            let (along_m, beside_m) = rel(i);
            Watched {
                robot: i,
                target_beside_m: target_of(&brains[i]).map(|t| along_beside(from, dir, t).1),
                r: Reaction {
                    beside_m,
                    along_m,
                    ..Reaction::default()
                },
            }
        };
        let mut w = ReactionWatch {
            t0_s: t_s,
            from,
            dir,
            reach_m,
            watched: [keeper.map(watch), defender.map(watch)],
        };
        w.step(world, brains, t_s);
        Some(w)
    }

    /// One step of the world after the touch; false once the watch is over.
    pub fn step(&mut self, world: &World, brains: &[Brain], t_s: f64) -> bool {
        let dt = t_s - self.t0_s;
        if dt > WATCH_S {
            return false;
        }
        let ball_along = along_beside(self.from, self.dir, world.ball.pos).0;
        let beside = |p: Vec2| along_beside(self.from, self.dir, p).1;
        for w in self.watched.iter_mut().flatten() {
            let r = &mut w.r;
            if r.target_moved_s.is_none() {
                if let (Some(t), Some(b0)) = (target_of(&brains[w.robot]), w.target_beside_m) {
                    let b = beside(t);
                    if b <= self.reach_m || b <= b0 - MOVED_M {
                        r.target_moved_s = Some(dt);
                    }
                }
            }
            if r.reached_s.is_none() && beside(world.robots[w.robot].pose.pos) <= self.reach_m {
                r.reached_s = Some(dt);
            }
            if r.ball_there_s.is_none() && ball_along >= r.along_m {
                r.ball_there_s = Some(dt);
            }
        }
        true
    }

    /// The keeper's and the defender's reactions so far.
    pub fn reactions(&self) -> [Option<Reaction>; 2] {
        self.watched.map(|w| w.map(|w| w.r))
    }
}

/// A side's reactions over many pushes: how many, how soon the targets moved (nearest-rank
/// percentiles), how many robots were in the path before the ball.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ReactionSummary {
    pub pushes: usize,
    /// Pushes in which the target moved toward the path within the watch.
    pub moved: usize,
    pub target_moved_p50_s: Option<f64>,
    pub target_moved_p90_s: Option<f64>,
    /// The ball's time to the robot's place, median.
    pub ball_there_p50_s: Option<f64>,
    pub in_time: usize,
}

impl ReactionSummary {
    pub fn of<'a>(reactions: impl Iterator<Item = &'a Reaction>) -> ReactionSummary {
        let all: Vec<&Reaction> = reactions.collect();
        // Nearest-rank percentiles; every sample kept (a reservoir as large as the samples).
        let spread = |v: Vec<f64>| {
            let mut p = Percentiles::new(v.len());
            v.into_iter().for_each(|x| p.add(x));
            p
        };
        let at = |p: &Percentiles, q: f64| (p.count() > 0).then(|| p.quantile(q));
        let moved = spread(all.iter().filter_map(|r| r.target_moved_s).collect());
        let there = spread(all.iter().filter_map(|r| r.ball_there_s).collect());
        ReactionSummary {
            pushes: all.len(),
            moved: moved.count() as usize,
            target_moved_p50_s: at(&moved, 0.5),
            target_moved_p90_s: at(&moved, 0.9),
            ball_there_p50_s: at(&there, 0.5),
            in_time: all.iter().filter(|r| r.in_time()).count(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_time_is_reaching_the_path_before_the_ball() {
        let r = |reached, there| Reaction {
            reached_s: reached,
            ball_there_s: there,
            ..Reaction::default()
        };
        assert!(r(Some(0.3), Some(0.5)).in_time());
        assert!(!r(Some(0.6), Some(0.5)).in_time());
        assert!(!r(None, Some(0.5)).in_time());
        assert!(r(Some(0.2), None).in_time());
    }

    #[test]
    fn a_summary_takes_nearest_ranks_of_what_was_seen() {
        let rs: Vec<Reaction> = (1..=10)
            .map(|k| Reaction {
                target_moved_s: (k <= 8).then_some(f64::from(k) * 0.1),
                reached_s: Some(0.5),
                ball_there_s: Some(f64::from(k) * 0.1),
                ..Reaction::default()
            })
            .collect();
        let s = ReactionSummary::of(rs.iter());
        assert_eq!((s.pushes, s.moved, s.in_time), (10, 8, 6));
        assert_eq!(s.target_moved_p50_s, Some(0.4));
        assert_eq!(s.target_moved_p90_s, Some(0.8));
        assert_eq!(ReactionSummary::of([].iter()).target_moved_p50_s, None);
    }
}
